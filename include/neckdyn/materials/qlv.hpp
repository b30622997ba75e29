// *MAT_QUASILINEAR_VISCOELASTIC (*MAT_176): Fung's quasi-linear viscoelasticity as a solid
// material value (the interface: solid_material.hpp). Equations: docs/theory.md, "Quasi-linear
// viscoelasticity"; the deck's fields and the deviations from LS-DYNA: docs/keywords.md.
//
//   instantaneous elastic response (isochoric): S_e = J^(-2/3) DEV(sum_i C_i Ebar^i),
//     Ebar = (Cbar - I)/2, Cbar = J^(-2/3) C, DEV(A) = A - 1/3 (A : Cbar) Cbar^-1
//     (hyperelastic: Wbar = sum_i C_i tr(Ebar^(i+1)) / (i+1))
//   hereditary integral: S(t) = int_0^t G(t - s) dS_e/ds ds (FORM = 0), G(t) = sum_k G_k exp(-beta_k t)
//     FORM = 1: S(t) = S_e(t) + int_0^t G(t - s) dS_e/ds ds (relaxes to the elastic response)
//   volumetric: dU/dJ = K (J - 1), as the Ogden material.
//
// h_k(t) = int_0^t exp(-beta_k (t - s)) dS_e/ds ds advances by the recursion of the Prony terms
// (exact for S_e linear in time over a step): h_k <- exp(-beta_k dt) h_k + ramp_k dS_e.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "neckdyn/materials/point_lanes.hpp"
#include "neckdyn/model/model.hpp"
#include "neckdyn/simd/lanes.hpp"

namespace neckdyn {

struct QlvMaterial {
  static constexpr int kMaxTerms = 12;  // G_k, BETA_k pairs
  static constexpr int kMaxCoefficients = 6;  // C_1 .. C_6
  double rho = 0, K = 0;
  int nterms = 0;
  std::array<double, kMaxTerms> G{}, beta{};
  std::array<double, kMaxCoefficients> C{};
  int form = 0;  // 0: relaxes to zero stress; 1: to the elastic response
  std::array<double, kMaxTerms> decay{}, ramp{};  // of the current pass (begin_pass)

  // History per point: the elastic PK2 S_e of the last pass, then h_k (6 doubles each).
  static constexpr int kMaxHistory = 6 * (1 + kMaxTerms);
  int history_size() const { return 6 * (1 + nterms); }
  double density() const { return rho; }
  double bulk_modulus() const { return K; }
  // multiplier of the elastic response at an instantaneous step: G(0) (+ 1 for FORM = 1)
  double instantaneous_factor() const {
    double g = form == 1 ? 1.0 : 0.0;
    for (int k = 0; k < nterms; ++k) g += G[k];
    return g;
  }
  // small-strain shear modulus of the instantaneous response: G(0) C_1 / 2
  double initial_shear_modulus() const { return 0.5 * C[0] * instantaneous_factor(); }

  void begin_pass(double dt) {
    for (int k = 0; k < nterms; ++k) {
      const double x = beta[k] * dt;
      decay[k] = std::exp(-x);
      ramp[k] = x != 0.0 ? -std::expm1(-x) / x : 1.0;  // (1 - exp(-x)) / x, limit 1
    }
  }

