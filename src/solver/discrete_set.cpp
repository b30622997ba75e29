#include "discrete_set.hpp"

#include <Eigen/Eigenvalues>

#include "rigid_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "neckdyn/errors.hpp"

namespace neckdyn {

namespace {

const Curve* curve_or_null(const Model& m, int index) { return index >= 0 ? &m.curves[index] : nullptr; }

discrete::DiscreteParams law_of(const Model& m, const Material& mat) {
  using namespace discrete;
  if (auto* p = std::get_if<MatSpringElastic>(&mat.data)) return SpringElastic{p->k};
  if (auto* p = std::get_if<MatDamperViscous>(&mat.data)) return DamperViscous{p->dc};
  if (auto* p = std::get_if<MatSpringElastoplastic>(&mat.data))
    return SpringElastoplastic{p->k, p->kt, p->fy, Hardening::Kinematic};
  if (auto* p = std::get_if<MatSpringNonlinearElastic>(&mat.data))
    return SpringNonlinearElastic{curve_or_null(m, p->lcd), curve_or_null(m, p->lcr)};
  if (auto* p = std::get_if<MatDamperNonlinearViscous>(&mat.data))
    return DamperNonlinearViscous{curve_or_null(m, p->lcdr)};
  if (auto* p = std::get_if<MatSpringMuscle>(&mat.data)) {
    SpringMuscle s;
    s.l0 = p->l0;
    s.vmax = p->vmax;
    s.sv = curve_or_null(m, p->sv_curve);
    s.a = p->a > 0.0 ? p->a : 0.0;
    s.a_curve = curve_or_null(m, p->a_curve);
    s.fmax = p->fmax;
    s.tl = curve_or_null(m, p->tl_curve);
    s.tv = curve_or_null(m, p->tv_curve);
    if (p->fpe_curve >= 0) {
      s.passive = PassiveForce::Curve;
      s.fpe = curve_or_null(m, p->fpe_curve);
    } else if (p->fpe == 0.0) {
      s.passive = PassiveForce::Exponential;
    } else {
      s.passive = PassiveForce::None;
    }
    s.lmax = p->lmax;
    s.ksh = p->ksh;
    return s;
  }
  throw SetupError(fmt::format("{}:{}: material {} ({}) cannot be used for discrete elements", mat.loc.file,
                               mat.loc.line, mat.id, mat.keyword));
}

}  // namespace

DiscreteSet::DiscreteSet(const Model& model, const std::vector<double>& X) {
  const size_t ne = model.discretes.size();
  NECKDYN_ASSERT(X.size() == 3 * model.node_x.size(), "DiscreteSet: X must have 3 entries per node");
  law_.reserve(ne);
  state_.assign(ne, {});
  for (const DiscreteElement& el : model.discretes) {
    const Part& part = model.parts[el.part];
    const Material& mat = model.materials[part.material];
    law_.push_back(law_of(model, mat));
    const std::string problem = discrete::validate(law_.back());
    if (!problem.empty())
      throw SetupError(fmt::format("{}:{}: material {} ({}): {}", mat.loc.file, mat.loc.line, mat.id,
                                   mat.keyword, problem));
    double cdl = 0.0, tdl = 0.0;
    if (part.section_discrete >= 0) {
      const SectionDiscrete& sec = model.discrete_sections[part.section_discrete];
      cdl = sec.cdl;
      tdl = sec.tdl;
    }
    cdl_.push_back(cdl);
    tdl_.push_back(tdl);
    if (cdl > 0.0 || tdl > 0.0) limited_.push_back(static_cast<int>(n1_.size()));
    n1_.push_back(el.n1);
    n2_.push_back(el.n2);
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = X[3 * el.n2 + k] - X[3 * el.n1 + k];
      d2 += d * d;
    }
    length0_.push_back(std::sqrt(d2));
    scale_.push_back(el.s);
    offset_.push_back(el.offset);
  }
  force_.assign(6 * ne, 0.0);
  energy_.assign(ne, 0.0);
  length_ = length0_;
  rate_.assign(ne, 0.0);
  axial_.assign(ne, 0.0);
  activation_.assign(ne, 0.0);
  sum_k_.assign(X.size() / 3, 0.0);
  sum_c_.assign(X.size() / 3, 0.0);
  find_free_ends();
}

