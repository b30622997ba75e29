// Solid element batches (Total Lagrangian). Formulations, force derivations, hourglass scaling,
// bulk viscosity, time step and energy bookkeeping: docs/theory.md, "Elements".
//
// Per-element work is split in small stages: gather (nodal positions / velocities of the
// element) -> kinematics (F at each point, J checks) -> material (PK2 at each point) -> forces
// (f_a -= w P B0_a, hourglass) -> results (energy, Cauchy stress, strain, stable step). All
// per-element scratch lives on the stack; no heap allocation or virtual call in the loop.
#include "neckdyn/elements/solid_batch.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include "neckdyn/materials/tensor.hpp"
#include "neckdyn/simd/lanes.hpp"

namespace neckdyn {
namespace {

// Below this many elements a batch runs on one thread: the cost of waking the team exceeds the
// work (and on a loaded machine idle-spinning threads slow small runs down by orders).
constexpr int kParallelElements = 1024;

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr int kMaxNodes = 8;
constexpr int kMaxPoints = 8;
constexpr double kGaussAbscissa = 0.57735026918962576451;  // 1/sqrt(3)

// Natural coordinates of the hex nodes, LS-DYNA order (xi: 1->2, eta: 1->4, zeta: 1->5).
constexpr double kHexNodeNatural[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                          {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

struct NaturalPoint {
  double r, s, t, weight;
};

// 2x2x2 Gauss points, weight 1 each.
constexpr std::array<NaturalPoint, 8> hex_points() {
  std::array<NaturalPoint, 8> p{};
  for (int a = 0; a < 8; ++a)
    p[a] = {kHexNodeNatural[a][0] * kGaussAbscissa, kHexNodeNatural[a][1] * kGaussAbscissa,
            kHexNodeNatural[a][2] * kGaussAbscissa, 1.0};
  return p;
}

// 3-point interior triangle rule (weight 1/6 each) times 2-point Gauss in zeta (weight 1).
constexpr std::array<NaturalPoint, 6> wedge_points() {
  constexpr double rs[3][2] = {{1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}};
  std::array<NaturalPoint, 6> p{};
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i)
      p[3 * k + i] = {rs[i][0], rs[i][1], (k == 0 ? -1.0 : 1.0) * kGaussAbscissa, 1.0 / 6.0};
  return p;
}

// Natural derivatives dN_a/d(r,s,t) of the trilinear hex.
void hex_natural_derivatives(double xi, double eta, double zeta, double dN[][3]) {
  for (int a = 0; a < 8; ++a) {
    const double xa = kHexNodeNatural[a][0], ya = kHexNodeNatural[a][1],
                 za = kHexNodeNatural[a][2];
    const double fx = 1 + xi * xa, fy = 1 + eta * ya, fz = 1 + zeta * za;
    dN[a][0] = 0.125 * xa * fy * fz;
    dN[a][1] = 0.125 * fx * ya * fz;
    dN[a][2] = 0.125 * fx * fy * za;
  }
}

// Natural derivatives of the wedge N = L_k(r,s) (1 -/+ t)/2, L = (1-r-s, r, s).
void wedge_natural_derivatives(double r, double s, double t, double dN[][3]) {
  const double L[3] = {1 - r - s, r, s};
  const double dLdr[3] = {-1, 1, 0}, dLds[3] = {-1, 0, 1};
  for (int k = 0; k < 3; ++k) {
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;  // triangle a at t = -1, b at t = +1
      const double g = 0.5 * (1 + sign * t);
      double* d = dN[3 * side + k];
      d[0] = dLdr[k] * g;
      d[1] = dLds[k] * g;
      d[2] = 0.5 * sign * L[k];
    }
  }
}

// Reference Jacobian J0_ij = sum_a X_ai dN_a/dr_j.
Mat3 natural_jacobian(int npe, const double Xe[][3], const double dN[][3]) {
  Mat3 J = Mat3::Zero();
  for (int a = 0; a < npe; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J(i, j) += Xe[a][i] * dN[a][j];
  return J;
}

// ---- stage: gather ------------------------------------------------------------------------

void gather(const double* x, const int32_t* conn, int npe, double xe[][3]) {
  for (int a = 0; a < npe; ++a) {
    const double* p = x + 3 * static_cast<size_t>(conn[a]);
    xe[a][0] = p[0];
    xe[a][1] = p[1];
    xe[a][2] = p[2];
  }
}

// ---- stage: kinematics --------------------------------------------------------------------

// F_ij = sum_a x_ai B_aj (also the velocity gradient in reference form with v instead of x).
Mat3 gradient(int npe, const double xe[][3], const double* B) {
  Mat3 F = Mat3::Zero();
  for (int a = 0; a < npe; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += xe[a][i] * B[3 * a + j];
  return F;
}


// 1/2 ln(largest eigenvalue of C).
double max_principal_log_strain_of(const Sym6& C) {
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(sym_to_mat(C), Eigen::EigenvaluesOnly);
  return 0.5 * std::log(es.eigenvalues()(2));
}

// ---- stage: material helpers --------------------------------------------------------------

// LS-DYNA bulk viscosity pressure (Cauchy -q I), active in compression only.
double bulk_viscosity_q(double rho, double l, double edot, double c,
                        const BulkViscosityParams& bv) {
  if (!(edot < 0)) return 0.0;
  return rho * l * (bv.q1 * l * edot * edot - bv.q2 * c * edot);
}

// dt_e = l / (Qb + sqrt(Qb^2 + c^2)), Qb = Q2 c + Q1 l |edot| in compression.
double stable_step(double l, double c, double edot, const BulkViscosityParams& bv) {
  const double Qb = edot < 0 ? bv.q2 * c + bv.q1 * l * std::abs(edot) : 0.0;
  return l / (Qb + std::sqrt(Qb * Qb + c * c));
}

// Characteristic length from Flanagan and Belytschko's bound on the element's highest
// frequency with its lumped masses, w^2 <= 8 c^2 sum_a |b_a|^2 (b_a the current mean
// gradients, sum_a |b_a|^2 = C^-1 : G0): l = 1 / sqrt(2 S). For a cube of side h, l = h/sqrt(3).
// Selective forms: the deviatoric part sees the point gradients, larger by `ratio`.
double characteristic_length(const Sym6& C_inv, const Sym6& G0, double ratio, double K, double Gt) {
  const double S = sym_ddot(C_inv, G0);
  const double S_eff = ratio == 1.0 ? S : S * (K + 4.0 / 3.0 * Gt * ratio) / (K + 4.0 / 3.0 * Gt);
  return 1.0 / std::sqrt(2.0 * S_eff);
}

bool all_finite(const Sym6& s) {
  double sum = 0;
  for (double v : s) sum += v * 0.0;  // NaN or inf anywhere makes the sum NaN
  return sum == 0.0;
}

// Energy increment density by the trapezoidal rule: 1/2 (S_prev + S) : (E - E_prev).
double trapezoid_work(const Sym6& S_prev, const Sym6& S, const Sym6& E_prev, const Sym6& E) {
  Sym6 dE, Sm;
  for (int k = 0; k < 6; ++k) {
    dE[k] = E[k] - E_prev[k];
    Sm[k] = 0.5 * (S_prev[k] + S[k]);
  }
  return sym_ddot(Sm, dE);
}

// ---- stage: forces ------------------------------------------------------------------------

// f_a -= w P B_a, P = first Piola-Kirchhoff stress.
void add_pk1_forces(int npe, double w, const Mat3& P, const double* B, double* fe) {
  for (int a = 0; a < npe; ++a) {
    const Vec3 Ba(B[3 * a], B[3 * a + 1], B[3 * a + 2]);
    const Vec3 f = P * Ba;
    fe[3 * a] -= w * f(0);
    fe[3 * a + 1] -= w * f(1);
    fe[3 * a + 2] -= w * f(2);
  }
}

// Hourglass base vectors h_alpha (products of the natural node coordinates).
constexpr double kHourglassBase[4][8] = {{1, 1, -1, -1, -1, -1, 1, 1},
                                         {1, -1, -1, 1, -1, 1, 1, -1},
                                         {1, -1, 1, -1, 1, -1, 1, -1},
                                         {-1, 1, -1, 1, 1, -1, 1, -1}};

// G0 = sum_a B0_a (x) B0_a of the mean gradients (time step), recomputed instead of stored.
inline Sym6 mean_gradient_G0(int npe, const double* Bc) {
  Sym6 G0{};
  for (int a = 0; a < npe; ++a) {
    const double* b = &Bc[3 * a];
    G0[0] += b[0] * b[0];
    G0[1] += b[1] * b[1];
    G0[2] += b[2] * b[2];
    G0[3] += b[0] * b[1];
    G0[4] += b[1] * b[2];
    G0[5] += b[2] * b[0];
  }
  return G0;
}

// ---- one-point hexa lanes -----------------------------------------------------------------
// The blocked one-point kernel runs every stage on the lanes of a block (one element per lane),
// kLaneW lanes per GCC vector: every lane goes through the same vector instructions, so an
// element's numbers do not depend on its lane (no arithmetic across lanes anywhere; the
// transposes below only move numbers).
using simd::f64x4;
using simd::m64x4;
constexpr int kLaneW = simd::kWidth;
static_assert(kPointLanes % kLaneW == 0, "a block is a whole number of vectors");

// x0 y0 + x1 y1 + x2 y2 with its multiply-adds in one written order, fma(x2, y2, fma(x0, y0,
// x1 y1)) where the target has FMA: the order GCC contracts these sums to in this kernel, fixed
// here so that the results do not move with the code around them (plain a b + c otherwise).
inline f64x4 dot3(f64x4 x0, f64x4 y0, f64x4 x1, f64x4 y1, f64x4 x2, f64x4 y2) {
#if defined(__FMA__)
  const __m256d t = _mm256_fmadd_pd((__m256d)x0, (__m256d)y0, (__m256d)(x1 * y1));
  return (f64x4)_mm256_fmadd_pd((__m256d)x2, (__m256d)y2, t);
#else
  return x2 * y2 + (x0 * y0 + x1 * y1);
#endif
}

// h_alpha . y for the four base vectors of kHourglassBase, from pair sums and differences
// (16 adds instead of 28 multiply-adds per component). y0 = 0: y holds positions (velocities)
// relative to node 1, so only y[1..7] are read.
inline void lv_hourglass_modes(const f64x4 y[8][3], f64x4 hy[4][3]) {
  for (int d = 0; d < 3; ++d) {
    const f64x4 y1 = y[1][d];
    const f64x4 p2 = y[2][d] - y[3][d], s2 = y[2][d] + y[3][d];
    const f64x4 p3 = y[4][d] - y[5][d], s3 = y[4][d] + y[5][d];
    const f64x4 p4 = y[6][d] - y[7][d], s4 = y[6][d] + y[7][d];
    const f64x4 a = p2 - y1, b = p3 + p4, c = p4 - p3;  // a = p1 + p2 with p1 = -y1
    hy[0][d] = (y1 + s4) - (s2 + s3);
    hy[1][d] = c - (y1 + p2);
    hy[2][d] = a + b;
    hy[3][d] = b - a;
  }
}

// g_a = sum_alpha h_alpha,a q_alpha for the eight nodes (the transpose of lv_hourglass_modes).
inline void lv_hourglass_nodal(const f64x4 q[4][3], f64x4 g[8][3]) {
  for (int d = 0; d < 3; ++d) {
    const f64x4 t1 = q[0][d] + q[1][d], t2 = q[0][d] - q[1][d];
    const f64x4 t3 = q[2][d] - q[3][d], t4 = q[2][d] + q[3][d];
    g[0][d] = t1 + t3;
    g[1][d] = t2 - t3;
    g[2][d] = t3 - t1;
    g[3][d] = (f64x4{} - t2) - t3;
    g[4][d] = t4 - t1;
    g[5][d] = (f64x4{} - t2) - t4;
    g[6][d] = t1 + t4;
    g[7][d] = t2 - t4;
  }
}

// Rows <-> lanes: out[k] lane i = p[i][k]. Done two columns at a time from 128-bit halves
// (load, insert into the upper half, unpack), which avoids the lane-crossing permutes of a 4 x 4
// register transpose (8 micro-ops each on Zen 1). Pure data movement: no number changes.
#if defined(__AVX__)
inline void lv_rows_to_lanes(const double* const p[kLaneW], int m, f64x4* out) {
  int k = 0;
  for (; k + 2 <= m; k += 2) {
    const __m256d t0 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[0] + k)),
                                            _mm_loadu_pd(p[2] + k), 1);
    const __m256d t1 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[1] + k)),
                                            _mm_loadu_pd(p[3] + k), 1);
    out[k] = (f64x4)_mm256_unpacklo_pd(t0, t1);
    out[k + 1] = (f64x4)_mm256_unpackhi_pd(t0, t1);
  }
  if (k < m) out[k] = simd::make(p[0][k], p[1][k], p[2][k], p[3][k]);
}
inline void lv_lanes_to_rows(const f64x4* in, int m, double* const p[kLaneW]) {
  int k = 0;
  for (; k + 2 <= m; k += 2) {
    const __m256d lo = _mm256_unpacklo_pd((__m256d)in[k], (__m256d)in[k + 1]);
    const __m256d hi = _mm256_unpackhi_pd((__m256d)in[k], (__m256d)in[k + 1]);
    _mm_storeu_pd(p[0] + k, _mm256_castpd256_pd128(lo));
    _mm_storeu_pd(p[2] + k, _mm256_extractf128_pd(lo, 1));
    _mm_storeu_pd(p[1] + k, _mm256_castpd256_pd128(hi));
    _mm_storeu_pd(p[3] + k, _mm256_extractf128_pd(hi, 1));
  }
  if (k < m)
    for (int i = 0; i < kLaneW; ++i) p[i][k] = in[k][i];
}
#else
inline void lv_rows_to_lanes(const double* const p[kLaneW], int m, f64x4* out) {
  for (int k = 0; k < m; ++k) out[k] = simd::make(p[0][k], p[1][k], p[2][k], p[3][k]);
}
inline void lv_lanes_to_rows(const f64x4* in, int m, double* const p[kLaneW]) {
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < kLaneW; ++i) p[i][k] = in[k][i];
}
#endif
// (x, y, z) of nodes n0..n3 (offsets of x) into three lane vectors
inline void lv_gather3(const double* x, size_t n0, size_t n1, size_t n2, size_t n3, f64x4 out[3]) {
  const double* const p[kLaneW] = {x + n0, x + n1, x + n2, x + n3};
  lv_rows_to_lanes(p, 3, out);
}

