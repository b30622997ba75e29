// Rigid-body state, rotations, one explicit step with prescribed motion, node placement.
// See docs/theory.md, "Rigid bodies".
#include "neckdyn/rigid/rigid_body.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "neckdyn/errors.hpp"

namespace neckdyn::rigid {

Matrix3d skew(const Vector3d& a) {
  Matrix3d S;
  S << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return S;
}

Matrix3d rotation_exp(const Vector3d& phi) {
  const double th2 = phi.squaredNorm();
  const double th = std::sqrt(th2);
  // exp(S) = 1 + (sin th / th) S + ((1 - cos th) / th^2) S^2, with 1 - cos th = 2 sin^2(th/2)
  // (no cancellation) and Taylor series where th is tiny.
  double a, b;
  if (th < 1e-4) {
    a = 1.0 - th2 / 6.0 * (1.0 - th2 / 20.0);
    b = 0.5 - th2 / 24.0 * (1.0 - th2 / 30.0);
  } else {
    a = std::sin(th) / th;
    const double h = std::sin(0.5 * th) / th;
    b = 2.0 * h * h;
  }
  const Matrix3d S = skew(phi);
  return Matrix3d::Identity() + a * S + b * (S * S);
}

Vector3d rotation_log(const Matrix3d& Q) {
  const Vector3d vee(Q(2, 1) - Q(1, 2), Q(0, 2) - Q(2, 0), Q(1, 0) - Q(0, 1));  // 2 sin th n
  const double s = 0.5 * vee.norm();
  const double c = 0.5 * (Q.trace() - 1.0);
  const double th = std::atan2(s, c);
  if (th < 1e-4) return 0.5 * vee * (1.0 + th * th / 6.0);  // th / sin th ~ 1 + th^2/6
  if (th < 3.0) return vee * (0.5 * th / s);
  // Near pi: axis from the symmetric part, Q + Q^T - 2 cos th 1 = 2 (1 - cos th) n n^T.
  const Matrix3d B = 0.5 * (Q + Q.transpose()) - c * Matrix3d::Identity();
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Vector3d n = B.col(k).normalized();
  if (n.dot(vee) < 0) n = -n;
  return th * n;
}

Matrix3d rotation_about(int axis, double angle) {
  Matrix3d Q = Matrix3d::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double c = std::cos(angle), s = std::sin(angle);
  Q(i, i) = c;
  Q(j, j) = c;
  Q(j, i) = s;
  Q(i, j) = -s;
  return Q;
}

Matrix3d reorthonormalize(const Matrix3d& R) {
  // One Newton-Schulz step towards the polar factor: R (3 1 - R^T R) / 2. For R^T R = 1 + E it
  // leaves an O(E^2) error, so applied every step the deviation stays at round-off.
  const Matrix3d E = R.transpose() * R - Matrix3d::Identity();
  return R - 0.5 * (R * E);
}

double orthonormality_error(const Matrix3d& R) {
  return (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

Matrix3d inertia_global(const RigidBody& b, const Matrix3d& R) {
  return R * b.Ib.asDiagonal() * R.transpose();
}

Matrix3d inertia_global_inv(const RigidBody& b, const Matrix3d& R) {
  return R * b.Ib.cwiseInverse().asDiagonal() * R.transpose();
}

double translational_energy(const RigidBody& b, const RigidState& s) {
  return 0.5 * b.m * s.v.squaredNorm();
}

double rotational_energy(const RigidBody& b, const RigidState& s) {
  const Vector3d Lb = s.R.transpose() * s.L;
  return 0.5 * Lb.dot(b.Ib.cwiseInverse().cwiseProduct(Lb));
}

RigidState initial_state(const RigidBody& b, const Vector3d& v0, const Vector3d& w0, double t0) {
  RigidState s;
  s.x = b.c0;
  s.v = v0;
  s.R = b.R0;
  s.w = w0;
  s.L = inertia_global(b, b.R0) * w0;
  s.t = t0;
  return s;
}

int dof_index(int d) {
  if (d >= 1 && d <= 3) return d - 1;
  if (d >= 5 && d <= 7) return d - 2;
  return -1;
}

namespace {

// Free orientation update over dt with constant spatial L (torque-free drift), by the symmetric
// splitting H = |L|^2/(2 I2) + 1/2 (1/I1 - 1/I2) Lb1^2 + 1/2 (1/I3 - 1/I2) Lb3^2. Each piece is an
// exact rotation; the isotropic piece commutes with the other two, so only the Strang split of
// the last two carries an error (none when I1 = I2 or I2 = I3).
Matrix3d drift_splitting(const RigidBody& b, const Matrix3d& R0, const Vector3d& L, double dt) {
  const double a1 = 1.0 / b.Ib(0) - 1.0 / b.Ib(1);
  const double a3 = 1.0 / b.Ib(2) - 1.0 / b.Ib(1);
  Matrix3d R = R0;
  auto body_turn = [&](int k, double coef, double h) {
    const double Lbk = R.col(k).dot(L);  // (R^T L)_k
    R = R * rotation_about(k, h * coef * Lbk);
  };
  body_turn(0, a1, 0.5 * dt);
  body_turn(2, a3, dt);
  body_turn(0, a1, 0.5 * dt);
  return rotation_exp(dt / b.Ib(1) * L) * R;
}

}  // namespace

StepResult step(const RigidBody& b, RigidState& s, const Vector3d& F, const Vector3d& M,
                double dt, double dt_avg, const Prescription* presc, Scheme scheme) {
  StepResult res;
  // ---- translation
  const Vector3d v_old = s.v;
  Vector3d v_new = s.v + (dt_avg / b.m) * F;
  std::array<bool, 3> x_set{};
  std::array<double, 3> x_target{};
  if (presc) {
    for (int i = 0; i < 3; ++i) {
      const DofMotion& d = (*presc)[i];
      switch (d.vad) {
        case Vad::Free: continue;
        case Vad::Velocity: v_new(i) = d.value; break;
        case Vad::Acceleration: v_new(i) = v_old(i) + dt_avg * d.value; break;
        case Vad::Displacement:
          x_target[i] = b.c0(i) + d.value;
          x_set[i] = true;
          v_new(i) = (x_target[i] - s.x(i)) / dt;
          break;
      }
      res.F_reaction(i) = b.m * (v_new(i) - v_old(i)) / dt_avg - F(i);
    }
  }
  s.v = v_new;
  s.x += dt * s.v;
  for (int i = 0; i < 3; ++i)
    if (x_set[i]) s.x(i) = x_target[i];

  // ---- rotation
  const Vector3d L_trial = s.L + dt_avg * M;
  std::array<bool, 3> wfix{};
  Vector3d w_p = Vector3d::Zero();
  int nfix = 0;
  if (presc) {
    for (int i = 0; i < 3; ++i) {
      const DofMotion& d = (*presc)[3 + i];
      switch (d.vad) {
        case Vad::Free: continue;
        case Vad::Velocity: w_p(i) = d.value; break;
        case Vad::Acceleration: w_p(i) = s.w(i) + dt_avg * d.value; break;
        case Vad::Displacement: w_p(i) = (d.value - s.theta(i)) / dt; break;
      }
      wfix[i] = true;
      ++nfix;
    }
  }

  const Matrix3d Rn = s.R;
  if (nfix == 0 && scheme == Scheme::Splitting) {
    s.L = L_trial;
    s.R = reorthonormalize(drift_splitting(b, Rn, s.L, dt));
    s.w = rotation_log(s.R * Rn.transpose()) / dt;
  } else {
    // Lie midpoint: w = I(R_mid)^-1 L with R_mid = exp(dt/2 skew(w)) R^n; on prescribed
    // components w_i is given and the matching rows of I w = L are replaced (the constraint
    // moment acts about those global axes only).
    const Vector3d Ibinv = b.Ib.cwiseInverse();
    Vector3d w = s.w;
    for (int i = 0; i < 3; ++i)
      if (wfix[i]) w(i) = w_p(i);
    Matrix3d Rm;
    double prev = INFINITY;
    constexpr int kMaxIter = 50;
    for (int k = 0; k < kMaxIter; ++k) {
      Rm = rotation_exp(0.5 * dt * w) * Rn;
      Vector3d w_next;
      if (nfix == 0) {
        w_next = Rm * Ibinv.cwiseProduct(Rm.transpose() * L_trial);
      } else if (nfix == 3) {
        w_next = w_p;
      } else {
        const Matrix3d Im = Rm * b.Ib.asDiagonal() * Rm.transpose();
        Matrix3d A = Im;
        Vector3d rhs = L_trial;
        for (int i = 0; i < 3; ++i)
          if (wfix[i]) {
            A.row(i) = Matrix3d::Identity().row(i);
            rhs(i) = w_p(i);
          }
        w_next = A.partialPivLu().solve(rhs);
        for (int i = 0; i < 3; ++i)
          if (wfix[i]) w_next(i) = w_p(i);
      }
      const double diff = (w_next - w).cwiseAbs().maxCoeff();
      w = w_next;
      res.iterations = k + 1;
      const double scale = w.cwiseAbs().maxCoeff();
      if (diff <= 1e-15 * scale || (k > 2 && diff >= prev)) break;
      prev = diff;
    }
    Rm = rotation_exp(0.5 * dt * w) * Rn;
    if (nfix == 0) {
      s.L = L_trial;
    } else {
      Vector3d L_new = Rm * b.Ib.cwiseProduct(Rm.transpose() * w);
      for (int i = 0; i < 3; ++i)
        if (!wfix[i]) L_new(i) = L_trial(i);
      res.M_reaction = (L_new - L_trial) / dt_avg;
      s.L = L_new;
    }
    s.w = w;
    s.R = reorthonormalize(rotation_exp(dt * w) * Rn);
  }
  s.theta += dt * s.w;
  for (int i = 0; i < 3; ++i)
    if (presc && (*presc)[3 + i].vad == Vad::Displacement) s.theta(i) = (*presc)[3 + i].value;
  s.t += dt;
  return res;
}

Vector3d body_coordinates(const RigidBody& b, const Vector3d& X) {
  return b.R0.transpose() * (X - b.c0);
}

Vector3d node_position(const RigidState& s, const Vector3d& r_b) { return s.x + s.R * r_b; }

Vector3d node_velocity(const RigidState& s, const Vector3d& r_b) {
  return s.v + s.w.cross(s.R * r_b);
}

void place_nodes(const RigidState& s, std::span<const Vector3d> r_b, std::span<Vector3d> x,
                 std::span<Vector3d> v) {
  NECKDYN_ASSERT(x.size() == r_b.size() && v.size() == r_b.size(), "place_nodes: span sizes differ");
  for (std::size_t i = 0; i < r_b.size(); ++i) {
    const Vector3d r = s.R * r_b[i];
    x[i] = s.x + r;
    v[i] = s.v + s.w.cross(r);
  }
}

Wrench gather(const Vector3d& centre, std::span<const Vector3d> x, std::span<const Vector3d> f) {
  NECKDYN_ASSERT(x.size() == f.size(), "gather: span sizes differ");
  Wrench w;
  for (std::size_t i = 0; i < x.size(); ++i) {
    w.F += f[i];
    w.M += (x[i] - centre).cross(f[i]);
  }
  return w;
}

}  // namespace neckdyn::rigid
