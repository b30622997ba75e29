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
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "neckdyn/materials/tensor.hpp"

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

// Hourglass mode amplitudes q_alpha = sum_a gamma_alpha,a y_a (y = x or v).
void hourglass_amplitudes(const double* gamma, const double ye[][3], Vec3 q[4]) {
  for (int al = 0; al < 4; ++al) {
    q[al].setZero();
    for (int a = 0; a < 8; ++a) q[al] += gamma[8 * al + a] * Vec3(ye[a]);
  }
}

// f_a -= coef sum_alpha gamma_alpha,a q_alpha
void add_hourglass_forces(const double* gamma, double coef, const Vec3 q[4], double* fe) {
  for (int a = 0; a < 8; ++a) {
    Vec3 f = Vec3::Zero();
    for (int al = 0; al < 4; ++al) f += gamma[8 * al + a] * q[al];
    fe[3 * a] -= coef * f(0);
    fe[3 * a + 1] -= coef * f(1);
    fe[3 * a + 2] -= coef * f(2);
  }
}

// Hourglass base vectors h_alpha (products of the natural node coordinates).
constexpr double kHourglassBase[4][8] = {{1, 1, -1, -1, -1, -1, 1, 1},
                                         {1, -1, -1, 1, -1, 1, 1, -1},
                                         {1, -1, 1, -1, 1, -1, 1, -1},
                                         {-1, 1, -1, 1, 1, -1, 1, -1}};

// gamma_alpha,a = h_alpha,a - (h_alpha . X) . B0_a, rebuilt from the stored h_alpha . X (12
// doubles instead of 32 per element).
inline void hourglass_gamma(const double* hX, const double* Bc, double* gam) {
  for (int al = 0; al < 4; ++al) {
    const double* hx = hX + 3 * al;
    for (int a = 0; a < 8; ++a)
      gam[8 * al + a] = kHourglassBase[al][a] -
                        (hx[0] * Bc[3 * a] + hx[1] * Bc[3 * a + 1] + hx[2] * Bc[3 * a + 2]);
  }
}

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
        throw std::invalid_argument("element " + std::to_string(e) +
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
        hgk_[e] = hg_.qm * mat_.G0 * V0 * sumB2 / 24.0;
      else  // viscous: c_hg = QM rho c V0^(2/3) / 4; c (current) is applied in compute()
        hgk_[e] = hg_.qm * mat_.rho * std::cbrt(V0 * V0) / 4.0;
    }
  }

  prony_h_.assign(static_cast<size_t>(ne) * npt_ * 6 * std::max(mat_.nprony, 0), 0.0);
  S_prev_.assign(static_cast<size_t>(ne) * npt_, Sym6{});
  E_prev_.assign(static_cast<size_t>(ne) * npt_, Sym6{});
  if (selective) {
    Sm_prev_.assign(ne, Sym6{});
    Em_prev_.assign(ne, Sym6{});
  }
  force_.assign(static_cast<size_t>(ne) * npe_ * 3, 0.0);
  eint_.assign(ne, 0.0);
  ehg_.assign(ne, 0.0);
  strain_.assign(ne, 0.0);
  dt_.assign(ne, 0.0);
  fail_.assign(ne, 0);
  sigma_.assign(ne, Sym6{});
}

double SolidBatch::node_mass(int e) const { return mat_.rho * V0_[e] / npe_; }

void SolidBatch::set_mass_scale(int e, double factor) {
  if (dt_scale_.empty()) dt_scale_.assign(size(), 1.0);
  dt_scale_[e] = std::sqrt(factor);
}

Sym6 SolidBatch::cauchy_stress(int e) const { return sigma_[e]; }

// ==== stable steps at rest =================================================================