// Only the element ends off the rigid bodies get per-node sums: compute() zeroes and scans just
// those (≈ 700 of 34 000 nodes in the CMM) instead of every node.
void DiscreteSet::find_free_ends() {
  free_ends_.clear();
  for (size_t e = 0; e < n1_.size(); ++e)
    for (const int32_t nd : {n1_[e], n2_[e]})
      if (!rigids_ || rigids_->body_of(nd) < 0) free_ends_.push_back(nd);
  std::sort(free_ends_.begin(), free_ends_.end());
  free_ends_.erase(std::unique(free_ends_.begin(), free_ends_.end()), free_ends_.end());
}

double DiscreteSet::apply_deflection_limits(const double* x, double* v, double dt,
                                            const std::vector<double>& mass) const {
  double removed = 0.0;
  for (int e : limited_) {
    const int32_t a = n1_[e], b = n2_[e];
    double d[3], dv[3];
    for (int k = 0; k < 3; ++k) {
      dv[k] = v[3 * b + k] - v[3 * a + k];
      d[k] = x[3 * b + k] + dt * v[3 * b + k] - (x[3 * a + k] + dt * v[3 * a + k]);
    }
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (l <= 0.0) continue;
    const double deflection = l - length0_[e] + offset_[e];
    double n[3];
    for (int k = 0; k < 3; ++k) n[k] = d[k] / l;
    const double rate = n[0] * dv[0] + n[1] * dv[1] + n[2] * dv[2];
    const bool over_t = tdl_[e] > 0.0 && deflection > tdl_[e] && rate > 0.0;
    const bool over_c = cdl_[e] > 0.0 && deflection < -cdl_[e] && rate < 0.0;
    if (!over_t && !over_c) continue;
    // The relative axial velocity that brings the ends exactly to the limit at t^n+1 (0 once
    // they are there): the rest of it is removed, conserving momentum.
    double d0[3];
    for (int k = 0; k < 3; ++k) d0[k] = x[3 * b + k] - x[3 * a + k];
    const double deflection_now = std::sqrt(d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2]) - length0_[e] + offset_[e];
    const double limit = over_t ? tdl_[e] : -cdl_[e];
    double allowed = (limit - deflection_now) / dt;
    if (over_t) allowed = std::clamp(allowed, 0.0, rate);
    else allowed = std::clamp(allowed, rate, 0.0);
    const double cut = rate - allowed;
    const double ma = mass[a], mb = mass[b];
    auto kinetic = [&]() {
      double ka = 0.0, kb = 0.0;
      for (int k = 0; k < 3; ++k) {
        ka += v[3 * a + k] * v[3 * a + k];
        kb += v[3 * b + k] * v[3 * b + k];
      }
      return 0.5 * (ma * ka + mb * kb);
    };
    const double before = kinetic();
    for (int k = 0; k < 3; ++k) {
      v[3 * a + k] += mb / (ma + mb) * cut * n[k];
      v[3 * b + k] -= ma / (ma + mb) * cut * n[k];
    }
    removed += before - kinetic();
  }
  return removed;
}

void DiscreteSet::set_rigid_bodies(const RigidSet* rigids) {
  rigids_ = rigids;
  find_free_ends();
}

void DiscreteSet::correct_implicit_damping(const RigidSet& rigids, double dt_avg, const double* v,
                                           const double* v_prev) {
  for (const DampingLink& k : links_) {
    double drate = 0.0;
    for (int end = 0; end < 2; ++end) {
      if (k.body[end] >= 0) {
        const Eigen::Vector3d dv = dt_avg * rigids.acceleration(k.body[end]);
        const Eigen::Vector3d dw = dt_avg * rigids.angular_acceleration(k.body[end]);
        for (int q = 0; q < 3; ++q) drate += k.g[end][q] * dv[q] + k.g[end][3 + q] * dw[q];
      } else {
        const int32_t nd = k.node[end];
        for (int q = 0; q < 3; ++q) drate += k.g[end][q] * (v[3 * nd + q] - v_prev[3 * nd + q]);
      }
    }
    const double dF = k.c * drate;  // scaled
    const int e = k.element;
    energy_[e] += 0.5 * dF * k.dl;  // trapezoid of the last compute() with the applied force
    if (scale_[e] != 0.0) state_[e].force += dF / scale_[e];
  }
}

