// Ogden (LS-DYNA 077_O form) isochoric response and Prony-series viscoelastic update.
// Equations as implemented: docs/theory.md, "Materials".
// Compiled with -fno-math-errno -fno-trapping-math (src/elements/sources.cmake): value-safe
// flags (sqrt without errno, no FP-trap assumptions) for the branch-free vector code below.
#include "neckdyn/materials/ogden.hpp"

#include <algorithm>
#include <cmath>

#include "neckdyn/materials/tensor.hpp"
#include "neckdyn/model/model.hpp"
#include "neckdyn/simd/lanes.hpp"

namespace neckdyn {

OgdenParams make_ogden_params(const MatOgden& m) {
  OgdenParams p;
  p.rho = m.rho;
  p.G0 = m.shear_modulus();
  p.K = m.bulk_modulus();
  p.nterms = std::clamp(m.nterms, 0, 8);
  for (int j = 0; j < p.nterms; ++j) {
    p.mu[j] = m.mu[j];
    p.alpha[j] = m.alpha[j];
  }
  p.nprony = std::clamp(m.nprony, 0, 6);
  for (int k = 0; k < p.nprony; ++k) {
    p.G[k] = m.gi[k];
    p.beta[k] = m.betai[k];
  }
  return p;
}

// Compressible neo-Hookean: one Ogden term mu = G, alpha = 2 (W = G/2 (I1bar - 3)), K from E, nu.
OgdenParams make_elastic_params(const MatElastic& m) {
  OgdenParams p;
  p.rho = m.rho;
  const double G = m.E / (2.0 * (1.0 + m.pr));
  p.G0 = G;
  p.K = m.E / (3.0 * (1.0 - 2.0 * m.pr));
  p.nterms = 1;
  p.mu[0] = G;
  p.alpha[0] = 2.0;
  return p;
}

// ---- the lanes ------------------------------------------------------------------------------
// The kernel works on all kOgdenLanes = 8 lanes at once as simd::f64x8 (two AVX registers):
// every intermediate stays in registers, the two halves are two independent dependency chains
// (the kernel is latency-bound), and each operation is the same element-wise IEEE operation on
// every lane, so a lane's result depends on its C only (neckdyn/simd/lanes.hpp).
namespace {
static_assert(kOgdenLanes == 8, "the lane kernel is written for 8 lanes");
using V = simd::f64x8;
using M = simd::m64x8;

// (1 + y)^n - 1 for an integer n, 1 <= n <= 32, on the "minus one" form (full relative accuracy
// at small y, no cancellation): squaring is (1 + y)^2 - 1 = y y + 2 y, a product of two factors
// (1 + a)(1 + b) - 1 = a b + (a + b). Binary powering from the low bit; n comes from the
// material parameters, so the control flow does not depend on lane data.
inline V pow_minus_one(V y, int n) {
  V r = y;
  bool have = false;
  for (;;) {
    if (n & 1) {
      r = have ? r * y + (r + y) : y;
      have = true;
    }
    n >>= 1;
    if (n == 0) break;
    y = y * y + (y + y);
  }
  return r;
}

// n with alpha_j = n alpha_b exactly, 2 <= |n| <= 32; else 0.
inline int integer_ratio(double aj, double ab) {
  if (aj == 0.0 || ab == 0.0) return 0;
  const double r = aj / ab;
  if (!(std::abs(r) >= 2.0 && std::abs(r) <= 32.0) || r != std::nearbyint(r) || r * ab != aj)
    return 0;
  return static_cast<int>(r);
}

// Evaluation plan of the terms: terms whose alpha is an exact integer multiple n
// (2 <= |n| <= 32) of the alpha of a term evaluated by expm1 get m = lbar^alpha - 1 from that
// term's m by the exact identity lbar^(n a) = (lbar^a)^n, on the minus-one form
// (pow_minus_one); all others use expm1. A term is a possible base only if its own alpha is no
// such multiple (no chains). order: the expm1 terms first, then those derived from them.
struct TermPlan {
  int nt = -1;
  double alpha[8]{};
  int base[8], power[8], order[8];
};

void make_term_plan(const OgdenParams& p, TermPlan& t) {
  const int nt = p.nterms;
  t.nt = nt;
  int ratio[8][8];
  bool derivable[8];
  for (int j = 0; j < nt; ++j) {
    t.alpha[j] = p.alpha[j];
    derivable[j] = false;
    for (int b = 0; b < nt; ++b) {
      ratio[j][b] = b != j ? integer_ratio(p.alpha[j], p.alpha[b]) : 0;
      derivable[j] |= ratio[j][b] != 0;
    }
  }
  int no = 0;
  for (int j = 0; j < nt; ++j) {
    t.base[j] = -1;
    t.power[j] = 0;
    for (int b = 0; b < nt && derivable[j]; ++b)
      if (ratio[j][b] != 0 && !derivable[b]) {
        t.base[j] = b;
        t.power[j] = ratio[j][b];
        break;
      }
    if (t.base[j] < 0) t.order[no++] = j;
  }
  for (int j = 0; j < nt; ++j)
    if (t.base[j] >= 0) t.order[no++] = j;
}

// The plan of the last parameters seen by this thread (a batch calls the kernel many times with
// one material): rebuilt whenever nterms or an alpha differs.
const TermPlan& term_plan(const OgdenParams& p) {
  thread_local TermPlan cached;
  bool same = cached.nt == p.nterms;
  for (int j = 0; j < p.nterms && same; ++j) same = cached.alpha[j] == p.alpha[j];
  if (!same) make_term_plan(p, cached);
  return cached;
}
}  // namespace

void ogden_isochoric_lanes(const OgdenParams& p, OgdenLanes& L) {
  constexpr double kPi = 3.14159265358979323846;
  const int nt = p.nterms;
  const TermPlan& plan = term_plan(p);
  const int *base = plan.base, *power = plan.power, *order = plan.order;
  const V C0 = simd::load8(L.C[0]), C1 = simd::load8(L.C[1]), C2 = simd::load8(L.C[2]),
          C3 = simd::load8(L.C[3]), C4 = simd::load8(L.C[4]),
          C5 = simd::load8(L.C[5]);
  // Deviator B = C - tr(C)/3 I, written 3 B_ii = (C_ii - C_jj) + (C_ii - C_kk) (no rounded
  // mean is subtracted), scaled by 1/p, p = sqrt(tr(B^2)/6): eigenvalues 2 cos(phi + 2 pi k/3),
  // phi = acos(det(B/p)/2)/3. With P = 9 tr(B^2) = sum (3 B_ii)^2 + 18 sum C_ij^2: Bn = B/p,
  // Bn_ii = (3 B_ii) k, Bn_ij = (3 C_ij) k, k = 1/(3 p) = sqrt(6/P).
  const V d0 = (C0 - C1) + (C0 - C2), d1 = (C1 - C2) + (C1 - C0), d2 = (C2 - C0) + (C2 - C1);
  const V P = d0 * d0 + d1 * d1 + d2 * d2 + 18.0 * (C3 * C3 + C4 * C4 + C5 * C5);
  // (Nearly) isotropic C (p <= 1e-150 tr(C)/3): any basis is an eigenbasis; Bn = 0 leads to the
  // coordinate axes.
  const V ttr = 1e-150 * (C0 + C1 + C2);
  const V zero = simd::splat8(0.0);
  const V k = simd::select(P > 6.0 * (ttr * ttr), simd::sqrt(6.0 / P), zero);
  const V k3 = 3.0 * k;
  const V n0 = d0 * k, n1 = d1 * k, n2 = d2 * k, n3 = C3 * k3, n4 = C4 * k3, n5 = C5 * k3;
  const V det = n0 * (n1 * n2 - n4 * n4) - n3 * (n3 * n2 - n4 * n5) + n5 * (n3 * n4 - n1 * n5);
  const V r = 0.5 * det;
  // phi / 3 in [0, pi/3] (the product by 1/3 is far below acos's own error)
  const V ph = simd::acos(simd::min(simd::max(r, simd::splat8(-1.0)), simd::splat8(1.0))) * (1.0 / 3.0);
  // The most isolated root: the largest (phi <= pi/6) or the smallest; gap >= half the spread.
  const V iso = 2.0 * simd::cos(simd::select(ph <= kPi / 6.0, ph, ph + 2.0 * kPi / 3.0));

  // Rows of Bn - iso I span the plane orthogonal to the isolated eigenvector: cross products.
  const V m0 = n0 - iso, m1 = n1 - iso, m2 = n2 - iso;
  // r0 = (m0, n3, n5), r1 = (n3, m1, n4), r2 = (n5, n4, m2)
  const V a0 = n3 * n4 - n5 * m1, a1 = n5 * n3 - m0 * n4, a2 = m0 * m1 - n3 * n3;  // r0 x r1
  const V c0 = m1 * m2 - n4 * n4, c1 = n4 * n5 - n3 * m2, c2 = n3 * n4 - m1 * n5;  // r1 x r2
  const V e0 = n4 * n5 - m2 * n3, e1 = m2 * m0 - n5 * n5, e2 = n5 * n3 - n4 * m0;  // r2 x r0
  const V na = a0 * a0 + a1 * a1 + a2 * a2, nc = c0 * c0 + c1 * c1 + c2 * c2,
          ne = e0 * e0 + e1 * e1 + e2 * e2;
  V v0 = a0, v1 = a1, v2 = a2, nv = na;
  const M sc = nc > nv;
  v0 = simd::select(sc, c0, v0); v1 = simd::select(sc, c1, v1);
  v2 = simd::select(sc, c2, v2); nv = simd::select(sc, nc, nv);
  const M se = ne > nv;
  v0 = simd::select(se, e0, v0); v1 = simd::select(se, e1, v1);
  v2 = simd::select(se, e2, v2); nv = simd::select(se, ne, nv);
  const V inv_v = 1.0 / simd::sqrt(nv);
  const V z0 = v0 * inv_v, z1 = v1 * inv_v, z2 = v2 * inv_v;  // isolated eigenvector
  // u orthogonal to z: e_k x z with k the axis least aligned with z (|u|^2 in [2/3, 1], not
  // normalised); w = z x u, |w| = |u|.
  const V az0 = simd::abs(z0), az1 = simd::abs(z1), az2 = simd::abs(z2);
  const M k0 = (az0 <= az1) & (az0 <= az2);
  const M k1 = ~k0 & (az1 <= az2);
  const V u0 = simd::select(k0, zero, simd::select(k1, z2, -z1));
  const V u1 = simd::select(k0, -z2, simd::select(k1, zero, z0));
  const V u2 = simd::select(k0, z1, simd::select(k1, -z0, zero));
  const V w0 = z1 * u2 - z2 * u1, w1 = z2 * u0 - z0 * u2, w2 = z0 * u1 - z1 * u0;
  // 2 x 2 block [A Bo; Bo D] of Bn in (u, w) (times |u|^2) and its Jacobi rotation:
  // t = tan(theta) = sign(zeta) / (|zeta| + sqrt(1 + zeta^2)), zeta = (D - A) / (2 Bo) = h/g, is
  // t = s/den with den = |h| + sqrt(h^2 + g^2), s = sign(zeta) |g|; the rotated vectors are kept
  // unnormalised, x = den u - s w, y = s u + den w (x = cos u - sin w, y = sin u + cos w scaled).
  const V Bu0 = n0 * u0 + n3 * u1 + n5 * u2, Bu1 = n3 * u0 + n1 * u1 + n4 * u2,
          Bu2 = n5 * u0 + n4 * u1 + n2 * u2;
  const V Bw0 = n0 * w0 + n3 * w1 + n5 * w2, Bw1 = n3 * w0 + n1 * w1 + n4 * w2,
          Bw2 = n5 * w0 + n4 * w1 + n2 * w2;
  const V A = u0 * Bu0 + u1 * Bu1 + u2 * Bu2;
  const V D = w0 * Bw0 + w1 * Bw1 + w2 * Bw2;
  const V g = (u0 * Bw0 + u1 * Bw1 + u2 * Bw2) + (w0 * Bu0 + w1 * Bu1 + w2 * Bu2);  // 2 Bo
  const V h = D - A;
  const V hg2 = h * h + g * g;
  // No rotation where the block is diagonal (Bo = 0) or the pair equal to 1e-100 (any basis).
  const M rot = (g != 0.0) & (hg2 > 1e-200);
  const V den = simd::select(rot, simd::abs(h) + simd::sqrt(hg2), simd::splat8(1.0));
  const V ag = simd::abs(g);
  // sign(zeta), zeta = +-0 counts as +
  const V s = simd::select(rot, simd::select(h * g < 0.0, -ag, ag), zero);
  const V x0 = den * u0 - s * w0, x1 = den * u1 - s * w1, x2 = den * u2 - s * w2;
  const V y0 = s * u0 + den * w0, y1 = s * u1 + den * w1, y2 = s * u2 + den * w2;
  // Eigenvalues of C as Rayleigh quotients (backward error ~eps |C|, positive).
  auto quad = [&](V f0, V f1, V f2) {
    return C0 * f0 * f0 + C1 * f1 * f1 + C2 * f2 * f2 +
           2.0 * (C3 * f0 * f1 + C4 * f1 * f2 + C5 * f2 * f0);
  };
  const V qx = quad(x0, x1, x2), qy = quad(y0, y1, y2);  // x^T C x, y^T C y
  const V cz = quad(z0, z1, z2);
  const V cx = qx / (x0 * x0 + x1 * x1 + x2 * x2), cy = qy / (y0 * y0 + y1 * y1 + y2 * y2);
  const V lx = simd::log(cx), ly = simd::log(cy), lz = simd::log(cz);

  // log lbar_i = e_i in difference form (equal stretches give exactly equal values):
  // e_i = ((l_i - l_j) + (l_i - l_k))/3 with l = log(c)/2, i.e. e_i = f_i / 6. Then the terms:
  // m_i = lbar_i^alpha - 1 = expm1(alpha e_i) = expm1((alpha / 6) f_i).
  const V fx = (lx - ly) + (lx - lz);
  const V fy = (ly - lz) + (ly - lx);
  V Tx = zero, Ty = zero, Tz = zero, W = zero, Gt = zero;  // T_i = 3 tau_i
  V mx[8], my[8], mz[8];  // m of every term (the bases of derived terms)
  for (int o = 0; o < nt; ++o) {
    const int j = order[o], b = base[j], n = power[j];
    const double a = p.alpha[j], mu = p.mu[j];
    if (a == 0.0) continue;  // limit alpha -> 0: mu * sum_i log lbar_i = 0
    V M0, M1, M2;
    if (b < 0) {
      const double a6 = a / 6.0;
      M0 = simd::expm1(a6 * fx);
      M1 = simd::expm1(a6 * fy);
      // lbar_x lbar_y lbar_z = 1 (e_x + e_y + e_z = 0): 1 + m_z = 1/((1 + m_x)(1 + m_y)), on the
      // minus-one form. z is the isolated (largest |e|) stretch, so its m keeps full relative
      // accuracy; the pair x, y that may coincide keeps the same formula for both.
      const V mxy = M0 * M1 + (M0 + M1);
      M2 = -mxy / (1.0 + mxy);
    } else {
      const int an = n < 0 ? -n : n;
      M0 = pow_minus_one(mx[b], an);
      M1 = pow_minus_one(my[b], an);
      M2 = pow_minus_one(mz[b], an);
      if (n < 0) {  // (1 + m)^-1 - 1 = -m / (1 + m)
        M0 = -M0 / (1.0 + M0);
        M1 = -M1 / (1.0 + M1);
        M2 = -M2 / (1.0 + M2);
      }
    }
    mx[j] = M0; my[j] = M1; mz[j] = M2;
    const double mu_a = mu / a, half_mua = 0.5 * std::abs(mu * a);
    Tx += mu * ((M0 - M1) + (M0 - M2));
    Ty += mu * ((M1 - M2) + (M1 - M0));
    Tz += mu * ((M2 - M0) + (M2 - M1));
    W += mu_a * (M0 + M1 + M2);
    Gt += half_mua * (1.0 + simd::max(simd::max(M0, M1), M2));
  }
  // S = sum_i tau_i / c_i N_i (x) N_i; for the unnormalised x, y: tau / (x^T C x) x (x) x.
  const V sx = Tx / (3.0 * qx), sy = Ty / (3.0 * qy), sz = Tz / (3.0 * cz);
  const V px0 = sx * x0, px1 = sx * x1, px2 = sx * x2;
  const V py0 = sy * y0, py1 = sy * y1, py2 = sy * y2;
  const V pz0 = sz * z0, pz1 = sz * z1, pz2 = sz * z2;
  simd::store8(L.S[0], px0 * x0 + py0 * y0 + pz0 * z0);
  simd::store8(L.S[1], px1 * x1 + py1 * y1 + pz1 * z1);
  simd::store8(L.S[2], px2 * x2 + py2 * y2 + pz2 * z2);
  simd::store8(L.S[3], px0 * x1 + py0 * y1 + pz0 * z1);
  simd::store8(L.S[4], px1 * x2 + py1 * y2 + pz1 * z2);
  simd::store8(L.S[5], px2 * x0 + py2 * y0 + pz2 * z0);
  simd::store8(L.W, W);
  // Material part bound plus the largest principal isochoric Kirchhoff stress (initial-stress
  // term of the acoustic tensor; max |tau_i| = max |T_i| / 3). At C = I: G0.
  simd::store8(L.shear_tangent,
               Gt + simd::max(simd::max(simd::abs(Tx), simd::abs(Ty)), simd::abs(Tz)) * (1.0 / 3.0));
  // stretches, descending (exact sorting network)
  const V hi01 = simd::max(cx, cy), lo01 = simd::min(cx, cy);
  const V hi = simd::max(hi01, cz), t = simd::min(hi01, cz);
  const V mid = simd::max(lo01, t), lo = simd::min(lo01, t);
  simd::store8(L.log_lambda_max, 0.5 * simd::max(simd::max(lx, ly), lz));  // log is monotonic
  simd::store8(L.lambda[0], simd::sqrt(hi));
  simd::store8(L.lambda[1], simd::sqrt(mid));
  simd::store8(L.lambda[2], simd::sqrt(lo));
}

OgdenIso ogden_isochoric(const OgdenParams& p, const Sym6& C) {
  OgdenLanes L;
  for (int l = 0; l < kOgdenLanes; ++l)
    for (int c = 0; c < 6; ++c) L.C[c][l] = c < 3 ? 1.0 : 0.0;
  for (int c = 0; c < 6; ++c) L.C[c][0] = C[c];
  ogden_isochoric_lanes(p, L);
  OgdenIso r;
  for (int c = 0; c < 6; ++c) r.S[c] = L.S[c][0];
  r.W = L.W[0];
  for (int i = 0; i < 3; ++i) r.lambda[i] = L.lambda[i][0];
  r.shear_tangent = L.shear_tangent[0];
  return r;
}

namespace {
// (1 - exp(-x)) / x; expm1 keeps full relative accuracy as x -> 0; limit 1 at x = 0.
inline double relax_ramp_factor(double x) { return x != 0.0 ? -std::expm1(-x) / x : 1.0; }
}  // namespace

PronyFactors prony_factors(const OgdenParams& p, double dt) {
  PronyFactors f;
  for (int k = 0; k < p.nprony; ++k) {
    const double x = p.beta[k] * dt;
    f.decay[k] = std::exp(-x);
    f.ramp[k] = relax_ramp_factor(x);
  }
  return f;
}

Sym6 prony_update(const OgdenParams& p, const PronyFactors& f, const Sym6& E_new, PronyState& st) {
  Sym6 Sv{};
  if (p.nprony <= 0) {
    st.E_prev = E_new;
    return Sv;
  }
  double dE[6];
  for (int c = 0; c < 6; ++c) dE[c] = E_new[c] - st.E_prev[c];
  double h[36];
  for (int k = 0; k < p.nprony; ++k)
    for (int c = 0; c < 6; ++c) h[6 * k + c] = st.h[k][c];
  prony_advance(p, f, dE, h, Sv.data());
  for (int k = 0; k < p.nprony; ++k)
    for (int c = 0; c < 6; ++c) st.h[k][c] = h[6 * k + c];
  st.E_prev = E_new;
  return Sv;
}

Sym6 prony_update(const OgdenParams& p, const Sym6& E_new, double dt, PronyState& st) {
  return prony_update(p, prony_factors(p, dt), E_new, st);
}

double wave_speed(const OgdenParams& p, double shear_tangent) {
  return std::sqrt((p.K + 4.0 / 3.0 * shear_tangent) / p.rho);
}

OgdenMaterial make_solid_material(const MatOgden& m) { return OgdenMaterial(make_ogden_params(m)); }
OgdenMaterial make_solid_material(const MatElastic& m) { return OgdenMaterial(make_elastic_params(m)); }

}  // namespace neckdyn