  void elastic_lanes(PointLanes& L) const {
    using simd::f64x8;
    const f64x8 C0 = simd::load8(L.C[0]), C1 = simd::load8(L.C[1]), C2 = simd::load8(L.C[2]),
                C3 = simd::load8(L.C[3]), C4 = simd::load8(L.C[4]), C5 = simd::load8(L.C[5]);
    // det C, C^-1 (cofactors), J^(-2/3) = det(C)^(-1/3)
    const f64x8 k00 = C1 * C2 - C4 * C4, k11 = C0 * C2 - C5 * C5, k22 = C0 * C1 - C3 * C3;
    const f64x8 k01 = C4 * C5 - C3 * C2, k12 = C3 * C5 - C0 * C4, k20 = C3 * C4 - C1 * C5;
    const f64x8 det = C0 * k00 + C3 * k01 + C5 * k20;
    const f64x8 idet = 1.0 / det;
    const f64x8 Ci[6] = {k00 * idet, k11 * idet, k22 * idet, k01 * idet, k12 * idet, k20 * idet};
    const f64x8 jm23 = 1.0 + simd::expm1(simd::log(det) * (-1.0 / 3.0));
    const f64x8 Cb[6] = {jm23 * C0, jm23 * C1, jm23 * C2, jm23 * C3, jm23 * C4, jm23 * C5};
    const f64x8 E[6] = {0.5 * (Cb[0] - 1.0), 0.5 * (Cb[1] - 1.0), 0.5 * (Cb[2] - 1.0),
                        0.5 * Cb[3], 0.5 * Cb[4], 0.5 * Cb[5]};
    // Sbar = sum_i C_i Ebar^i, Wbar = sum_i C_i tr(Ebar^(i+1)) / (i+1)
    int nc = 0;
    for (int i = 0; i < kMaxCoefficients; ++i)
      if (C[i] != 0.0) nc = i + 1;
    f64x8 P[6], Sb[6], W = simd::splat8(0.0);
    for (int c = 0; c < 6; ++c) {
      P[c] = E[c];
      Sb[c] = simd::splat8(0.0);
    }
    for (int i = 1; i <= nc; ++i) {  // P = Ebar^i
      f64x8 Q[6];  // Ebar^(i+1)
      mul_sym(P, E, Q);
      for (int c = 0; c < 6; ++c) Sb[c] += C[i - 1] * P[c];
      W += (C[i - 1] / (i + 1)) * (Q[0] + Q[1] + Q[2]);
      for (int c = 0; c < 6; ++c) P[c] = Q[c];
    }
    // S_e = jm23 Sbar - 1/3 (Sbar : Cbar) C^-1 (Cbar^-1 = J^(2/3) C^-1)
    const f64x8 tr = (Sb[0] * Cb[0] + Sb[1] * Cb[1] + Sb[2] * Cb[2] +
                      2.0 * (Sb[3] * Cb[3] + Sb[4] * Cb[4] + Sb[5] * Cb[5])) * (1.0 / 3.0);
    for (int c = 0; c < 6; ++c) simd::store8(L.S[c], jm23 * Sb[c] - tr * Ci[c]);
    simd::store8(L.W, W);
    // shear tangent (upper estimate), times the instantaneous factor: 1/2 sum_i i |C_i| n^(i-1)
    // with n = |Ebar| >= the largest |eigenvalue|, plus |Sbar| for the initial-stress term
    const f64x8 n = simd::sqrt(E[0] * E[0] + E[1] * E[1] + E[2] * E[2] +
                               2.0 * (E[3] * E[3] + E[4] * E[4] + E[5] * E[5]));
    f64x8 t = simd::splat8(0.0), np = simd::splat8(1.0);
    for (int i = 1; i <= nc; ++i) {
      t += (0.5 * i * std::abs(C[i - 1])) * np;
      np = np * n;
    }
    const f64x8 sn = simd::sqrt(Sb[0] * Sb[0] + Sb[1] * Sb[1] + Sb[2] * Sb[2] +
                                2.0 * (Sb[3] * Sb[3] + Sb[4] * Sb[4] + Sb[5] * Sb[5]));
    simd::store8(L.shear_tangent, instantaneous_factor() * (t + sn));
    // principal stretches from the eigenvalues of C (trigonometric form)
    const f64x8 m = (C0 + C1 + C2) * (1.0 / 3.0);
    const f64x8 b0 = C0 - m, b1 = C1 - m, b2 = C2 - m;
    const f64x8 p2 = (b0 * b0 + b1 * b1 + b2 * b2 + 2.0 * (C3 * C3 + C4 * C4 + C5 * C5)) * (1.0 / 6.0);
    const f64x8 pp = simd::sqrt(p2);
    const f64x8 db = b0 * (b1 * b2 - C4 * C4) - C3 * (C3 * b2 - C4 * C5) + C5 * (C3 * C4 - b1 * C5);
    const simd::m64x8 iso = p2 > 1e-300 * (m * m);
    const f64x8 r = simd::select(iso, 0.5 * db / (p2 * pp), simd::splat8(0.0));
    const f64x8 ph = simd::acos(simd::min(simd::max(r, simd::splat8(-1.0)), simd::splat8(1.0))) * (1.0 / 3.0);
    constexpr double kTwoPiThird = 2.0943951023931954923;
    const f64x8 e1 = m + 2.0 * pp * simd::cos(ph);
    const f64x8 e3 = m + 2.0 * pp * simd::cos(ph + kTwoPiThird);
    const f64x8 e2 = 3.0 * m - e1 - e3;
    simd::store8(L.lambda[0], simd::sqrt(e1));
    simd::store8(L.lambda[1], simd::sqrt(simd::max(e2, e3)));
    simd::store8(L.lambda[2], simd::sqrt(e3));
    simd::store8(L.log_lambda_max, 0.5 * simd::log(e1));
  }