inline void prefetch_lines(const void* p, size_t bytes) {
  const char* c = static_cast<const char*>(p);
  for (size_t o = 0; o < bytes; o += 64) __builtin_prefetch(c + o, 0, 3);
}

}  // namespace

// ==== construction =========================================================================

SolidBatch::SolidBatch(const SolidBatchInit& init, const double* X)
    : form_(init.form), mat_(init.mat), hg_(init.hg), bv_(init.bv), element_(init.element) {
  const int ne = static_cast<int>(init.conn.size());
  if (static_cast<int>(element_.size()) != ne)
    throw std::invalid_argument("SolidBatch: element and conn sizes differ");
  const bool wedge = form_ == SolidFormulation::WedgeSelectiveReduced;
  npe_ = wedge ? 6 : 8;
  npt_ = form_ == SolidFormulation::Hex1Point ? 1 : (wedge ? 6 : 8);
  const bool selective = form_ != SolidFormulation::Hex1Point;
  const double mat_rho = std::visit([](const auto& m) { return m.density(); }, mat_);
  const double mat_G0 = std::visit([](const auto& m) { return m.initial_shear_modulus(); }, mat_);

  // Integration points used to build the gradients (2x2x2 Gauss for both hex forms: exact
  // mean gradient and volume for trilinear geometry).
  std::array<NaturalPoint, 8> pts{};
  int ngeo = 8;
  if (wedge) {
    const auto wp = wedge_points();
    std::copy(wp.begin(), wp.end(), pts.begin());
    ngeo = 6;
  } else {
    pts = hex_points();
  }

  conn_.resize(static_cast<size_t>(ne) * npe_);
  V0_.assign(ne, 0.0);
  if (selective) point_ratio_.assign(ne, 1.0);
  Bc_.assign(static_cast<size_t>(ne) * npe_ * 3, 0.0);
  if (selective) B0_.assign(static_cast<size_t>(ne) * npt_ * npe_ * 3, 0.0);
  if (selective) w_.assign(static_cast<size_t>(ne) * npt_, 0.0);
  if (!selective) {
    hX_.assign(static_cast<size_t>(ne) * 12, 0.0);
    hgk_.assign(ne, 0.0);
  }

  for (int e = 0; e < ne; ++e) {
    int32_t* c = &conn_[static_cast<size_t>(e) * npe_];
    for (int a = 0; a < npe_; ++a) c[a] = init.conn[e][a];
    double Xe[kMaxNodes][3];
    gather(X, c, npe_, Xe);

    if (wedge) {  // orientation at the centre; reorder a negative wedge silently
      double dN[kMaxNodes][3];
      wedge_natural_derivatives(1.0 / 3, 1.0 / 3, 0.0, dN);
      if (natural_jacobian(6, Xe, dN).determinant() < 0) {
        std::swap(c[1], c[2]);
        std::swap(c[4], c[5]);
        gather(X, c, npe_, Xe);
      }
    }

    double* Bc = &Bc_[static_cast<size_t>(e) * npe_ * 3];
    double V0 = 0;
    for (int g = 0; g < ngeo; ++g) {
      double dN[kMaxNodes][3];
      if (wedge)
        wedge_natural_derivatives(pts[g].r, pts[g].s, pts[g].t, dN);
      else
        hex_natural_derivatives(pts[g].r, pts[g].s, pts[g].t, dN);
      const Mat3 J0 = natural_jacobian(npe_, Xe, dN);
      const double detJ = J0.determinant();
      if (!(detJ > 0))
        throw InvalidElementError(static_cast<int32_t>(e), "element " + std::to_string(e) +
                                                               ": negative or zero reference volume");
      const double w = pts[g].weight * detJ;
      const Mat3 JinvT = J0.inverse().transpose();
      V0 += w;
      for (int a = 0; a < npe_; ++a) {
        const Vec3 B = JinvT * Vec3(dN[a]);
        for (int i = 0; i < 3; ++i) Bc[3 * a + i] += w * B(i);
        if (selective) {
          double* Bg = &B0_[((static_cast<size_t>(e) * npt_ + g) * npe_ + a) * 3];
          for (int i = 0; i < 3; ++i) Bg[i] = B(i);
        }
      }
      if (selective) w_[static_cast<size_t>(e) * npt_ + g] = w;
    }
    for (int k = 0; k < npe_ * 3; ++k) Bc[k] /= V0;
    V0_[e] = V0;
    // Time-step data: G0 = sum_a B0_a (x) B0_a of the mean gradients, and for the selective
    // forms the ratio of the largest point value of sum_a |B0_a|^2 to the mean one.
    double sum_mean = 0;
    for (int a = 0; a < npe_; ++a) {
      const double* b = &Bc[3 * a];
      sum_mean += b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    }
    double ratio = 1.0;
    if (selective)
      for (int g = 0; g < npt_; ++g) {
        double sg = 0;
        for (int k = 0; k < npe_ * 3; ++k) {
          const double b = B0_[(static_cast<size_t>(e) * npt_ + g) * npe_ * 3 + k];
          sg += b * b;
        }
        ratio = std::max(ratio, sg / sum_mean);
      }
    if (selective) point_ratio_[e] = ratio;

    if (!selective) {
      // Hourglass base vectors: the bilinear/trilinear products of the natural node
      // coordinates (eta zeta, zeta xi, xi eta, xi eta zeta), orthogonal to 1, xi, eta, zeta.
      // gamma_alpha = h_alpha - sum_i (h_alpha . X_i) B0_i annihilates every linear field.
      double sumB2 = 0;
      for (int a = 0; a < 8; ++a)
        for (int i = 0; i < 3; ++i) sumB2 += Bc[3 * a + i] * Bc[3 * a + i];
      for (int al = 0; al < 4; ++al) {
        Vec3 hX = Vec3::Zero();
        for (int a = 0; a < 8; ++a) hX += kHourglassBase[al][a] * Vec3(Xe[a]);
        for (int i = 0; i < 3; ++i) hX_[static_cast<size_t>(e) * 12 + 3 * al + i] = hX(i);
      }
      if (hg_.ihq >= 4)  // stiffness: k = QM G0 V0 sum|B0|^2 / 24 (docs: matches full integration)
        hgk_[e] = hg_.qm * mat_G0 * V0 * sumB2 / 24.0;
      else  // viscous: c_hg = QM rho c V0^(2/3) / 4; c (current) is applied in compute()
        hgk_[e] = hg_.qm * mat_rho * std::cbrt(V0 * V0) / 4.0;
    }
  }

  if (!selective) {
    // The one-point hexa's mean gradients and h.X lane-major per block, [block][k][lane]; the
    // slots past the batch's end repeat the last block's first element (as its gathers do).
    const int nblk = (ne + kPointLanes - 1) / kPointLanes;
    AlignedVector<double> B(static_cast<size_t>(nblk) * 24 * kPointLanes),
        H(static_cast<size_t>(nblk) * 12 * kPointLanes);
    for (int blk = 0; blk < nblk; ++blk)
      for (int l = 0; l < kPointLanes; ++l) {
        const int e = blk * kPointLanes + l < ne ? blk * kPointLanes + l : blk * kPointLanes;
        for (int k = 0; k < 24; ++k)
          B[(static_cast<size_t>(blk) * 24 + k) * kPointLanes + l] = Bc_[static_cast<size_t>(e) * 24 + k];
        for (int k = 0; k < 12; ++k)
          H[(static_cast<size_t>(blk) * 12 + k) * kPointLanes + l] = hX_[static_cast<size_t>(e) * 12 + k];
      }
    Bc_.swap(B);
    hX_.swap(H);
  }

  if (selective) {
    hist_.assign(static_cast<size_t>(ne) * npt_ * history_size(), 0.0);
    S_prev_.assign(static_cast<size_t>(ne) * npt_, Sym6{});
    E_prev_.assign(static_cast<size_t>(ne) * npt_, Sym6{});
  } else {  // lane-major per block of kPointLanes (the slots past the batch's end stay zero)
    const size_t slots = static_cast<size_t>((ne + kPointLanes - 1) / kPointLanes) * kPointLanes;
    hist_.assign(slots * history_size(), 0.0);
    S1_.assign(slots * 6, 0.0);
    E1_.assign(slots * 6, 0.0);
  }
  if (selective) {
    Sm_prev_.assign(ne, Sym6{});
    Em_prev_.assign(ne, Sym6{});
  }
  if (init.keep_element_forces) force_.assign(static_cast<size_t>(ne) * npe_ * 3, 0.0);
  // Force groups: runs of kGroupElements consecutive elements; each node a group touches gets
  // one row in that group, numbered in order of first appearance. For each row, the offsets
  // of its corners in the unit's force buffer ([element - first][npe][3]), in element order.
  static_assert(kGroupElements % kPointLanes == 0, "a force group is whole blocks");
  static_assert(kGroupElements * kMaxNodes * 3 <= 65536, "buffer offsets fit 16 bits");
  const int ngroups = (ne + kGroupElements - 1) / kGroupElements;
  int32_t max_node = -1;
  for (int32_t n : conn_) max_node = std::max(max_node, n);
  std::vector<int32_t> group_of(static_cast<size_t>(max_node) + 1, -1), row_of(group_of.size(), 0);
  group_row0_.assign(static_cast<size_t>(ngroups) + 1, 0);
  std::vector<int32_t> start;  // per row of the group: first slot in corner_off_, then fill
  for (int g = 0; g < ngroups; ++g) {
    const int32_t r0 = static_cast<int32_t>(row_node_.size());
    group_row0_[g] = r0;
    const int eg = g * kGroupElements, e1 = std::min(ne, eg + kGroupElements);
    const size_t c0 = static_cast<size_t>(eg) * npe_;  // the group's first corner
    for (size_t k = c0; k < static_cast<size_t>(e1) * npe_; ++k) {  // rows and their counts
      const int32_t n = conn_[k];
      if (group_of[n] != g) {
        group_of[n] = g;
        row_of[n] = static_cast<int32_t>(row_node_.size()) - r0;
        row_node_.push_back(n);
        row_count_.push_back(0);
      }
      ++row_count_[r0 + row_of[n]];  // <= kGroupElements * npe
    }
    const int nr = static_cast<int>(row_node_.size()) - r0;
    start.assign(nr, 0);
    for (int r = 1; r < nr; ++r) start[r] = start[r - 1] + row_count_[r0 + r - 1];
    corner_off_.resize(static_cast<size_t>(e1) * npe_);
    for (size_t k = c0; k < static_cast<size_t>(e1) * npe_; ++k)  // in element order per row
      corner_off_[c0 + start[row_of[conn_[k]]]++] = static_cast<uint16_t>((k - c0) * 3);
  }
  group_row0_[ngroups] = static_cast<int32_t>(row_node_.size());
  row_f_.assign(3 * row_node_.size(), 0.0);
  eint_.assign(ne, 0.0);
  ehg_.assign(ne, 0.0);
  strain_.assign(ne, 0.0);
  dt_.assign(ne, 0.0);
  fail_.assign(ne, 0);
  unit_result_.assign(static_cast<size_t>(ngroups), SolidPassResult{});
  // One-point hexa: the Cauchy stress is formed when asked for (cauchy_stress), not each cycle.
  sigma_.assign(form_ == SolidFormulation::Hex1Point ? 0 : ne, Sym6{});
}