double DiscreteSet::compute(const double* x, const double* v, double t, double dt,
                            const std::vector<double>& mass, int32_t& dt_elem) {
  double dt_min = std::numeric_limits<double>::infinity();
  dt_elem = -1;
  const int ne = size();
  for (const int32_t nd : free_ends_) sum_k_[nd] = sum_c_[nd] = 0.0;
  const int nb = rigids_ ? rigids_->size() : 0;
  body_k_.assign(nb, {});
  body_c_.assign(nb, {});
  const bool coupled = !implicit_.empty();
  if (coupled) coupled_c_.assign(static_cast<size_t>(36) * nb * nb, 0.0);
  links_.clear();
  for (int e = 0; e < ne; ++e) {
    const int32_t a = n1_[e], b = n2_[e];
    double d[3], dv[3];
    for (int k = 0; k < 3; ++k) {
      d[k] = x[3 * b + k] - x[3 * a + k];
      dv[k] = v[3 * b + k] - v[3 * a + k];
    }
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // Axis of a zero-length element is undefined: it carries no force until it has a length.
    double n[3] = {0.0, 0.0, 0.0};
    if (l > 0.0)
      for (int k = 0; k < 3; ++k) n[k] = d[k] / l;
    const double rate = n[0] * dv[0] + n[1] * dv[1] + n[2] * dv[2];
    discrete::DiscreteInput in;
    in.length = l;
    in.length0 = length0_[e] - offset_[e];  // dl = l - l0 + OFFSET
    in.rate = rate;
    in.time = t;
    in.dt = dt;
    const double state_prev_length = state_[e].started ? state_[e].length : in.length0;
    const discrete::DiscreteResult r = discrete::update(law_[e], state_[e], in);
    const double F = scale_[e] * r.force;
    energy_[e] += scale_[e] * r.energy_increment;
    length_[e] = l;
    rate_[e] = rate;
    axial_[e] = F;
    activation_[e] = r.activation;
    double* f = &force_[6 * static_cast<size_t>(e)];
    for (int k = 0; k < 3; ++k) {
      f[k] = F * n[k];       // tension pulls node 1 towards node 2
      f[3 + k] = -F * n[k];
    }
    // Per end: its body (or -1) and J = [n, r x n] about the body's centre.
    const double ke = scale_[e] * r.stiffness, ce = scale_[e] * r.damping;
    int bod[2];
    double J[2][6];
    for (int end = 0; end < 2; ++end) {
      const int32_t nd = end == 0 ? a : b;
      bod[end] = rigids_ ? rigids_->body_of(nd) : -1;
      if (bod[end] < 0) continue;
      const Eigen::Vector3d c = rigids_->state(bod[end]).x;
      const Eigen::Vector3d rn = Eigen::Vector3d(x[3 * nd] - c[0], x[3 * nd + 1] - c[1], x[3 * nd + 2] - c[2])
                                     .cross(Eigen::Vector3d(n[0], n[1], n[2]));
      const double j6[6] = {n[0], n[1], n[2], rn[0], rn[1], rn[2]};
      for (int i = 0; i < 6; ++i) J[end][i] = j6[i];
    }
    // The coupled damping of the semi-implicit body step: rate = sum_end g . V, g = -J on end a,
    // +J on end b (a node end: -+n . v).
    if (coupled && ce > 0.0 && (bod[0] >= 0 || bod[1] >= 0)) {
      DampingLink k;
      k.element = e;
      k.c = ce;
      k.dl = l - state_prev_length;
      for (int end = 0; end < 2; ++end) {
        const double sgn = end == 0 ? -1.0 : 1.0;
        k.body[end] = bod[end];
        k.node[end] = end == 0 ? a : b;
        for (int i = 0; i < (bod[end] >= 0 ? 6 : 3); ++i) k.g[end][i] = sgn * (bod[end] >= 0 ? J[end][i] : n[i]);
      }
      const size_t ld = static_cast<size_t>(6) * nb;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          if (bod[i] >= 0 && bod[j] >= 0)
            for (int p = 0; p < 6; ++p)
              for (int q = 0; q < 6; ++q)
                coupled_c_[(6 * bod[i] + p) * ld + 6 * bod[j] + q] += ce * k.g[i][p] * k.g[j][q];
      links_.push_back(k);
    }
    // Sums at the ends: per deformable node, or into the 6 x 6 matrices of the end's rigid body.
    for (int end = 0; end < 2; ++end) {
      const int32_t nd = end == 0 ? a : b;
      if (bod[end] >= 0) {
        auto& K = body_k_[bod[end]];
        auto& C = body_c_[bod[end]];
        int q = 0;
        for (int i = 0; i < 6; ++i)
          for (int j = i; j < 6; ++j, ++q) {
            K[q] += ke * J[end][i] * J[end][j];
            C[q] += ce * J[end][i] * J[end][j];
          }
      } else if (mass[nd] > 0.0) {
        sum_k_[nd] += ke;
        sum_c_[nd] += ce;
      }
    }
    // A massless end is one whose motion is imposed (checked at set-up): it acts as a fixed
    // support, and the element's mass is the other end's.
    const double ma = mass[a], mb = mass[b];
    if (ma > 0.0 || mb > 0.0) {
      const double m_red = ma > 0.0 && mb > 0.0 ? ma * mb / (ma + mb) : std::max(ma, mb);
      auto implicit_end = [&](int32_t nd) {
        const int bo = rigids_ ? rigids_->body_of(nd) : -1;
        return bo >= 0 ? (bo < static_cast<int>(implicit_.size()) && implicit_[bo] != 0) : mass[nd] <= 0.0;
      };
      const bool damping_implicit = !implicit_.empty() && implicit_end(a) && implicit_end(b);
      const double step = discrete::critical_time_step(m_red, scale_[e] * r.stiffness,
                                                       damping_implicit ? 0.0 : scale_[e] * r.damping);
      if (step < dt_min) {
        dt_min = step;
        dt_elem = e;
      }
    }
  }
  for (const int32_t i : free_ends_)
    if (mass[i] > 0.0 && (sum_k_[i] > 0.0 || sum_c_[i] > 0.0)) {
      const double step = discrete::critical_time_step(mass[i], sum_k_[i], sum_c_[i]);
      if (step < dt_min) dt_min = step;  // dt_elem keeps the stiffest single element
    }
  for (int bi = 0; bi < nb; ++bi) {
    // Largest eigenvalues of M^-1/2 K M^-1/2 and M^-1/2 C M^-1/2, M = diag(m, m, m, I(t)).
    const rigid::RigidBody& body = rigids_->body(bi);
    const Eigen::Matrix3d Rg = rigids_->state(bi).R;
    Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();  // M^-1/2
    S.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / std::sqrt(body.m);
    Eigen::Vector3d inv_sqrt_i;
    for (int k = 0; k < 3; ++k) inv_sqrt_i[k] = body.Ib[k] > 0.0 ? 1.0 / std::sqrt(body.Ib[k]) : 0.0;
    S.bottomRightCorner<3, 3>() = Rg * inv_sqrt_i.asDiagonal() * Rg.transpose();
    auto lambda_max = [&](const std::array<double, 21>& P) {
      Eigen::Matrix<double, 6, 6> A;
      int q = 0;
      for (int i = 0; i < 6; ++i)
        for (int j = i; j < 6; ++j, ++q) A(i, j) = A(j, i) = P[q];
      const Eigen::Matrix<double, 6, 6> B = S * A * S;
      return Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(B, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
    };
    const bool implicit = bi < static_cast<int>(implicit_.size()) && implicit_[bi];
    const double lk = lambda_max(body_k_[bi]), lc = implicit ? 0.0 : lambda_max(body_c_[bi]);
    if (lk > 0.0 || lc > 0.0) {
      const double step = discrete::critical_time_step(1.0, std::max(lk, 0.0), std::max(lc, 0.0));
      if (step < dt_min) dt_min = step;
    }
  }
  return dt_min;
}

}  // namespace neckdyn
