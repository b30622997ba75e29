// Ogden hyperelasticity (LS-DYNA 077_O form) with a Prony-series viscoelastic stress, as small
// pure functions on one material point. Equations: docs/theory.md, "Materials".
//
//   W(C) = sum_j mu_j/alpha_j * sum_i (lbar_i^alpha_j - 1) + K/2 (J - 1)^2,  lbar_i = J^(-1/3) l_i
//   S_visc(t) = sum_k 2 G_k h_k(t),  h_k(t) = int_0^t exp(-beta_k (t - s)) dE/ds ds
//
// *MAT_ELASTIC on solids uses the same kernel with one term (mu = G, alpha = 2): a compressible
// neo-Hookean solid, identical to linear elasticity at small strain.
#pragma once

#include <algorithm>
#include <array>
#include <type_traits>

#include "neckdyn/materials/point_lanes.hpp"
#include "neckdyn/simd/lanes.hpp"

namespace neckdyn {

struct MatOgden;
struct MatElastic;

// Voigt order used everywhere for symmetric tensors: xx yy zz xy yz zx.
using Sym6 = std::array<double, 6>;

struct OgdenParams {
  double rho = 0;
  double K = 0;    // bulk modulus
  double G0 = 0;   // initial shear modulus, 1/2 sum mu alpha
  int nterms = 0;
  std::array<double, 8> mu{}, alpha{};
  int nprony = 0;
  std::array<double, 6> G{}, beta{};
};

OgdenParams make_ogden_params(const MatOgden& m);
OgdenParams make_elastic_params(const MatElastic& m);

// History of one integration point: the Green strain of the last update and one symmetric
// tensor per Prony term.
struct PronyState {
  Sym6 E_prev{};
  std::array<Sym6, 6> h{};
};

// Isochoric (deviatoric) Ogden response at the right Cauchy-Green tensor C (Voigt).
struct OgdenIso {
  Sym6 S{};                 // second Piola-Kirchhoff stress of the isochoric part
  double W = 0;             // isochoric strain energy per reference volume
  double lambda[3]{};       // principal stretches, descending
  double shear_tangent = 0; // an upper estimate of the current shear stiffness, for wave speed
};
OgdenIso ogden_isochoric(const OgdenParams& p, const Sym6& C);

// The same response on kOgdenLanes points at once (PointLanes, point_lanes.hpp): the kernel
// the element batches use, vectorised across the lanes (the transcendentals on SIMD lanes).
// ogden_isochoric() is this kernel with one lane used, so both give the same numbers. Each
// lane's result depends on that lane's C only. Unused lanes must hold a valid C (e.g. the
// identity). Eigen path: closed-form (trigonometric) value of the most isolated eigenvalue of the
// deviator, its eigenvector from cross products, a Jacobi rotation in the complementary plane,
// Rayleigh quotients for the eigenvalues (docs/theory.md, "Materials").
inline constexpr int kOgdenLanes = kPointLanes;
using OgdenLanes = PointLanes;
void ogden_isochoric_lanes(const OgdenParams& p, OgdenLanes& L);

// Volumetric part: pressure-like scalar p = dU/dJ = K (J - 1), energy U = K/2 (J - 1)^2.
// The PK2 volumetric stress is J p C^-1.
inline double volumetric_dUdJ(const OgdenParams& p, double J) { return p.K * (J - 1.0); }
inline double volumetric_energy(const OgdenParams& p, double J) {
  return 0.5 * p.K * (J - 1.0) * (J - 1.0);
}

// Advances the Prony history to Green strain E_new over dt (exact for a constant strain rate over
// the step, stable for any dt) and returns the viscous PK2 stress. No-op (zero) if nprony == 0.
Sym6 prony_update(const OgdenParams& p, const Sym6& E_new, double dt, PronyState& st);

// The per-term factors of the recursion for one step dt: decay exp(-beta dt) and ramp
// (1 - exp(-beta dt))/(beta dt). They depend on dt only, so a batch computes them once per pass.
struct PronyFactors {
  std::array<double, 6> decay{}, ramp{};
};
PronyFactors prony_factors(const OgdenParams& p, double dt);
// The same update as above with precomputed factors.
Sym6 prony_update(const OgdenParams& p, const PronyFactors& f, const Sym6& E_new, PronyState& st);

// The recursion on compact storage (what the element batches hold): h = nprony tensors of 6
// doubles, dE = E_new - E_prev; writes the viscous PK2 stress to Sv. Same arithmetic, in the
// same order, as prony_update().
inline void prony_advance(const OgdenParams& p, const PronyFactors& f, const double* dE,
                          double* h, double* Sv) {
  for (int c = 0; c < 6; ++c) Sv[c] = 0.0;
  for (int k = 0; k < p.nprony; ++k) {
    const double decay = f.decay[k], ramp = f.ramp[k];
    const double twoG = 2.0 * p.G[k];
    double* hk = h + 6 * k;
    for (int c = 0; c < 6; ++c) {
      hk[c] = decay * hk[c] + ramp * dE[c];
      Sv[c] += twoG * hk[c];
    }
  }
}

// Dilatational wave speed for the time step: sqrt((K + 4/3 G_t)/rho), G_t = shear tangent.
double wave_speed(const OgdenParams& p, double shear_tangent);

// *MAT_OGDEN_RUBBER and *MAT_ELASTIC (on solids) as a solid material value (the interface:
// solid_material.hpp). History per point: the nprony Prony tensors h_k.
struct OgdenMaterial {
  OgdenParams p;
  PronyFactors f{};  // of the current pass (begin_pass)