double SolidBatch::node_mass(int e) const {
  return std::visit([](const auto& m) { return m.density(); }, mat_) * V0_[e] / npe_;
}

int SolidBatch::history_size() const {
  return std::visit([](const auto& m) { return m.history_size(); }, mat_);
}

void SolidBatch::set_mass_scale(int e, double factor) {
  if (dt_scale_.empty()) dt_scale_.assign(size(), 1.0);
  dt_scale_[e] = std::sqrt(factor);
}

Sym6 SolidBatch::cauchy_stress(int e, const double* x) const {
  if (form_ != SolidFormulation::Hex1Point) return sigma_[e];
  if (fail_[e] != 0) return Sym6{};  // no valid F (the pass reported the element)
  // F as the kernel forms it (positions relative to node 1, the same order of operations),
  // then sigma = P F^T / J with P = F S, S the PK2 of the last pass.
  const int32_t* cn = nodes(e);
  double B[24];
  mean_gradients(e, B);
  const double* y1 = x + 3 * static_cast<size_t>(cn[0]);
  double F[9] = {};
  for (int a = 1; a < 8; ++a) {
    const double* xa = x + 3 * static_cast<size_t>(cn[a]);
    const double ya[3] = {xa[0] - y1[0], xa[1] - y1[1], xa[2] - y1[2]};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F[3 * i + j] += ya[i] * B[3 * a + j];
  }
  const double cof0 = F[4] * F[8] - F[5] * F[7];
  const double cof1 = F[5] * F[6] - F[3] * F[8];
  const double cof2 = F[3] * F[7] - F[4] * F[6];
  const double J = F[0] * cof0 + F[1] * cof1 + F[2] * cof2;
  if (!(J > 0.0) || !std::isfinite(J)) return Sym6{};
  Sym6 Sm;
  for (int c = 0; c < 6; ++c)
    Sm[c] = S1_[(static_cast<size_t>(e / kPointLanes) * 6 + c) * kPointLanes + e % kPointLanes];
  double P[9];
  for (int i = 0; i < 3; ++i) {
    const double f0 = F[3 * i], f1 = F[3 * i + 1], f2 = F[3 * i + 2];
    P[3 * i] = f0 * Sm[0] + f1 * Sm[3] + f2 * Sm[5];
    P[3 * i + 1] = f0 * Sm[3] + f1 * Sm[1] + f2 * Sm[4];
    P[3 * i + 2] = f0 * Sm[5] + f1 * Sm[4] + f2 * Sm[2];
  }
  const double iJ = 1.0 / J;
  double T[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      T[3 * i + j] = (P[3 * i] * F[3 * j] + P[3 * i + 1] * F[3 * j + 1] + P[3 * i + 2] * F[3 * j + 2]) * iJ;
  return {T[0], T[4], T[8], 0.5 * (T[1] + T[3]), 0.5 * (T[5] + T[7]), 0.5 * (T[6] + T[2])};
}

// ==== stable steps at rest =================================================================

void SolidBatch::mean_gradients(int e, double* B) const {
  if (form_ != SolidFormulation::Hex1Point) {
    std::memcpy(B, &Bc_[static_cast<size_t>(e) * npe_ * 3], sizeof(double) * npe_ * 3);
    return;
  }
  const double* p = &Bc_[static_cast<size_t>(e / kPointLanes) * 24 * kPointLanes + e % kPointLanes];
  for (int k = 0; k < 24; ++k) B[k] = p[k * kPointLanes];
}

void SolidBatch::element_steps(const double* x, std::vector<double>& dt_out) const {
  const int ne = size();
  dt_out.assign(ne, 0.0);
  const bool selective = form_ != SolidFormulation::Hex1Point;
#pragma omp parallel for schedule(static) if (ne >= kParallelElements)
  for (int e = 0; e < ne; ++e) {
    double xe[kMaxNodes][3];
    gather(x, nodes(e), npe_, xe);
    double Bm[kMaxNodes * 3];
    mean_gradients(e, Bm);
    const Mat3 Fm = gradient(npe_, xe, Bm);
    const double Jm = Fm.determinant();
    if (!(Jm > 0) || !std::isfinite(Jm)) {
      dt_out[e] = 0.0;  // inverted or non-finite: no stable step
      continue;
    }
    std::visit(
        [&](const auto& mat) {
          double tangent = 0;
          if (!selective) {
            tangent = point_shear_tangent(mat, right_cauchy_green(Fm));
          } else {
            for (int g = 0; g < npt_; ++g) {
              const Mat3 Fg =
                  gradient(npe_, xe, &B0_[(static_cast<size_t>(e) * npt_ + g) * npe_ * 3]);
              tangent = std::max(tangent, point_shear_tangent(mat, right_cauchy_green(Fg)));
            }
          }
          const double c = mat.wave_speed(tangent);
          const double l_e = characteristic_length(sym_inverse(right_cauchy_green(Fm)),
                                                   mean_gradient_G0(npe_, Bm),
                                                   selective ? point_ratio_[e] : 1.0,
                                                   mat.bulk_modulus(), tangent);
          dt_out[e] = stable_step(l_e, c, 0.0, bv_);
        },
        mat_);
  }
}

// ==== force pass ===========================================================================

// One-point hexa, in blocks of kPointLanes elements, structure of arrays: lane l of every
// scratch array is element e0 + l. Every stage (gather, kinematics, the material's point
// function, stress and history, pressure and bulk viscosity, forces, hourglass, results) runs on
// all lanes of the block with the same vector code; lanes past the end of the batch repeat the
// block's first element and are not written back. An element's numbers do not depend on its lane or block
// (lane-independent kernel), so the static split over threads changes nothing. Inverted or
// non-finite elements run on with F = I in their lane and are not written back.
template <class Mat>
void SolidBatch::compute_hex1_block(const Mat& mat, const double* x, const double* v, double dt,
                                    int blk, double* fout) {
  constexpr int NL = kPointLanes;
  constexpr int W = kLaneW;
  using V = f64x4;
  using M = m64x4;
  const int ne = size();
  const bool hg_on = hg_.qm != 0.0;
  const bool hg_stiff = hg_.ihq >= 4;
  const int nh = mat.history_size();
  const int e0 = blk * NL;
  const int n = std::min(NL, ne - e0);
  int el[NL];
  for (int l = 0; l < NL; ++l) el[l] = e0 + (l < n ? l : 0);
  // lanes h..h+3 of a per-element array: one load when they are 4 consecutive elements
  const auto lanes_of = [&](const AlignedVector<double>& a, int h) {
    return h + kLaneW <= n ? simd::load(&a[static_cast<size_t>(e0 + h)])
                           : simd::make(a[el[h]], a[el[h + 1]], a[el[h + 2]], a[el[h + 3]]);
  };

  // software prefetch of the next block's gradients, connectivity and h.X (moves no number)
  if (e0 + NL < ne) {
    const size_t ep = static_cast<size_t>(e0 + NL), m = std::min(NL, ne - e0 - NL);
    prefetch_lines(&conn_[ep * 8], m * 8 * sizeof(int32_t));
    prefetch_lines(&Bc_[ep * 24], 24 * NL * sizeof(double));  // lane-major: the whole block
    if (hg_on) prefetch_lines(&hX_[ep * 12], 12 * NL * sizeof(double));
  }
  // this block's mean gradients [a][j][lane] and h.X [alpha][i][lane] (lane-major)
  const double* const Bb = &Bc_[static_cast<size_t>(blk) * 24 * NL];
  const double* const Hx = hg_on ? &hX_[static_cast<size_t>(blk) * 12 * NL] : nullptr;
  // kinematics -> stress stage, [component][lane]
  f64x4 Bk[NL / kLaneW][24];         // mean gradients B_a,j, per vector of lanes
  alignas(64) double qk[12][NL];     // hourglass amplitudes q_alpha,d
  alignas(64) double hXk[12][NL];    // h_alpha . X
  alignas(64) double Fk[9][NL];      // F (identity in failed lanes)
  alignas(64) double Jk[NL], Jraw[NL], edk[NL], lbv[NL];
  alignas(64) double Ek[6][NL], Cik[6][NL];
  PointLanes lanes;
  // results of the lanes past the batch's end (not written back) and per-element results of
  // blocks with a failed or missing lane (written back lane by lane)
  alignas(64) double fo[NL][24];     // nodal forces [a][i] of the lanes past the batch's end
  alignas(64) double worko[NL], ehgo[NL], dto[NL], fino[NL];
  bool direct_half[NL / W];

  const V zero = simd::splat<f64x4>(0.0), one = simd::splat<f64x4>(1.0);

  // ---- gather and kinematics ----
  for (int h = 0; h < NL; h += W) {
    const int32_t* cn[W];
    for (int i = 0; i < W; ++i) cn[i] = nodes(el[h + i]);
    V* B = Bk[h / W];
    for (int k = 0; k < 24; ++k) B[k] = simd::load(Bb + k * NL + h);
    // gradients of the nodal positions relative to node 1 (sum_a B_a = 0): exact under a
    // rigid translation, no cancellation of large coordinates
    const size_t n0 = 3 * static_cast<size_t>(cn[0][0]), n1 = 3 * static_cast<size_t>(cn[1][0]),
                 n2 = 3 * static_cast<size_t>(cn[2][0]), n3 = 3 * static_cast<size_t>(cn[3][0]);
    V F[9], L[9], hy[4][3], yr[8][3];
    for (int d = 0; d < 3; ++d) yr[0][d] = zero;
    {
      V y1[3];
      lv_gather3(x, n0, n1, n2, n3, y1);
      for (int c = 0; c < 9; ++c) F[c] = zero;
      for (int a = 1; a < 8; ++a) {
        const size_t m0 = 3 * static_cast<size_t>(cn[0][a]), m1 = 3 * static_cast<size_t>(cn[1][a]),
                     m2 = 3 * static_cast<size_t>(cn[2][a]), m3 = 3 * static_cast<size_t>(cn[3][a]);
        V ya[3];
        lv_gather3(x, m0, m1, m2, m3, ya);
        for (int d = 0; d < 3; ++d) ya[d] -= y1[d];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) F[3 * i + j] += ya[i] * B[3 * a + j];
        if (hg_stiff)
          for (int d = 0; d < 3; ++d) yr[a][d] = ya[d];
      }
      if (hg_stiff) lv_hourglass_modes(yr, hy);
    }
    // (The same pass for v. Written out twice on purpose: as one lambda for x and v GCC
    // contracts the multiply-adds in another order, and the results change in the last bits.)
    {
      V y1[3];
      lv_gather3(v, n0, n1, n2, n3, y1);
      for (int c = 0; c < 9; ++c) L[c] = zero;
      for (int a = 1; a < 8; ++a) {
        const size_t m0 = 3 * static_cast<size_t>(cn[0][a]), m1 = 3 * static_cast<size_t>(cn[1][a]),
                     m2 = 3 * static_cast<size_t>(cn[2][a]), m3 = 3 * static_cast<size_t>(cn[3][a]);
        V ya[3];
        lv_gather3(v, m0, m1, m2, m3, ya);
        for (int d = 0; d < 3; ++d) ya[d] -= y1[d];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) L[3 * i + j] += ya[i] * B[3 * a + j];
        if (!hg_stiff)
          for (int d = 0; d < 3; ++d) yr[a][d] = ya[d];
      }
      if (!hg_stiff) lv_hourglass_modes(yr, hy);
    }
    // hourglass amplitudes q_alpha = sum_a gamma_alpha,a y_a with gamma_alpha,a = h_alpha,a -
    // (h_alpha . X) . B_a: q_alpha = h_alpha . y - (grad y) (h_alpha . X), grad y = F
    // (stiffness, y = x) or Fdot (viscous, y = v)
    if (hg_on) {
      V hx[12];
      for (int k = 0; k < 12; ++k) hx[k] = simd::load(Hx + k * NL + h);
      const V* G = hg_stiff ? F : L;
      for (int al = 0; al < 4; ++al)
        for (int d = 0; d < 3; ++d) {
          simd::store(hXk[3 * al + d] + h, hx[3 * al + d]);
          simd::store(qk[3 * al + d] + h,
                   hy[al][d] - (G[3 * d] * hx[3 * al] + G[3 * d + 1] * hx[3 * al + 1] +
                                G[3 * d + 2] * hx[3 * al + 2]));
        }
    }
    // cofactors cof_ij of F; J = sum_j F_0j cof_0j; F^-1_ij = cof_ji / J
    V cof[9];
    cof[0] = F[4] * F[8] - F[5] * F[7];
    cof[1] = F[5] * F[6] - F[3] * F[8];
    cof[2] = F[3] * F[7] - F[4] * F[6];
    cof[3] = F[2] * F[7] - F[1] * F[8];
    cof[4] = F[0] * F[8] - F[2] * F[6];
    cof[5] = F[1] * F[6] - F[0] * F[7];
    cof[6] = F[1] * F[5] - F[2] * F[4];
    cof[7] = F[2] * F[3] - F[0] * F[5];
    cof[8] = F[0] * F[4] - F[1] * F[3];
    V J = F[0] * cof[0] + F[1] * cof[1] + F[2] * cof[2];
    simd::store(Jraw + h, J);
    const M ok = simd::finite(J) & (J > zero);
    for (int c = 0; c < 9; ++c) {
      const V id = (c % 4 == 0) ? one : zero;
      F[c] = simd::select(ok, F[c], id);
      cof[c] = simd::select(ok, cof[c], id);
    }
    J = simd::select(ok, J, one);
    // edot = tr(Fdot F^-1) = sum_ij Fdot_ij cof_ij / J
    V tr = L[0] * cof[0];
    for (int c = 1; c < 9; ++c) tr += L[c] * cof[c];
    simd::store(edk + h, tr / J);
    simd::store(Jk + h, J);
    for (int c = 0; c < 9; ++c) simd::store(Fk[c] + h, F[c]);
    // C = F^T F (Voigt xx yy zz xy yz zx), E = (C - I)/2, C^-1
    V C[6];
    C[0] = F[0] * F[0] + F[3] * F[3] + F[6] * F[6];
    C[1] = F[1] * F[1] + F[4] * F[4] + F[7] * F[7];
    C[2] = F[2] * F[2] + F[5] * F[5] + F[8] * F[8];
    C[3] = F[0] * F[1] + F[3] * F[4] + F[6] * F[7];
    C[4] = F[1] * F[2] + F[4] * F[5] + F[7] * F[8];
    C[5] = F[2] * F[0] + F[5] * F[3] + F[8] * F[6];
    for (int c = 0; c < 6; ++c) {
      simd::store(lanes.C[c] + h, C[c]);
      simd::store(Ek[c] + h, c < 3 ? 0.5 * (C[c] - 1.0) : 0.5 * C[c]);
    }
    const V c00 = C[1] * C[2] - C[4] * C[4];
    const V c11 = C[0] * C[2] - C[5] * C[5];
    const V c22 = C[0] * C[1] - C[3] * C[3];
    const V c01 = C[4] * C[5] - C[3] * C[2];
    const V c12 = C[3] * C[5] - C[0] * C[4];
    const V c20 = C[3] * C[4] - C[1] * C[5];
    const V inv_det = one / (C[0] * c00 + C[3] * c01 + C[5] * c20);
    simd::store(Cik[0] + h, c00 * inv_det);
    simd::store(Cik[1] + h, c11 * inv_det);
    simd::store(Cik[2] + h, c22 * inv_det);
    simd::store(Cik[3] + h, c01 * inv_det);
    simd::store(Cik[4] + h, c12 * inv_det);
    simd::store(Cik[5] + h, c20 * inv_det);
  }

  // bulk-viscosity length cbrt(J V0), used only in compression (each lane's value is a
  // function of that lane's numbers alone: the vector cube root is lane-wise)
  for (int h = 0; h < NL; h += W) {
    const V V0 = lanes_of(V0_, h);
    const V ed = simd::load(edk + h);
    if (((ed < zero)[0] | (ed < zero)[1] | (ed < zero)[2] | (ed < zero)[3]) == 0) {
      simd::store(lbv + h, zero);
      continue;
    }
    simd::store(lbv + h, simd::select(ed < zero, simd::cbrt(simd::load(Jk + h) * V0), zero));
  }

  // ---- material: the elastic point response on all lanes ----
  mat.elastic_lanes(lanes);

  // ---- stress, forces, hourglass, results ----
  // this block's material history [k][lane], PK2 and Green strain [c][lane] of the last pass
  double* const Hb = hist_.data() + static_cast<size_t>(blk) * nh * NL;
  double* const Sb = &S1_[static_cast<size_t>(blk) * 6 * NL];
  double* const Eb = &E1_[static_cast<size_t>(blk) * 6 * NL];
  const V rho = simd::splat<f64x4>(mat.density());
  for (int h = 0; h < NL; h += W) {
    const V V0 = lanes_of(V0_, h);
    V Sp[6], Ep[6];
    for (int c = 0; c < 6; ++c) {
      Sp[c] = simd::load(Sb + c * NL + h);
      Ep[c] = simd::load(Eb + c * NL + h);
    }
    const V J = simd::load(Jk + h), ed = simd::load(edk + h);
    const V tangent = simd::load(lanes.shear_tangent + h);
    V E[6], dE[6], Sel[6], Sd[6];
    for (int c = 0; c < 6; ++c) {
      E[c] = simd::load(Ek[c] + h);
      dE[c] = E[c] - Ep[c];
      Sel[c] = simd::load(lanes.S[c] + h);
    }
    // the material's stress and history update on the lanes' history (in registers)
    V hv[Mat::kMaxHistory > 0 ? Mat::kMaxHistory : 1];
    for (int k = 0; k < nh; ++k) hv[k] = simd::load(Hb + k * NL + h);
    mat.stress(dE, Sel, hv, Sd);
    const V cw = mat.wave_speed(tangent);
    const M comp = ed < zero;
    const V lq = simd::load(lbv + h);
    const V q = simd::select(comp, rho * lq * (bv_.q1 * lq * ed * ed - bv_.q2 * cw * ed), zero);
    const V p_vol = mat.pressure(J);
    const V s = J * (p_vol - q);
    V Sm[6];
    for (int c = 0; c < 6; ++c) Sm[c] = Sd[c] + s * simd::load(Cik[c] + h);
    V fin = Sm[0] * 0.0;  // 0: finite
    for (int c = 1; c < 6; ++c) fin += Sm[c] * 0.0;
    simd::store(fino + h, fin);
    // The lane-major history (Prony terms, strain) advances in the lanes of elements that
    // passed the J check; of those, the lanes with a finite stress also keep their PK2 (a
    // select against the old values when not all W lanes did). Lanes past the batch's end
    // keep their zero slots. The per-element results go straight to the batch arrays when
    // the W lanes are W elements that all passed (the common case), else to the block
    // buffers, written back lane by lane below: the same numbers either way.
    M adv;
    {
      const V Jr = simd::load(Jraw + h);
      adv = simd::finite(Jr) & (Jr > zero);
      for (int i = 0; i < W; ++i)
        if (h + i >= n) adv[i] = 0;
    }
    const M good = adv & (fin == zero);
    bool direct = true;
    for (int i = 0; i < W; ++i) direct = direct && good[i] != 0;
    direct_half[h / W] = direct;
    double* rF[W];
    for (int i = 0; i < W; ++i)
      // forces to the unit's buffer (fout: element e0 + l at 24 l), summed into the group's
      // node rows by compute_unit once the unit is done
      rF[i] = h + i < n ? fout + 24 * (h + i) : fo[h + i];
    if (direct) {
      for (int k = 0; k < nh; ++k) simd::store(Hb + k * NL + h, hv[k]);
      for (int c = 0; c < 6; ++c) {
        simd::store(Eb + c * NL + h, E[c]);  // Prony history has advanced to E
        simd::store(Sb + c * NL + h, Sm[c]);
      }
    } else {
      for (int k = 0; k < nh; ++k)
        simd::store(Hb + k * NL + h, simd::select(adv, hv[k], simd::load(Hb + k * NL + h)));
      for (int c = 0; c < 6; ++c) {
        simd::store(Eb + c * NL + h, simd::select(adv, E[c], Ep[c]));
        simd::store(Sb + c * NL + h, simd::select(good, Sm[c], Sp[c]));
      }
    }
    // trapezoidal work V0 (S_prev + S)/2 : (E - E_prev)
    V work;
    {
      V Sa[6];
      for (int c = 0; c < 6; ++c) Sa[c] = 0.5 * (Sp[c] + Sm[c]);
      const V w = Sa[0] * dE[0] + Sa[1] * dE[1] + Sa[2] * dE[2] +
                  2.0 * (Sa[3] * dE[3] + Sa[4] * dE[4] + Sa[5] * dE[5]);
      work = V0 * w;
    }
    // P = F S
    V F[9], P[9];
    for (int c = 0; c < 9; ++c) F[c] = simd::load(Fk[c] + h);
    for (int i = 0; i < 3; ++i) {
      const V f0 = F[3 * i], f1 = F[3 * i + 1], f2 = F[3 * i + 2];
      P[3 * i] = dot3(f0, Sm[0], f1, Sm[3], f2, Sm[5]);
      P[3 * i + 1] = dot3(f0, Sm[3], f1, Sm[1], f2, Sm[4]);
      P[3 * i + 2] = dot3(f0, Sm[5], f1, Sm[4], f2, Sm[2]);
    }
    // nodal forces f_a = -V0 P B_a - coef sum_alpha gamma_alpha,a q_alpha
    //   = -(V0 P - R) B_a - coef sum_alpha h_alpha,a q_alpha,
    // R = coef sum_alpha q_alpha (x) hX_alpha
    V Q[9], fa[24];
    for (int c = 0; c < 9; ++c) Q[c] = V0 * P[c];
    V ehg = hg_on && hg_stiff ? zero : lanes_of(ehg_, h);  // IHQ >= 4: recomputed, not summed
    V qc[4][3];
    if (hg_on) {
      const V hk = lanes_of(hgk_, h);
      const V coef = hg_stiff ? hk : hk * cw;
      V sq = zero;
      for (int al = 0; al < 4; ++al) {
        const V q0 = simd::load(qk[3 * al] + h), q1 = simd::load(qk[3 * al + 1] + h),
                q2 = simd::load(qk[3 * al + 2] + h);
        sq += q0 * q0 + q1 * q1 + q2 * q2;
        qc[al][0] = coef * q0;
        qc[al][1] = coef * q1;
        qc[al][2] = coef * q2;
      }
      ehg = hg_stiff ? 0.5 * hk * sq : ehg + coef * sq * dt;
      for (int al = 0; al < 4; ++al)
        for (int j = 0; j < 3; ++j) {
          const V hxj = simd::load(hXk[3 * al + j] + h);
          for (int d = 0; d < 3; ++d) Q[3 * d + j] -= qc[al][d] * hxj;
        }
    }
    V G0[6], g[8][3];
    for (int c = 0; c < 6; ++c) G0[c] = zero;
    if (hg_on) lv_hourglass_nodal(qc, g);
    for (int a = 0; a < 8; ++a) {
      const V b0 = Bk[h / W][3 * a], b1 = Bk[h / W][3 * a + 1], b2 = Bk[h / W][3 * a + 2];
      for (int d = 0; d < 3; ++d) {
        V f = zero - dot3(Q[3 * d], b0, Q[3 * d + 1], b1, Q[3 * d + 2], b2);
        if (hg_on) f -= g[a][d];
        fa[3 * a + d] = f;
      }
      G0[0] += b0 * b0;
      G0[1] += b1 * b1;
      G0[2] += b2 * b2;
      G0[3] += b0 * b1;
      G0[4] += b1 * b2;
      G0[5] += b2 * b0;
    }
    lv_lanes_to_rows(fa, 24, rF);
    // (the Cauchy stress is formed from S and F on request: cauchy_stress)
    // stable step: l_e = 1/sqrt(2 C^-1 : G0), dt = l_e / (Qb + sqrt(Qb^2 + c^2))
    {
      V Ci[6];
      for (int c = 0; c < 6; ++c) Ci[c] = simd::load(Cik[c] + h);
      const V S = Ci[0] * G0[0] + Ci[1] * G0[1] + Ci[2] * G0[2] +
                  2.0 * (Ci[3] * G0[3] + Ci[4] * G0[4] + Ci[5] * G0[5]);
      const V le = one / simd::sqrt(2.0 * S);
      const V Qb = simd::select(comp, bv_.q2 * cw + bv_.q1 * le * (zero - ed), zero);
      const V dtv = le / (Qb + simd::sqrt(Qb * Qb + cw * cw));
      if (direct) {
        const size_t e = static_cast<size_t>(e0 + h);
        simd::store(&eint_[e], simd::load(&eint_[e]) + work);
        simd::store(&ehg_[e], ehg);
        simd::store(&strain_[e], simd::load(lanes.log_lambda_max + h));
        simd::store(&dt_[e], dtv);
        std::memset(&fail_[e], 0, W);
      } else {
        simd::store(worko + h, work);
        simd::store(ehgo + h, ehg);
        simd::store(dto + h, dtv);
      }
    }
  }

  // ---- write back ----
  for (int l = 0; l < n; ++l) {
    if (direct_half[l / W]) continue;
    const int e = e0 + l;
    if (!std::isfinite(Jraw[l])) {
      fail_[e] = 2;
      continue;
    }
    if (!(Jraw[l] > 0)) {
      fail_[e] = 1;
      continue;
    }
    if (!(fino[l] == 0.0)) {
      fail_[e] = 2;
      continue;
    }
    eint_[e] += worko[l];
    ehg_[e] = ehgo[l];
    strain_[e] = lanes.log_lambda_max[l];
    dt_[e] = dto[l];
    fail_[e] = 0;
  }
}