void SolidBatch::element_steps(const double* x, std::vector<double>& dt_out) const {
  const int ne = size();
  dt_out.assign(ne, 0.0);
  const bool selective = form_ != SolidFormulation::Hex1Point;
#pragma omp parallel for schedule(static) if (ne >= kParallelElements)
  for (int e = 0; e < ne; ++e) {
    double xe[kMaxNodes][3];
    gather(x, nodes(e), npe_, xe);
    const Mat3 Fm = gradient(npe_, xe, &Bc_[static_cast<size_t>(e) * npe_ * 3]);
    const double Jm = Fm.determinant();
    if (!(Jm > 0) || !std::isfinite(Jm)) {
      dt_out[e] = 0.0;  // inverted or non-finite: no stable step
      continue;
    }
    double tangent = 0;
    if (!selective) {
      tangent = ogden_isochoric(mat_, right_cauchy_green(Fm)).shear_tangent;
    } else {
      for (int g = 0; g < npt_; ++g) {
        const Mat3 Fg =
            gradient(npe_, xe, &B0_[(static_cast<size_t>(e) * npt_ + g) * npe_ * 3]);
        tangent = std::max(tangent, ogden_isochoric(mat_, right_cauchy_green(Fg)).shear_tangent);
      }
    }
    const double c = wave_speed(mat_, tangent);
    const double l_e =
        characteristic_length(sym_inverse(right_cauchy_green(Fm)),
                              mean_gradient_G0(npe_, &Bc_[static_cast<size_t>(e) * npe_ * 3]),
                              selective ? point_ratio_[e] : 1.0, mat_.K, tangent);
    dt_out[e] = stable_step(l_e, c, 0.0, bv_);
  }
}

// ==== force pass ===========================================================================