  // dS_e = S_el - S_e(last pass); h_k <- decay_k h_k + ramp_k dS_e; S = sum_k G_k h_k (+ S_el)
  template <class V>
  [[gnu::always_inline]] inline void stress(const V* dE, const V* S_el, V* h, V* S) const {
    (void)dE;
    V dS[6];
    for (int c = 0; c < 6; ++c) {
      dS[c] = S_el[c] - h[c];
      h[c] = S_el[c];
      S[c] = form == 1 ? S_el[c] : simd::splat<V>(0.0);
    }
    for (int k = 0; k < nterms; ++k) {
      const V dk = simd::splat<V>(decay[k]), rk = simd::splat<V>(ramp[k]), gk = simd::splat<V>(G[k]);
      V* hk = h + 6 * (k + 1);
      for (int c = 0; c < 6; ++c) {
        hk[c] = dk * hk[c] + rk * dS[c];
        S[c] += gk * hk[c];
      }
    }
  }
  template <class V>
  [[gnu::always_inline]] inline V pressure(V J) const {
    return simd::splat<V>(K) * (J - 1.0);
  }
  template <class V>
  [[gnu::always_inline]] inline V wave_speed(V shear_tangent) const {
    return simd::sqrt((simd::splat<V>(K) + 4.0 / 3.0 * shear_tangent) / simd::splat<V>(rho));
  }

 private:
  // Q = A B for symmetric A, B that commute (powers of one tensor), Voigt
  static void mul_sym(const simd::f64x8* A, const simd::f64x8* B, simd::f64x8* Q) {
    Q[0] = A[0] * B[0] + A[3] * B[3] + A[5] * B[5];
    Q[1] = A[3] * B[3] + A[1] * B[1] + A[4] * B[4];
    Q[2] = A[5] * B[5] + A[4] * B[4] + A[2] * B[2];
    Q[3] = A[0] * B[3] + A[3] * B[1] + A[5] * B[4];
    Q[4] = A[3] * B[5] + A[1] * B[4] + A[4] * B[2];
    Q[5] = A[5] * B[0] + A[4] * B[3] + A[2] * B[5];
  }
};

inline QlvMaterial make_solid_material(const MatQlv& m) {
  QlvMaterial q;
  q.rho = m.rho;
  q.K = m.K;
  q.nterms = std::clamp(m.nterms, 0, QlvMaterial::kMaxTerms);
  for (int k = 0; k < q.nterms; ++k) {
    q.G[k] = m.g[k];
    q.beta[k] = m.beta[k];
  }
  for (int i = 0; i < QlvMaterial::kMaxCoefficients; ++i) q.C[i] = m.c[i];
  q.form = m.form;
  return q;
}

}  // namespace neckdyn