  OgdenMaterial() = default;
  OgdenMaterial(const OgdenParams& q) : p(q) {}  // NOLINT: implicit, the parameters are the value

  static constexpr int kMaxHistory = 36;
  void begin_pass(double dt) { f = prony_factors(p, dt); }
  int history_size() const { return 6 * std::max(p.nprony, 0); }
  double density() const { return p.rho; }
  double bulk_modulus() const { return p.K; }
  double initial_shear_modulus() const { return p.G0; }
  void elastic_lanes(PointLanes& L) const { ogden_isochoric_lanes(p, L); }

  // S = S_el + sum_k 2 G_k h_k, h_k advanced by the recursion of prony_advance (same arithmetic)
  template <class V>
  [[gnu::always_inline]] inline void stress(const V* dE, const V* S_el, V* h, V* S) const {
    V Sv[6];
    for (int c = 0; c < 6; ++c) Sv[c] = simd::splat<V>(0.0);
    for (int k = 0; k < p.nprony; ++k) {
      const V decay = simd::splat<V>(f.decay[k]), ramp = simd::splat<V>(f.ramp[k]);
      const V twoG = simd::splat<V>(2.0 * p.G[k]);
      for (int c = 0; c < 6; ++c) {
        V& hk = h[6 * k + c];
        hk = decay * hk + ramp * dE[c];
        Sv[c] += twoG * hk;
      }
    }
    for (int c = 0; c < 6; ++c) S[c] = S_el[c] + Sv[c];
  }
  template <class V>
  [[gnu::always_inline]] inline V pressure(V J) const {  // volumetric_dUdJ()
    return simd::splat<V>(p.K) * (J - 1.0);
  }
  // one point: wave_speed() above (the function every scalar caller uses)
  template <class V>
  [[gnu::always_inline]] inline V wave_speed(V shear_tangent) const {
    if constexpr (std::is_same_v<V, double>)
      return neckdyn::wave_speed(p, shear_tangent);
    else
      return simd::sqrt((simd::splat<V>(p.K) + 4.0 / 3.0 * shear_tangent) / simd::splat<V>(p.rho));
  }
};
OgdenMaterial make_solid_material(const MatOgden& m);
OgdenMaterial make_solid_material(const MatElastic& m);

}  // namespace neckdyn