void SolidBatch::add_node_forces(double* f) const {
  for (size_t r = 0; r < row_node_.size(); ++r)
    for (int d = 0; d < 3; ++d) f[3 * static_cast<size_t>(row_node_[r]) + d] += row_f_[3 * r + d];
}

// Selective reduced forms: per element, the material point function on its 8 (6) points at once.
template <class Mat>
void SolidBatch::compute_selective_block(const Mat& mat, const double* x, const double* v,
                                         double dt, int blk, double* fout) {
  (void)dt;
  const int ne = size();
  const int nh = mat.history_size();
  const int e_end = std::min(ne, (blk + 1) * kPointLanes);
  for (int e = blk * kPointLanes; e < e_end; ++e) {
    const int32_t* conn = nodes(e);
    const double* Bm = &Bc_[static_cast<size_t>(e) * npe_ * 3];
    double* fe = fout + static_cast<size_t>(e - blk * kPointLanes) * npe_ * 3;
    for (int k = 0; k < npe_ * 3; ++k) fe[k] = 0.0;
    const double V0 = V0_[e];

    // gather
    double xe[kMaxNodes][3], ve[kMaxNodes][3];
    gather(x, conn, npe_, xe);
    gather(v, conn, npe_, ve);

    // kinematics: mean gradient and every point; J checks first
    const Mat3 Fm = gradient(npe_, xe, Bm);
    const double Jm = Fm.determinant();
    Mat3 Fg[kMaxPoints];
    double Jmin = Jm;
    for (int g = 0; g < npt_; ++g) {
      Fg[g] = gradient(npe_, xe, &B0_[(static_cast<size_t>(e) * npt_ + g) * npe_ * 3]);
      Jmin = std::min(Jmin, Fg[g].determinant());
    }
    if (!std::isfinite(Jmin) || !std::isfinite(Jm)) {
      fail_[e] = 2;
      continue;
    }
    if (!(Jmin > 0)) {
      fail_[e] = 1;
      continue;
    }

    const Mat3 Fm_inv = Fm.inverse();
    const double edot = (gradient(npe_, ve, Bm) * Fm_inv).trace();  // tr(D) = tr(Fdot F^-1)
    const double l_bv = std::cbrt(Jm * V0);
    const Sym6 Cm = right_cauchy_green(Fm);
    const Sym6 Em = green_lagrange(Fm);
    const Sym6 Cm_inv = sym_inverse(Cm);
    const double p_vol = mat.pressure(Jm);

    // the elastic point response at all points at once (unused lanes: identity)
    PointLanes lanes;
    for (int g = 0; g < kPointLanes; ++g) {
      const Sym6 Cg = g < npt_ ? right_cauchy_green(Fg[g]) : sym_identity();
      for (int c = 0; c < 6; ++c) lanes.C[c][g] = Cg[c];
    }
    mat.elastic_lanes(lanes);

    Mat3 tau_sum = Mat3::Zero();  // integral of Kirchhoff stress over the reference volume
    double tangent = 0, work = 0;
    bool finite = true;
    // isochoric + viscous at each point
    for (int g = 0; g < npt_; ++g) {
      const size_t ip = static_cast<size_t>(e) * npt_ + g;
      const Sym6 Eg = green_lagrange(Fg[g]);
      tangent = std::max(tangent, lanes.shear_tangent[g]);
      double dE[6];
      for (int c = 0; c < 6; ++c) dE[c] = Eg[c] - E_prev_[ip][c];
      double Sel[6];
      for (int c = 0; c < 6; ++c) Sel[c] = lanes.S[c][g];
      Sym6 Sg;
      mat.stress(dE, Sel, hist_.data() + ip * nh, Sg.data());
      finite = finite && all_finite(Sg);
      const double w = w_[ip];
      const Mat3 Pg = pk1_from_pk2(Fg[g], Sg);
      add_pk1_forces(npe_, w, Pg, &B0_[ip * npe_ * 3], fe);
      work += w * trapezoid_work(S_prev_[ip], Sg, E_prev_[ip], Eg);
      tau_sum += w * (Pg * Fg[g].transpose());  // F S F^T with the P already formed
      S_prev_[ip] = Sg;
      E_prev_[ip] = Eg;
    }
    // volumetric + bulk viscosity once at the mean gradient: P = J (p - q) F^-T
    const double c = mat.wave_speed(tangent);
    const double q = bulk_viscosity_q(mat.density(), l_bv, edot, c, bv_);
    const double pq = p_vol - q;
    const Sym6 Sm = sym_scale(Jm * pq, Cm_inv);
    finite = finite && std::isfinite(pq);
    add_pk1_forces(npe_, V0, (Jm * pq) * Fm_inv.transpose(), Bm, fe);
    work += V0 * trapezoid_work(Sm_prev_[e], Sm, Em_prev_[e], Em);
    tau_sum += (V0 * Jm * pq) * Mat3::Identity();
    Sm_prev_[e] = Sm;
    Em_prev_[e] = Em;

    if (!finite) {
      fail_[e] = 2;
      continue;
    }

    // results
    eint_[e] += work;
    sigma_[e] = mat_to_sym(tau_sum / (Jm * V0));
    strain_[e] = max_principal_log_strain_of(Cm);
    const double l_e =
        characteristic_length(Cm_inv, mean_gradient_G0(npe_, Bm), point_ratio_[e],
                              mat.bulk_modulus(), tangent);
    dt_[e] = stable_step(l_e, mat.wave_speed(tangent), edot, bv_);
    fail_[e] = 0;
  }
}

