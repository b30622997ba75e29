// *MAT_176 (quasi-linear viscoelasticity) through the element batches, one element under a
// homogeneous deformation (every point of every formulation sees the same F), against closed
// forms written here:
//   instantaneous step        S = sum_k G_k ramp_k S_e(C)            (ramp_k -> 1 as dt -> 0)
//   relaxation after it       S(t) = sum_k G_k ramp_k exp(-beta_k t) S_e
//   constant stretch rate     S(t) = sum_k G_k int_0^t exp(-beta_k (t - s)) dS_e/ds ds (Gauss
//                             quadrature here; S_e(s) from the closed form)
//   objectivity               sigma(R F) = R sigma(F) R^T
// with, for diagonal C = diag(c_i) (hand calculation of docs/theory.md, "Quasi-linear
// viscoelasticity"): cb_i = J^(-2/3) c_i, e_i = (cb_i - 1)/2, sb_i = sum_n C_n e_i^n,
// S_e,i = J^(-2/3) (sb_i - 1/3 (sum_j sb_j cb_j) / cb_i), plus the volumetric J K (J - 1) / c_i.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/materials/qlv.hpp"
#include "neckdyn/materials/tensor.hpp"

namespace {

using namespace neckdyn;
using Eigen::Matrix3d;
using Eigen::Vector3d;

QlvMaterial muscle_qlv(int form = 0) {
  QlvMaterial m;
  m.rho = 1100;
  m.K = 5.0e6;
  m.nterms = 2;
  m.G = {0.6, 0.4};
  m.beta = {100.0, 1000.0};
  m.C = {2.0e4, 1.0e4, 3.0e4, 0, 0, 0};
  m.form = form;
  return m;
}

// Elastic isochoric PK2 (diagonal) at stretches a (principal axes = coordinate axes).
std::array<double, 3> elastic_S(const QlvMaterial& m, const std::array<double, 3>& a) {
  const double J = a[0] * a[1] * a[2];
  const double jm23 = std::pow(J, -2.0 / 3.0);
  double cb[3], sb[3], tr = 0;
  for (int i = 0; i < 3; ++i) {
    cb[i] = jm23 * a[i] * a[i];
    const double e = 0.5 * (cb[i] - 1.0);
    sb[i] = 0;
    for (int n = 0; n < 6; ++n) sb[i] += m.C[n] * std::pow(e, n + 1);
    tr += sb[i] * cb[i];
  }
  std::array<double, 3> S;
  for (int i = 0; i < 3; ++i) S[i] = jm23 * (sb[i] - tr / 3.0 / cb[i]);
  return S;
}

// Cauchy stress (diagonal) from the deviatoric PK2 Sd (diagonal) and the volumetric part.
std::array<double, 3> cauchy(const QlvMaterial& m, const std::array<double, 3>& a,
                             const std::array<double, 3>& Sd) {
  const double J = a[0] * a[1] * a[2];
  std::array<double, 3> s;
  for (int i = 0; i < 3; ++i) {
    const double Si = Sd[i] + J * m.K * (J - 1.0) / (a[i] * a[i]);
    s[i] = a[i] * a[i] * Si / J;
  }
  return s;
}

struct OneElement {
  std::vector<double> X;
  std::array<int32_t, 8> conn{};
  SolidFormulation form;
};

OneElement element_of(SolidFormulation form) {
  OneElement o;
  o.form = form;
  const double L = 0.01;
  if (form == SolidFormulation::WedgeSelectiveReduced) {
    const double p[6][3] = {{0, 0, 0}, {L, 0, 0}, {0, L, 0}, {0, 0, L}, {L, 0, L}, {0, L, L}};
    for (auto& q : p) o.X.insert(o.X.end(), q, q + 3);
    o.conn = {0, 1, 2, 3, 4, 5, 0, 0};
  } else {
    const int nat[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                           {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (auto& q : nat)
      for (int i = 0; i < 3; ++i) o.X.push_back(L * q[i]);
    o.conn = {0, 1, 2, 3, 4, 5, 6, 7};
  }
  return o;
}

SolidBatch batch_of(const OneElement& o, const QlvMaterial& m) {
  SolidBatchInit in;
  in.form = o.form;
  in.mat = m;
  in.hg.ihq = 4;
  in.hg.qm = 0.1;
  in.conn = {o.conn};
  in.element = {0};
  return SolidBatch(in, o.X.data());
}

std::vector<double> deformed(const OneElement& o, const Matrix3d& F) {
  std::vector<double> x(o.X.size());
  for (size_t n = 0; n < o.X.size() / 3; ++n) {
    const Vector3d y = F * Vector3d(&o.X[3 * n]);
    for (int i = 0; i < 3; ++i) x[3 * n + i] = y(i);
  }
  return x;
}

double ramp(double x) { return x != 0 ? -std::expm1(-x) / x : 1.0; }

const SolidFormulation kForms[] = {SolidFormulation::Hex1Point, SolidFormulation::HexSelectiveReduced,
                                   SolidFormulation::WedgeSelectiveReduced};

class Qlv : public ::testing::TestWithParam<SolidFormulation> {};

TEST_P(Qlv, InstantaneousStepThenPronyRelaxation) {
  for (int form : {0, 1}) {
    const QlvMaterial m = muscle_qlv(form);
    const OneElement o = element_of(GetParam());
    SolidBatch b = batch_of(o, m);
    const std::array<double, 3> a = {1.2, 1.0 / std::sqrt(1.2), 1.0 / std::sqrt(1.2) * 1.001};
    const std::vector<double> x = deformed(o, Eigen::Vector3d(a[0], a[1], a[2]).asDiagonal());
    const std::vector<double> v(x.size(), 0.0);
    const double dt0 = 1e-7, dt = 1e-4;
    ASSERT_LT(b.compute(x.data(), v.data(), dt0).failed, 0);
    const std::array<double, 3> Se = elastic_S(m, a);
    double t = 0;
    for (int pass = 0; pass < 30; ++pass) {
      // closed form: the step is taken linearly over dt0, then held for t
      std::array<double, 3> Sd{};
      for (int i = 0; i < 3; ++i) {
        Sd[i] = form == 1 ? Se[i] : 0.0;
        for (int k = 0; k < m.nterms; ++k)
          Sd[i] += m.G[k] * ramp(m.beta[k] * dt0) * std::exp(-m.beta[k] * t) * Se[i];
      }
      const std::array<double, 3> want = cauchy(m, a, Sd);
      const Sym6 got = b.cauchy_stress(0, x.data());
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(got[i], want[i], 1e-9 * std::abs(want[0]) + 1e-6)
            << "form " << form << " pass " << pass << " i " << i;
      if (pass == 0) {  // the instantaneous response: G(0) S_e (+ S_e for FORM = 1) to 1e-4
        const double g0 = m.G[0] + m.G[1] + (form == 1 ? 1.0 : 0.0);
        const std::array<double, 3> inst = cauchy(m, a, {g0 * Se[0], g0 * Se[1], g0 * Se[2]});
        EXPECT_NEAR(got[0] - got[1], inst[0] - inst[1], 1e-4 * std::abs(inst[0] - inst[1]));
      }
      ASSERT_LT(b.compute(x.data(), v.data(), dt).failed, 0);
      t += dt;
    }
  }
}

TEST_P(Qlv, ConstantStretchRateMatchesHereditaryIntegral) {
  const QlvMaterial m = muscle_qlv(0);
  const OneElement o = element_of(GetParam());
  SolidBatch b = batch_of(o, m);
  const double rate = 20.0, dt = 2e-6, T = 0.01;  // stretch 1 -> 1.2 in 10 ms
  auto stretches = [&](double s) {
    const double l = 1.0 + rate * s;
    return std::array<double, 3>{l, 1.0 / std::sqrt(l), 1.0 / std::sqrt(l)};
  };
  const int n = static_cast<int>(std::lround(T / dt));
  std::vector<double> v(o.X.size(), 0.0);
  std::vector<double> x;
  for (int p = 1; p <= n; ++p) {
    const auto a = stretches(p * dt);
    x = deformed(o, Eigen::Vector3d(a[0], a[1], a[2]).asDiagonal());
    ASSERT_LT(b.compute(x.data(), v.data(), dt).failed, 0);
  }
  // reference: h_k,i(T) = int_0^T exp(-beta_k (T - s)) dS_e,i/ds ds, 5-point Gauss on 400 pieces,
  // dS_e/ds by a central difference of the closed form
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
  std::array<double, 3> Sd{};
  const int pieces = 400;
  for (int q = 0; q < pieces; ++q) {
    const double a0 = T * q / pieces, a1 = T * (q + 1) / pieces;
    for (int g = 0; g < 5; ++g) {
      const double s = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * gx[g];
      const double w = 0.5 * (a1 - a0) * gw[g];
      const double hs = 1e-7;
      const auto Sp = elastic_S(m, stretches(s + hs)), Sm = elastic_S(m, stretches(s - hs));
      for (int k = 0; k < m.nterms; ++k)
        for (int i = 0; i < 3; ++i)
          Sd[i] += w * m.G[k] * std::exp(-m.beta[k] * (T - s)) * (Sp[i] - Sm[i]) / (2 * hs);
    }
  }
  const std::array<double, 3> want = cauchy(m, stretches(T), Sd);
  const Sym6 got = b.cauchy_stress(0, x.data());
  // the recursion is exact for S_e linear over each step: O(dt^2) from the curvature of S_e
  EXPECT_NEAR(got[0] - got[1], want[0] - want[1], 2e-4 * std::abs(want[0] - want[1]));
  EXPECT_GT(std::abs(want[0] - want[1]), 1e3);  // a real viscous stress was built up
}

TEST_P(Qlv, ObjectiveUnderRotation) {
  const QlvMaterial m = muscle_qlv(0);
  const OneElement o = element_of(GetParam());
  const Matrix3d U = (Matrix3d() << 1.15, 0.05, 0.0, 0.05, 0.92, 0.03, 0.0, 0.03, 0.97).finished();
  const Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  SolidBatch b0 = batch_of(o, m), b1 = batch_of(o, m);
  const std::vector<double> v(o.X.size(), 0.0);
  const std::vector<double> x0 = deformed(o, U), x1 = deformed(o, R * U);
  for (double dt : {1e-5, 1e-4, 1e-4}) {  // step, then relaxation: the history is objective too
    ASSERT_LT(b0.compute(x0.data(), v.data(), dt).failed, 0);
    ASSERT_LT(b1.compute(x1.data(), v.data(), dt).failed, 0);
  }
  const Matrix3d s0 = sym_to_mat(b0.cauchy_stress(0, x0.data()));
  const Matrix3d s1 = sym_to_mat(b1.cauchy_stress(0, x1.data()));
  const Matrix3d want = R * s0 * R.transpose();
  EXPECT_GT(s0.norm(), 1e3);
  EXPECT_LT((s1 - want).norm(), 1e-9 * s0.norm());
}

INSTANTIATE_TEST_SUITE_P(Forms, Qlv, ::testing::ValuesIn(kForms));

// The stable step at rest uses the instantaneous small-strain moduli: c^2 = (K + 4/3 G(0) C1/2)/rho.
TEST(QlvMaterial, WaveSpeedAtRest) {
  const QlvMaterial m = muscle_qlv(0);
  const double Gt = point_shear_tangent(m, sym_identity());
  EXPECT_NEAR(Gt, 0.5 * m.C[0] * (m.G[0] + m.G[1]), 1e-9 * m.C[0]);
  EXPECT_NEAR(m.wave_speed(Gt), std::sqrt((m.K + 4.0 / 3.0 * 0.5 * m.C[0] * (m.G[0] + m.G[1])) / m.rho), 1e-9);
}

// Principal stretches of a sheared C against Eigen's eigenvalues.
TEST(QlvMaterial, StretchesOfC) {
  const QlvMaterial m = muscle_qlv(0);
  const Matrix3d F = (Matrix3d() << 1.3, 0.2, 0.0, 0.0, 0.9, 0.1, 0.05, 0.0, 1.1).finished();
  const Matrix3d C = F.transpose() * F;
  PointLanes L;
  for (int l = 0; l < kPointLanes; ++l)
    for (int c = 0; c < 6; ++c) L.C[c][l] = mat_to_sym(C)[c];
  m.elastic_lanes(L);
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(C);
  EXPECT_NEAR(L.lambda[0][3], std::sqrt(es.eigenvalues()(2)), 1e-12);
  EXPECT_NEAR(L.lambda[2][3], std::sqrt(es.eigenvalues()(0)), 1e-12);
  EXPECT_NEAR(L.log_lambda_max[5], 0.5 * std::log(es.eigenvalues()(2)), 1e-12);
}

}  // namespace