// One-point hexa, in blocks of kOgdenLanes elements: kinematics per element, the Ogden point
// function on all lanes of the block at once (vectorised across elements), then stress, forces,
// hourglass and results per element. An element's numbers do not depend on the block it is in
// (lane-independent kernel), so the static split over threads changes nothing.
void SolidBatch::compute_hex1_block(const double* x, const double* v, double dt, int blk) {
  constexpr int NL = kOgdenLanes;
  const int ne = size();
  const bool hg_on = hg_.qm != 0.0;
  const bool hg_stiff = hg_.ihq >= 4;
  const int np = std::max(mat_.nprony, 0);
  const PronyFactors& prony_f = prony_f_;
  {
    const int e0 = blk * NL;
    const int n = std::min(NL, ne - e0);
    struct Kin {
      Mat3 F, Finv;
      Sym6 C, E, Cinv;
      double J, edot;
      double xe[8][3], ve[8][3];
      bool ok;
    };
    Kin kin[NL];
    OgdenLanes lanes;
    for (int l = 0; l < NL; ++l)
      for (int c = 0; c < 6; ++c) lanes.C[c][l] = c < 3 ? 1.0 : 0.0;

    // kinematics
    for (int l = 0; l < n; ++l) {
      const int e = e0 + l;
      Kin& k = kin[l];
      k.ok = false;
      const int32_t* conn = nodes(e);
      const double* Bm = &Bc_[static_cast<size_t>(e) * 24];
      gather(x, conn, 8, k.xe);
      gather(v, conn, 8, k.ve);
      k.F = gradient(8, k.xe, Bm);
      k.J = k.F.determinant();
      if (!std::isfinite(k.J)) {
        fail_[e] = 2;
        continue;
      }
      if (!(k.J > 0)) {
        fail_[e] = 1;
        continue;
      }
      k.ok = true;
      k.Finv = k.F.inverse();
      k.edot = (gradient(8, k.ve, Bm) * k.Finv).trace();  // tr(D) = tr(Fdot F^-1)
      k.C = right_cauchy_green(k.F);
      k.E = green_lagrange(k.F);
      k.Cinv = sym_inverse(k.C);
      for (int c = 0; c < 6; ++c) lanes.C[c][l] = k.C[c];
    }

    // material: isochoric Ogden on all lanes
    ogden_isochoric_lanes(mat_, lanes);

    // stress, forces, hourglass, results
    for (int l = 0; l < n; ++l) {
      const Kin& k = kin[l];
      if (!k.ok) continue;
      const int e = e0 + l;
      const double* Bm = &Bc_[static_cast<size_t>(e) * 24];
      double* fe = &force_[static_cast<size_t>(e) * 24];
      for (int c = 0; c < 24; ++c) fe[c] = 0.0;
      const double V0 = V0_[e];
      const double tangent = lanes.shear_tangent[l];
      Sym6 Siso;
      for (int c = 0; c < 6; ++c) Siso[c] = lanes.S[c][l];

      Sym6& Eprev = E_prev_[e];
      double dE[6];
      for (int c = 0; c < 6; ++c) dE[c] = k.E[c] - Eprev[c];
      Sym6 Svisc{};
      if (np > 0) prony_advance(mat_, prony_f, dE, &prony_h_[static_cast<size_t>(e) * 6 * np],
                                Svisc.data());
      const double c_wave = wave_speed(mat_, tangent);
      // bulk viscosity acts in compression only: the cube root only then
      const double q =
          k.edot < 0 ? bulk_viscosity_q(mat_.rho, std::cbrt(k.J * V0), k.edot, c_wave, bv_) : 0.0;
      const double p_vol = volumetric_dUdJ(mat_, k.J);
      const Sym6 Sm = sym_axpy(sym_add(Siso, Svisc), k.J * (p_vol - q), k.Cinv);
      const bool finite = all_finite(Sm);
      const double work = V0 * trapezoid_work(S_prev_[e], Sm, Eprev, k.E);
      Eprev = k.E;  // Prony history has advanced to E
      const Mat3 P = pk1_from_pk2(k.F, Sm);
      add_pk1_forces(8, V0, P, Bm, fe);

      double ehg_new = ehg_[e];
      if (hg_on) {
        double gam[32];
        hourglass_gamma(&hX_[static_cast<size_t>(e) * 12], Bm, gam);
        Vec3 q_hg[4];
        if (hg_stiff) {
          hourglass_amplitudes(gam, k.xe, q_hg);  // = sum gamma (x - X): gamma X = 0
          add_hourglass_forces(gam, hgk_[e], q_hg, fe);
          double sq = 0;
          for (const Vec3& qa : q_hg) sq += qa.squaredNorm();
          ehg_new = 0.5 * hgk_[e] * sq;
        } else {
          hourglass_amplitudes(gam, k.ve, q_hg);
          const double c_hg = hgk_[e] * c_wave;
          add_hourglass_forces(gam, c_hg, q_hg, fe);
          double sq = 0;
          for (const Vec3& qa : q_hg) sq += qa.squaredNorm();
          ehg_new += c_hg * sq * dt;
        }
      }
      if (!finite) {
        fail_[e] = 2;
        continue;
      }
      S_prev_[e] = Sm;
      eint_[e] += work;
      ehg_[e] = ehg_new;
      sigma_[e] = mat_to_sym((P * k.F.transpose()) * (1.0 / k.J));  // F S F^T / J
      strain_[e] = lanes.log_lambda_max[l];
      const double l_e =
          characteristic_length(k.Cinv, mean_gradient_G0(8, Bm), 1.0, mat_.K, tangent);
      dt_[e] = stable_step(l_e, c_wave, k.edot, bv_);
      fail_[e] = 0;
    }
  }
}