double SolidBatch::bytes_per_element() const {
  const double ne = std::max(size(), 1);
  auto b = [](const auto& vec) {
    return static_cast<double>(vec.size() * sizeof(typename std::decay_t<decltype(vec)>::value_type));
  };
  const double total = b(element_) + b(conn_) + b(V0_) + b(B0_) + b(w_) + b(Bc_) + b(hX_) +
                       b(hgk_) + b(hist_) + b(S_prev_) + b(E_prev_) + b(S1_) + b(E1_) +
                       b(Sm_prev_) + b(Em_prev_) + b(force_) + b(corner_off_) + b(row_count_) +
                       b(group_row0_) + b(row_node_) + b(row_f_) + b(eint_) + b(ehg_) +
                       b(strain_) + b(dt_) + b(point_ratio_) + b(dt_scale_) + b(fail_) +
                       b(sigma_) + b(unit_result_);
  return total / ne;
}

int SolidBatch::work_units() const { return static_cast<int>(unit_result_.size()); }

void SolidBatch::begin_pass(double dt) {
  std::visit([dt](auto& m) { m.begin_pass(dt); }, mat_);
}

void SolidBatch::compute_unit(const double* x, const double* v, double dt, int u) {
  // The unit's element forces go to a buffer first ([element][npe][3], 24 kB: L1/L2); once
  // all its blocks are done each node row is summed from its corners in element order, in
  // registers (adding into the rows element by element instead waited on store-to-load
  // forwarding: consecutive elements share nodes).
  alignas(64) double buf[kGroupElements * 24];
  const int e0 = u * kGroupElements, e1 = std::min(size(), e0 + kGroupElements);
  const int nf = 3 * npe_;
  std::visit(
      [&](const auto& mat) {
        for (int blk = e0 / kPointLanes; blk * kPointLanes < e1; ++blk) {
          double* fout = buf + static_cast<size_t>(blk * kPointLanes - e0) * nf;
          if (form_ == SolidFormulation::Hex1Point)
            compute_hex1_block(mat, x, v, dt, blk, fout);
          else
            compute_selective_block(mat, x, v, dt, blk, fout);
        }
      },
      mat_);
  // The unit's share of the pass reductions (end_pass combines the units in order, so the
  // result is that of one loop over the elements, on any number of threads); a failed element
  // contributes no force.
  SolidPassResult r;
  for (int e = e0; e < e1; ++e) {
    if (fail_[e] != 0) {
      if (r.failed < 0) {
        r.failed = e;
        r.failed_nan = fail_[e] == 2;
      }
      std::fill_n(buf + static_cast<size_t>(e - e0) * nf, nf, 0.0);
      continue;
    }
    const double dte = dt_scale_.empty() ? dt_[e] : dt_[e] * dt_scale_[e];
    if (dte < r.dt_min) {
      r.dt_min = dte;
      r.dt_elem = e;
    }
  }
  unit_result_[u] = r;
  {
    const int r0 = group_row0_[u], r1 = group_row0_[u + 1];
    const uint16_t* off = &corner_off_[static_cast<size_t>(e0) * npe_];
    double* f = &row_f_[3 * static_cast<size_t>(r0)];
    for (int r = r0; r < r1; ++r, f += 3) {
      double f0 = 0.0, f1 = 0.0, f2 = 0.0;
      for (const uint16_t* end = off + row_count_[r]; off < end; ++off) {
        const double* p = buf + *off;
        f0 += p[0];
        f1 += p[1];
        f2 += p[2];
      }
      f[0] = f0;
      f[1] = f1;
      f[2] = f2;
    }
  }
  if (!force_.empty())
    std::memcpy(&force_[static_cast<size_t>(e0) * nf], buf, sizeof(double) * nf * (e1 - e0));
}

SolidPassResult SolidBatch::compute(const double* x, const double* v, double dt) {
  begin_pass(dt);
  const int nu = work_units();
#pragma omp parallel for schedule(static) if (size() >= kParallelElements)
  for (int u = 0; u < nu; ++u) compute_unit(x, v, dt, u);
  return end_pass();
}

SolidPassResult SolidBatch::end_pass() {
  // serial combination of the units' results in unit order: the first failed element and the
  // first element with the smallest step, as one loop over the elements would find them
  SolidPassResult r;
  for (const SolidPassResult& q : unit_result_) {
    if (q.failed >= 0 && r.failed < 0) {
      r.failed = q.failed;
      r.failed_nan = q.failed_nan;
    }
    if (q.dt_min < r.dt_min) {
      r.dt_min = q.dt_min;
      r.dt_elem = q.dt_elem;
    }
  }
  return r;
}

}  // namespace neckdyn