// Selective reduced forms: per element, the Ogden point function on its 8 (6) points at once.
void SolidBatch::compute_selective_block(const double* x, const double* v, double dt, int blk) {
  (void)dt;
  const int ne = size();
  const int np = std::max(mat_.nprony, 0);
  const PronyFactors& prony_f = prony_f_;
  const int e_end = std::min(ne, (blk + 1) * kOgdenLanes);
  for (int e = blk * kOgdenLanes; e < e_end; ++e) {
    const int32_t* conn = nodes(e);
    const double* Bm = &Bc_[static_cast<size_t>(e) * npe_ * 3];
    double* fe = &force_[static_cast<size_t>(e) * npe_ * 3];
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
    const double p_vol = volumetric_dUdJ(mat_, Jm);

    // isochoric Ogden at all points at once (unused lanes: identity)
    OgdenLanes lanes;
    for (int g = 0; g < kOgdenLanes; ++g) {
      const Sym6 Cg = g < npt_ ? right_cauchy_green(Fg[g]) : sym_identity();
      for (int c = 0; c < 6; ++c) lanes.C[c][g] = Cg[c];
    }
    ogden_isochoric_lanes(mat_, lanes);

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
      Sym6 Sv{};
      if (np > 0) prony_advance(mat_, prony_f, dE, &prony_h_[ip * 6 * np], Sv.data());
      Sym6 Sg;
      for (int c = 0; c < 6; ++c) Sg[c] = lanes.S[c][g] + Sv[c];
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
    const double c = wave_speed(mat_, tangent);
    const double q = bulk_viscosity_q(mat_.rho, l_bv, edot, c, bv_);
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
        characteristic_length(Cm_inv, mean_gradient_G0(npe_, Bm), point_ratio_[e], mat_.K, tangent);
    dt_[e] = stable_step(l_e, wave_speed(mat_, tangent), edot, bv_);
    fail_[e] = 0;
  }
}

double SolidBatch::bytes_per_element() const {
  const double ne = std::max(size(), 1);
  auto b = [](const auto& vec) {
    return static_cast<double>(vec.size() * sizeof(typename std::decay_t<decltype(vec)>::value_type));
  };
  const double total = b(element_) + b(conn_) + b(V0_) + b(B0_) + b(w_) + b(Bc_) + b(hX_) +
                       b(hgk_) + b(prony_h_) + b(S_prev_) + b(E_prev_) + b(Sm_prev_) +
                       b(Em_prev_) + b(force_) + b(eint_) + b(ehg_) + b(strain_) + b(dt_) +
                       b(point_ratio_) + b(dt_scale_) + b(fail_) + b(sigma_);
  return total / ne;
}

int SolidBatch::work_units() const { return (size() + kOgdenLanes - 1) / kOgdenLanes; }

void SolidBatch::begin_pass(double dt) { prony_f_ = prony_factors(mat_, dt); }

void SolidBatch::compute_unit(const double* x, const double* v, double dt, int u) {
  if (form_ == SolidFormulation::Hex1Point)
    compute_hex1_block(x, v, dt, u);
  else
    compute_selective_block(x, v, dt, u);
}

SolidPassResult SolidBatch::compute(const double* x, const double* v, double dt) {
  begin_pass(dt);
  const int nu = work_units();
#pragma omp parallel for schedule(static) if (size() >= kParallelElements)
  for (int u = 0; u < nu; ++u) compute_unit(x, v, dt, u);
  return end_pass();
}

SolidPassResult SolidBatch::end_pass() {
  const int ne = size();
  // serial reductions: deterministic for any thread count
  SolidPassResult r;
  for (int e = 0; e < ne; ++e) {
    if (fail_[e] != 0) {
      if (r.failed < 0) {
        r.failed = e;
        r.failed_nan = fail_[e] == 2;
      }
      double* fe = &force_[static_cast<size_t>(e) * npe_ * 3];
      for (int k = 0; k < npe_ * 3; ++k) fe[k] = 0.0;  // failed elements contribute nothing
      continue;
    }
    const double dte = dt_scale_.empty() ? dt_[e] : dt_[e] * dt_scale_[e];
    if (dte < r.dt_min) {
      r.dt_min = dte;
      r.dt_elem = e;
    }
  }
  return r;
}

}  // namespace neckdyn
