// Solid element batches. Every expected value is independent of the element code: closed forms,
// hand calculations, material-point calls for a homogeneous F, or finite differences of an
// energy computed here with the test's own shape functions. Tolerances are justified inline.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/materials/ogden.hpp"
#include "neckdyn/materials/tensor.hpp"

using namespace neckdyn;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// ---- materials ------------------------------------------------------------------------------

double bulk_from_pr(double G0, double pr) { return 2 * G0 * (1 + pr) / (3 * (1 - 2 * pr)); }

// Passive muscle: mu = (28643, 172000) Pa, alpha = (12, 0.5); G0 = 1/2 sum mu alpha by hand:
// 1/2 (28643 * 12 + 172000 * 0.5) = 1/2 (343716 + 86000) = 214858 Pa.
OgdenParams muscle(double pr, int nprony = 0) {
  OgdenParams p;
  p.rho = 1060;
  p.nterms = 2;
  p.mu = {28643, 172000};
  p.alpha = {12, 0.5};
  p.G0 = 214858;
  p.K = bulk_from_pr(p.G0, pr);
  p.nprony = nprony;
  if (nprony > 0) {
    p.G[0] = 40000;
    p.beta[0] = 100;
  }
  return p;
}

OgdenParams neo_hookean(double G, double pr, double rho = 1000) {
  OgdenParams p;
  p.rho = rho;
  p.nterms = 1;
  p.mu[0] = G;
  p.alpha[0] = 2;
  p.G0 = G;
  p.K = bulk_from_pr(G, pr);
  return p;
}

// ---- meshes ---------------------------------------------------------------------------------

struct Mesh {
  std::vector<double> X;                    // 3 per node
  std::vector<std::array<int32_t, 8>> conn;
  int nodes() const { return static_cast<int>(X.size() / 3); }
};

// n x n x n block of hexes of side h, LS-DYNA node order.
Mesh block(int n, double h) {
  Mesh m;
  const int nn = n + 1;
  for (int k = 0; k < nn; ++k)
    for (int j = 0; j < nn; ++j)
      for (int i = 0; i < nn; ++i) {
        m.X.push_back(i * h);
        m.X.push_back(j * h);
        m.X.push_back(k * h);
      }
  auto id = [nn](int i, int j, int k) { return i + nn * (j + nn * k); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        m.conn.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                          id(i, j + 1, k + 1)});
  return m;
}

void move(Mesh& m, int node, double dx, double dy, double dz) {
  m.X[3 * node] += dx;
  m.X[3 * node + 1] += dy;
  m.X[3 * node + 2] += dz;
}

// 2x2x2 block with the interior node (13) and some boundary nodes moved (face centre 4, edge
// node 5, corner 26, face centre 22): every element is a general (non-parallelepiped) hex.
Mesh distorted_patch(double h) {
  Mesh m = block(2, h);
  move(m, 13, 0.12 * h, -0.07 * h, 0.09 * h);
  move(m, 4, 0.10 * h, 0.05 * h, 0.08 * h);
  move(m, 5, 0.05 * h, 0.10 * h, -0.06 * h);
  move(m, 26, 0.10 * h, -0.10 * h, 0.05 * h);
  move(m, 22, -0.06 * h, 0.04 * h, -0.07 * h);
  return m;
}

// Each hex -> two wedges, splitting the bottom/top quads along the 1-3 (5-7) diagonal.
Mesh split_to_wedges(const Mesh& hex) {
  Mesh m;
  m.X = hex.X;
  for (const auto& c : hex.conn) {
    m.conn.push_back({c[0], c[1], c[2], c[4], c[5], c[6], -1, -1});
    m.conn.push_back({c[0], c[2], c[3], c[4], c[6], c[7], -1, -1});
  }
  return m;
}

// One distorted element (8 nodes 0..7 or wedge 0..5), side about h.
Mesh distorted_hex(double h) {
  Mesh m = block(1, h);
  const double d[8][3] = {{0.02, -0.03, 0.01}, {0.10, 0.04, -0.05}, {0.05, 0.12, 0.03},
                          {-0.06, 0.02, 0.07}, {0.03, -0.08, 0.04}, {0.07, 0.02, 0.11},
                          {-0.04, 0.09, 0.06}, {0.01, -0.05, -0.09}};
  for (int a = 0; a < 8; ++a) move(m, a, d[a][0] * h, d[a][1] * h, d[a][2] * h);
  return m;
}

Mesh distorted_wedge(double h) {
  Mesh hex = distorted_hex(h);
  Mesh m = split_to_wedges(hex);
  m.conn.resize(1);
  return m;
}

SolidBatchInit make_init(SolidFormulation form, const OgdenParams& mat, const Mesh& m,
                         int ihq = 4, double qm = 0.1) {
  SolidBatchInit in;
  in.form = form;
  in.mat = mat;
  in.hg.ihq = ihq;
  in.hg.qm = qm;
  in.conn = m.conn;
  for (size_t e = 0; e < m.conn.size(); ++e) in.element.push_back(static_cast<int32_t>(e));
  in.keep_element_forces = true;
  return in;
}

std::vector<double> affine(const Mesh& m, const Matrix3d& A, const Vector3d& c) {
  std::vector<double> x(m.X.size());
  for (int n = 0; n < m.nodes(); ++n) {
    const Vector3d y = A * Vector3d(&m.X[3 * n]) + c;
    for (int i = 0; i < 3; ++i) x[3 * n + i] = y(i);
  }
  return x;
}

Matrix3d rotation(double angle, Vector3d axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// ---- the test's own shape functions (for energies written independently of the element) ----

struct PointGradients {
  std::vector<std::vector<Vector3d>> B;  // [pt][node] dN/dX
  std::vector<double> w;                 // weight * det J0
  std::vector<Vector3d> Bmean;           // (1/V0) sum_pt w B
  double V0 = 0;
};

PointGradients test_gradients(const Mesh& m, int e, bool wedge) {
  const int npe = wedge ? 6 : 8;
  std::vector<std::array<double, 4>> pts;  // r, s, t, weight
  const double g = 1 / std::sqrt(3.0);
  if (wedge) {
    for (double t : {-g, g})
      for (auto rs : {std::array<double, 2>{1. / 6, 1. / 6}, {2. / 3, 1. / 6}, {1. / 6, 2. / 3}})
        pts.push_back({rs[0], rs[1], t, 1. / 6});
  } else {
    for (double t : {-g, g})
      for (double s : {-g, g})
        for (double r : {-g, g}) pts.push_back({r, s, t, 1.0});
  }
  // Hex node natural coordinates (LS-DYNA order).
  const int nat[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                         {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  PointGradients out;
  out.Bmean.assign(npe, Vector3d::Zero());
  for (const auto& p : pts) {
    std::vector<Vector3d> dN(npe);
    for (int a = 0; a < npe; ++a) {
      if (wedge) {
        const int k = a % 3;
        const double side = a < 3 ? -1 : 1;
        const double L = k == 0 ? 1 - p[0] - p[1] : (k == 1 ? p[0] : p[1]);
        const double dLr = k == 0 ? -1 : (k == 1 ? 1 : 0), dLs = k == 0 ? -1 : (k == 2 ? 1 : 0);
        dN[a] = Vector3d(dLr * (1 + side * p[2]) / 2, dLs * (1 + side * p[2]) / 2, side * L / 2);
      } else {
        const double fx = 1 + p[0] * nat[a][0], fy = 1 + p[1] * nat[a][1],
                     fz = 1 + p[2] * nat[a][2];
        dN[a] = Vector3d(nat[a][0] * fy * fz, fx * nat[a][1] * fz, fx * fy * nat[a][2]) / 8;
      }
    }
    Matrix3d J = Matrix3d::Zero();
    for (int a = 0; a < npe; ++a) J += Vector3d(&m.X[3 * m.conn[e][a]]) * dN[a].transpose();
    std::vector<Vector3d> B(npe);
    for (int a = 0; a < npe; ++a) B[a] = J.inverse().transpose() * dN[a];
    const double w = p[3] * J.determinant();
    out.B.push_back(B);
    out.w.push_back(w);
    out.V0 += w;
    for (int a = 0; a < npe; ++a) out.Bmean[a] += w * B[a];
  }
  for (auto& b : out.Bmean) b /= out.V0;
  return out;
}

Matrix3d grad(const std::vector<double>& x, const std::array<int32_t, 8>& c,
              const std::vector<Vector3d>& B) {
  Matrix3d F = Matrix3d::Zero();
  for (size_t a = 0; a < B.size(); ++a) F += Vector3d(&x[3 * c[a]]) * B[a].transpose();
  return F;
}

double W_iso(const OgdenParams& p, const Matrix3d& F) {
  return ogden_isochoric(p, right_cauchy_green(F)).W;
}

// Material-point Cauchy stress for a homogeneous F (with an optional fresh Prony step).
Sym6 point_cauchy(const OgdenParams& p, const Matrix3d& F, double dt) {
  const Sym6 C = right_cauchy_green(F);
  const double J = F.determinant();
  PronyState st;
  Sym6 S = sym_add(ogden_isochoric(p, C).S, prony_update(p, green_lagrange(F), dt, st));
  S = sym_axpy(S, J * volumetric_dUdJ(p, J), sym_inverse(C));
  return cauchy_from_pk2(F, S);
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double a : v) m = std::max(m, std::abs(a));
  return m;
}

double max_abs6(const Sym6& s) {
  double m = 0;
  for (double a : s) m = std::max(m, std::abs(a));
  return m;
}

// Sum of element forces on one node.
Vector3d assembled(const SolidBatch& b, int node) {
  Vector3d f = Vector3d::Zero();
  for (int e = 0; e < b.size(); ++e)
    for (int a = 0; a < b.nodes_per_element(); ++a)
      if (b.nodes(e)[a] == node) f += Vector3d(b.element_forces() + (e * b.nodes_per_element() + a) * 3);
  return f;
}

std::vector<double> element_forces(const SolidBatch& b) {
  return std::vector<double>(b.element_forces(),
                             b.element_forces() + b.size() * b.nodes_per_element() * 3);
}

// The solver reads the force-group rows: per group of kGroupElements consecutive elements, one
// row per node it touches (in order of first appearance) holding the sum of the group's
// element forces on that node, added in element order from 0.0. The same additions here, so
// equal bit for bit; and the rows of all groups add up to each node's total.
void expect_rows_are_group_sums(const SolidBatch& b, const std::string& what) {
  const int npe = b.nodes_per_element();
  const double* fe = b.element_forces();
  int r = 0;
  int32_t nmax = 0;
  for (int e = 0; e < b.size(); ++e)
    for (int a = 0; a < npe; ++a) nmax = std::max(nmax, b.nodes(e)[a]);
  std::vector<double> total(3 * (static_cast<size_t>(nmax) + 1), 0.0), rows_total(total.size(), 0.0);
  for (int g0 = 0; g0 < b.size(); g0 += SolidBatch::kGroupElements) {
    const int g1 = std::min(b.size(), g0 + SolidBatch::kGroupElements);
    std::vector<int32_t> order;
    std::vector<std::array<double, 3>> sum;
    for (int e = g0; e < g1; ++e)
      for (int a = 0; a < npe; ++a) {
        const int32_t n = b.nodes(e)[a];
        const auto it = std::find(order.begin(), order.end(), n);
        const size_t k = static_cast<size_t>(it - order.begin());
        if (it == order.end()) {
          order.push_back(n);
          sum.push_back({0.0, 0.0, 0.0});
        }
        for (int d = 0; d < 3; ++d) {
          sum[k][d] += fe[(static_cast<size_t>(e) * npe + a) * 3 + d];
          total[3 * n + d] += fe[(static_cast<size_t>(e) * npe + a) * 3 + d];
        }
      }
    for (size_t k = 0; k < order.size(); ++k, ++r) {
      ASSERT_LT(r, b.force_rows()) << what;
      EXPECT_EQ(b.force_row_node(r), order[k]) << what << " row " << r;
      for (int d = 0; d < 3; ++d) EXPECT_EQ(b.force_row(r)[d], sum[k][d]) << what << " row " << r;
    }
  }
  EXPECT_EQ(r, b.force_rows()) << what;
  b.add_node_forces(rows_total.data());
  double fmax = 0;
  for (double f : total) fmax = std::max(fmax, std::abs(f));
  ASSERT_GT(fmax, 0.0) << what;
  for (size_t k = 0; k < total.size(); ++k)
    ASSERT_NEAR(rows_total[k], total[k], 1e-13 * fmax) << what << " dof " << k;
}

struct FormCase {
  SolidFormulation form;
  bool wedge;
  const char* name;
};
const FormCase kForms[] = {{SolidFormulation::Hex1Point, false, "Hex1Point"},
                           {SolidFormulation::HexSelectiveReduced, false, "HexSelectiveReduced"},
                           {SolidFormulation::WedgeSelectiveReduced, true, "Wedge"}};

}  // namespace

// ---- construction -----------------------------------------------------------------------------

TEST(SolidBatch, HourglassBaseVectorsAreOrthogonalToLinearFieldsInNaturalCoordinates) {
  // The code builds h from products of the natural node coordinates; check the brief's listed
  // vectors (written by hand here) against 1, xi, eta, zeta and against each other.
  const double h[4][8] = {{1, 1, -1, -1, -1, -1, 1, 1},
                          {1, -1, -1, 1, -1, 1, 1, -1},
                          {1, -1, 1, -1, 1, -1, 1, -1},
                          {-1, 1, -1, 1, 1, -1, 1, -1}};
  const double lin[4][8] = {{1, 1, 1, 1, 1, 1, 1, 1},
                            {-1, 1, 1, -1, -1, 1, 1, -1},
                            {-1, -1, 1, 1, -1, -1, 1, 1},
                            {-1, -1, -1, -1, 1, 1, 1, 1}};
  for (int al = 0; al < 4; ++al) {
    for (int l = 0; l < 4; ++l) {
      double s = 0;
      for (int a = 0; a < 8; ++a) s += h[al][a] * lin[l][a];
      EXPECT_EQ(s, 0.0);  // integers: exact
    }
    for (int be = 0; be < 4; ++be) {
      double s = 0;
      for (int a = 0; a < 8; ++a) s += h[al][a] * h[be][a];
      EXPECT_EQ(s, al == be ? 8.0 : 0.0);
    }
  }
}

TEST(SolidBatch, LumpedMassSumsToRhoV0) {
  // Only the interior node moves: the elements still tile the 2h cube exactly, V = 8 h^3.
  const double h = 0.01;
  Mesh m = block(2, h);
  move(m, 13, 0.12 * h, -0.07 * h, 0.09 * h);
  const OgdenParams mat = muscle(0.495);
  for (const auto& fc : kForms) {
    const Mesh mesh = fc.wedge ? split_to_wedges(m) : m;
    SolidBatch b(make_init(fc.form, mat, mesh), mesh.X.data());
    double V = 0, M = 0;
    for (int e = 0; e < b.size(); ++e) {
      V += b.reference_volume(e);
      M += b.node_mass(e) * b.nodes_per_element();
      EXPECT_GT(b.reference_volume(e), 0);
    }
    // A sum of 8-16 positive terms: relative rounding below 1e-14.
    EXPECT_NEAR(V, 8 * h * h * h, 1e-14 * 8 * h * h * h) << fc.name;
    EXPECT_NEAR(M, mat.rho * 8 * h * h * h, 1e-14 * mat.rho * 8 * h * h * h) << fc.name;
  }
}

TEST(SolidBatch, ParallelepipedVolumeIsDetA) {
  // Unit cube mapped by A (affine): V0 = det A exactly (hand value for this A: see below).
  Matrix3d A;
  A << 2, 0.5, 0, 0, 1, 0.25, 0, 0, 0.5;  // upper triangular: det = 2 * 1 * 0.5 = 1
  Mesh m = block(1, 1.0);
  m.X = affine(m, A, Vector3d::Zero());
  for (const auto& fc : kForms) {
    const Mesh mesh = fc.wedge ? split_to_wedges(m) : m;
    SolidBatch b(make_init(fc.form, neo_hookean(1e3, 0.3), mesh), mesh.X.data());
    double V = 0;
    for (int e = 0; e < b.size(); ++e) V += b.reference_volume(e);
    EXPECT_NEAR(V, 1.0, 1e-14) << fc.name;
  }
}

TEST(SolidBatch, NegativeWedgeIsReorderedAndInvertedHexThrows) {
  Mesh w = distorted_wedge(1.0);
  const std::array<int32_t, 8> good = w.conn[0];
  std::array<int32_t, 8> bad = good;
  std::swap(bad[1], bad[2]);
  std::swap(bad[4], bad[5]);
  w.conn = {good, bad};
  SolidBatch b(make_init(SolidFormulation::WedgeSelectiveReduced, neo_hookean(1e3, 0.3), w),
               w.X.data());
  for (int a = 0; a < 6; ++a) EXPECT_EQ(b.nodes(1)[a], good[a]);
  EXPECT_DOUBLE_EQ(b.reference_volume(1), b.reference_volume(0));

  Mesh h = block(2, 1.0);
  std::swap(h.conn[1][0], h.conn[1][4]);  // element 1: bottom and top swapped -> inverted
  std::swap(h.conn[1][1], h.conn[1][5]);
  std::swap(h.conn[1][2], h.conn[1][6]);
  std::swap(h.conn[1][3], h.conn[1][7]);
  try {
    SolidBatch hb(make_init(SolidFormulation::Hex1Point, neo_hookean(1e3, 0.3), h), h.X.data());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& ex) {
    const std::string msg = ex.what();
    EXPECT_NE(msg.find("element 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("negative or zero reference volume"), std::string::npos) << msg;
  }
}

// ---- patch test -------------------------------------------------------------------------------

TEST(SolidBatch, PatchTestAffineDeformation) {
  const double h = 0.01;
  const Mesh hexes = distorted_patch(h);
  Matrix3d A;
  A << 1.10, 0.05, -0.03, 0.02, 0.95, 0.04, -0.01, 0.03, 1.02;
  const Vector3d c(0.003, -0.002, 0.001);
  const double dt = 1e-4;
  // Max principal log strain: 1/2 ln of the largest eigenvalue of A^T A (Eigen, here).
  const double strain_ref =
      0.5 * std::log(Eigen::SelfAdjointEigenSolver<Matrix3d>(A.transpose() * A).eigenvalues()(2));
  for (double pr : {0.4999, 0.495}) {
    const OgdenParams mat = muscle(pr, /*nprony=*/1);
    const Sym6 sig_ref = point_cauchy(mat, A, dt);
    for (const auto& fc : kForms) {
      const Mesh m = fc.wedge ? split_to_wedges(hexes) : hexes;
      SolidBatch b(make_init(fc.form, mat, m), m.X.data());
      const std::vector<double> x = affine(m, A, c);
      const std::vector<double> v(x.size(), 0.0);
      const SolidPassResult r = b.compute(x.data(), v.data(), dt);
      ASSERT_EQ(r.failed, -1);
      // Stress: the same material-point functions at the same F = A; only the element's
      // gradient arithmetic (sums of ~10 terms of size 1) differs -> 1e-10 relative is ample.
      for (int e = 0; e < b.size(); ++e) {
        const Sym6 s = b.cauchy_stress(e, x.data());
        for (int k = 0; k < 6; ++k)
          EXPECT_NEAR(s[k], sig_ref[k], 1e-10 * max_abs6(sig_ref)) << fc.name << " e" << e;
        EXPECT_NEAR(b.hourglass_energy(e), 0.0, 1e-20) << fc.name;
        // strain ~0.1; eigenvalue rounding ~1e-16: 1e-12 absolute is ample.
        EXPECT_NEAR(b.max_principal_log_strain(e), strain_ref, 1e-12) << fc.name;
      }
      // Interior node 13: equilibrium of a homogeneous stress field.
      const double fmax = max_abs(element_forces(b));
      ASSERT_GT(fmax, 0);
      const Vector3d f13 = assembled(b, 13);
      EXPECT_LT(f13.cwiseAbs().maxCoeff(), 1e-10 * fmax) << fc.name << " pr " << pr;
    }
  }
}

// ---- rigid motion -----------------------------------------------------------------------------

TEST(SolidBatch, RigidMotionGivesNoForce) {
  const double h = 0.01;
  const OgdenParams mat = muscle(0.4999);
  const Matrix3d R = rotation(0.7, Vector3d(1, 2, -0.5));
  const Vector3d c(0.02, -0.01, 0.03);
  // Rigid velocity v = w x (x - x0): zero rate of deformation, no bulk/hourglass viscosity.
  const Vector3d omega(3, -1, 2), x0(0.01, 0.0, -0.02);
  // Reference: stress G0 on an element face h^2.
  const double fref = mat.G0 * h * h;
  for (const auto& fc : kForms) {
    for (int ihq : {1, 5}) {
      const Mesh m = fc.wedge ? distorted_wedge(h) : distorted_hex(h);
      SolidBatch b(make_init(fc.form, mat, m, ihq, 0.15), m.X.data());
      const std::vector<double> x = affine(m, R, c);
      std::vector<double> v(x.size());
      for (int n = 0; n < m.nodes(); ++n) {
        const Vector3d vn = omega.cross(Vector3d(&x[3 * n]) - x0);
        for (int i = 0; i < 3; ++i) v[3 * n + i] = vn(i);
      }
      ASSERT_EQ(b.compute(x.data(), v.data(), 1e-5).failed, -1);
      // C = R^T R = I to rounding (1e-16); K(J - 1) with K/G0 ~ 5000 gives ~1e-12 G0.
      EXPECT_LT(max_abs(element_forces(b)), 1e-10 * fref) << fc.name << " ihq " << ihq;
      EXPECT_NEAR(b.hourglass_energy(0), 0.0, 1e-10 * fref * h) << fc.name;
    }
  }
}

// ---- energy consistency -------------------------------------------------------------------

// Potential energy of one element computed by the test: Hex1Point V0 W(Fbar) (+ the element's
// reported hourglass energy, which must be the potential of its hourglass forces); selective:
// sum_g w_g W_iso(F_g) + V0 U(Jbar).
double element_potential(const OgdenParams& mat, const Mesh& m, const PointGradients& pg,
                         const FormCase& fc, SolidBatch& b, const std::vector<double>& x) {
  const Matrix3d Fm = grad(x, m.conn[0], pg.Bmean);
  if (fc.form == SolidFormulation::Hex1Point) {
    const std::vector<double> v(x.size(), 0.0);
    b.compute(x.data(), v.data(), 1e-6);
    return pg.V0 * (W_iso(mat, Fm) + volumetric_energy(mat, Fm.determinant())) +
           b.hourglass_energy(0);
  }
  double Pi = pg.V0 * volumetric_energy(mat, Fm.determinant());
  for (size_t g = 0; g < pg.w.size(); ++g) Pi += pg.w[g] * W_iso(mat, grad(x, m.conn[0], pg.B[g]));
  return Pi;
}

TEST(SolidBatch, ForcesAreMinusGradientOfEnergy) {
  const double h = 0.01;
  for (const OgdenParams& mat : {muscle(0.495), neo_hookean(1e5, 0.45)}) {
    for (const auto& fc : kForms) {
      const Mesh m = fc.wedge ? distorted_wedge(h) : distorted_hex(h);
      const PointGradients pg = test_gradients(m, 0, fc.wedge);
      SolidBatch b(make_init(fc.form, mat, m, 5, 0.2), m.X.data());
      // A non-affine deformation (stretches ~10-20 %, with an hourglass-like component).
      std::vector<double> x = m.X;
      for (int n = 0; n < m.nodes(); ++n) {
        const double X = m.X[3 * n] / h, Y = m.X[3 * n + 1] / h, Z = m.X[3 * n + 2] / h;
        x[3 * n] += h * (0.12 * X + 0.05 * Y * Z + 0.03 * X * Y);
        x[3 * n + 1] += h * (-0.06 * Y + 0.04 * X * Z + 0.02 * Z);
        x[3 * n + 2] += h * (0.08 * Z - 0.05 * X * Y + 0.03 * X);
      }
      const std::vector<double> v(x.size(), 0.0);
      b.compute(x.data(), v.data(), 1e-6);
      const std::vector<double> f = element_forces(b);
      const int npe = b.nodes_per_element();
      // Central differences, step 1e-5 h: truncation ~ (1e-5)^2 * (relative third derivative,
      // ~ (1/strain scale)^2 <= 1e2 for alpha = 12) ~ 1e-8; rounding ~ 1e-16 * Pi / step
      // relative to f ~ Pi / h: ~ 1e-11. Both well under the 1e-6 tolerance.
      const double d = 1e-5 * h;
      double err = 0;
      for (int a = 0; a < npe; ++a)
        for (int i = 0; i < 3; ++i) {
          const int dof = 3 * m.conn[0][a] + i;
          std::vector<double> xp = x, xm = x;
          xp[dof] += d;
          xm[dof] -= d;
          const double dPi = (element_potential(mat, m, pg, fc, b, xp) -
                              element_potential(mat, m, pg, fc, b, xm)) / (2 * d);
          err = std::max(err, std::abs(-dPi - f[3 * a + i]));
        }
      EXPECT_LT(err, 1e-6 * max_abs(f)) << fc.name << " mu0 " << mat.mu[0];
    }
  }
}

TEST(SolidBatch, InternalEnergyIntegratesToStrainEnergyOnALoadPath) {
  // Affine path F(t) = I + t G, t in [0, 1], N steps. Exact work = V0 (W_iso + U)(F(1)).
  // The trapezoidal rule on S:dE has error <= (1/12N^2) max|d^2 (S:E')/dt^2| ~ (1/12N^2) *
  // (a few times the work for strains of 10 %) -> with N = 400, well below 1e-4 relative.
  const double h = 0.01;
  const OgdenParams mat = muscle(0.495);
  Matrix3d G;
  G << 0.10, 0.03, 0.0, 0.02, -0.05, 0.01, 0.0, 0.04, 0.02;
  const Matrix3d F1 = Matrix3d::Identity() + G;
  const double w_exact = W_iso(mat, F1) + volumetric_energy(mat, F1.determinant());
  for (const auto& fc : kForms) {
    const Mesh m = fc.wedge ? split_to_wedges(distorted_patch(h)) : distorted_patch(h);
    SolidBatch b(make_init(fc.form, mat, m, 5, 0.1), m.X.data());
    const std::vector<double> v(m.X.size(), 0.0);
    const int N = 400;
    for (int s = 1; s <= N; ++s) {
      const std::vector<double> x =
          affine(m, Matrix3d::Identity() + (double(s) / N) * G, Vector3d::Zero());
      b.compute(x.data(), v.data(), 1e-5);
    }
    for (int e = 0; e < b.size(); ++e)
      EXPECT_NEAR(b.internal_energy(e), b.reference_volume(e) * w_exact,
                  1e-4 * b.reference_volume(e) * w_exact)
          << fc.name;
  }
}

// ---- zero-energy modes ----------------------------------------------------------------------

int zero_modes(SolidFormulation form, bool wedge, double qm) {
  const double h = 0.01;
  const OgdenParams mat = neo_hookean(1e5, 0.3);
  const Mesh m = wedge ? distorted_wedge(h) : distorted_hex(h);
  SolidBatch b(make_init(form, mat, m, 4, qm), m.X.data());
  const int n = 3 * b.nodes_per_element();
  const std::vector<double> v(m.X.size(), 0.0);
  Eigen::MatrixXd K(n, n);
  const double d = 1e-6 * h;
  for (int j = 0; j < n; ++j) {
    const int dof = 3 * m.conn[0][j / 3] + j % 3;
    std::vector<double> xp = m.X, xm = m.X;
    xp[dof] += d;
    xm[dof] -= d;
    b.compute(xp.data(), v.data(), 1e-6);
    const std::vector<double> fp = element_forces(b);
    b.compute(xm.data(), v.data(), 1e-6);
    const std::vector<double> fm = element_forces(b);
    for (int i = 0; i < n; ++i) K(i, j) = -(fp[i] - fm[i]) / (2 * d);
  }
  const Eigen::MatrixXd Ks = 0.5 * (K + K.transpose());
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ks).eigenvalues();
  // FD of a force that is linear + O(d^2) near the reference: zero modes come out at ~1e-10 of
  // the largest eigenvalue (rounding 1e-16 K h^2 / d); the smallest physical eigenvalue of these
  // elements is > 1e-3 of the largest (condition of a moderately distorted element, nu = 0.3).
  const double tol = 1e-8 * ev.cwiseAbs().maxCoeff();
  int zeros = 0;
  for (int i = 0; i < n; ++i) zeros += std::abs(ev(i)) < tol;
  return zeros;
}

TEST(SolidBatch, ZeroEnergyModes) {
  EXPECT_EQ(zero_modes(SolidFormulation::Hex1Point, false, 0.0), 18);  // 6 rigid + 12 hourglass
  EXPECT_EQ(zero_modes(SolidFormulation::Hex1Point, false, 0.1), 6);
  EXPECT_EQ(zero_modes(SolidFormulation::HexSelectiveReduced, false, 0.0), 6);
  EXPECT_EQ(zero_modes(SolidFormulation::WedgeSelectiveReduced, true, 0.0), 6);
}

// ---- hourglass --------------------------------------------------------------------------------

TEST(SolidBatch, HourglassStiffnessIsObjective) {
  const double h = 0.01;
  const OgdenParams mat = muscle(0.495);
  const Mesh m = distorted_hex(h);
  SolidBatch b(make_init(SolidFormulation::Hex1Point, mat, m, 4, 0.1), m.X.data());
  // Hourglass pattern (xi-eta in x, eta-zeta in y, xi-eta-zeta in z), amplitude 5 % of h.
  const int nat[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                         {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  std::vector<double> x = m.X;
  for (int a = 0; a < 8; ++a) {  // element-local node a is mesh node conn[a]
    const int n = m.conn[0][a];
    x[3 * n] += 0.05 * h * nat[a][0] * nat[a][1];
    x[3 * n + 1] += 0.05 * h * nat[a][1] * nat[a][2];
    x[3 * n + 2] += 0.05 * h * nat[a][0] * nat[a][1] * nat[a][2];
  }
  const std::vector<double> v(x.size(), 0.0);
  b.compute(x.data(), v.data(), 1e-6);
  const double e0 = b.hourglass_energy(0);
  ASSERT_GT(e0, 0);
  for (const Matrix3d& R :
       {rotation(M_PI / 2, Vector3d(0, 0, 1)), rotation(0.65, Vector3d(1, -2, 0.7))}) {
    std::vector<double> xr(x.size());
    for (int n = 0; n < m.nodes(); ++n) {
      const Vector3d y = R * Vector3d(&x[3 * n]) + Vector3d(0.1, 0.2, 0.3);
      for (int i = 0; i < 3; ++i) xr[3 * n + i] = y(i);
    }
    b.compute(xr.data(), v.data(), 1e-6);
    // Amplitudes q = sum gamma x ~ 0.05 h computed from coordinates ~ h: relative rounding
    // ~ 1e-16 / 0.05 per amplitude -> 1e-12 relative on the energy is safe.
    EXPECT_NEAR(b.hourglass_energy(0), e0, 1e-12 * e0);
  }
}

TEST(SolidBatch, HourglassStiffnessOfCubeMatchesClosedForm) {
  // Cube of side h: gamma = h_alpha (h orthogonal to the centred coordinates), B0_a = xi_a/(4h)
  // per component, sum |B0|^2 = 8 * 3/(16 h^2) = 3/(2h^2), V0 = h^3, so k = QM G0 V0 sum|B0|^2/24
  // = QM G0 h / 16. Pattern u_x = delta * (xi eta)_a: q_xi-eta = 8 delta, energy 1/2 k 64 delta^2
  // = 2 QM G0 h delta^2 (= QM times the fully integrated element's energy of that mode at nu=0).
  const double h = 0.02, delta = 1e-4, qm = 0.1;
  const OgdenParams mat = neo_hookean(2e5, 0.3);
  const Mesh m = block(1, h);
  SolidBatch b(make_init(SolidFormulation::Hex1Point, mat, m, 4, qm), m.X.data());
  const int nat[8][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  std::vector<double> x = m.X;
  for (int a = 0; a < 8; ++a) x[3 * m.conn[0][a]] += delta * nat[a][0] * nat[a][1];
  const std::vector<double> v(x.size(), 0.0);
  b.compute(x.data(), v.data(), 1e-6);
  const double expected = 2 * qm * mat.G0 * h * delta * delta;
  EXPECT_NEAR(b.hourglass_energy(0), expected, 1e-12 * expected);
}

// ---- stable step and bulk viscosity ---------------------------------------------------------

// Flanagan-Belytschko characteristic length evaluated with the test's own gradients:
// l = 1/sqrt(2 S_eff), S = sum_a |Fbar^-T B0_a|^2 (mean gradients), and for the selective forms
// the deviatoric share scaled by the largest point sum over the mean one (docs/theory.md).
double fb_length(const PointGradients& pg, const Matrix3d& Fm, double K, double Gt, bool selective) {
  const Matrix3d FinvT = Fm.inverse().transpose();
  double S = 0, Smean0 = 0;
  for (const Vector3d& B : pg.Bmean) {
    S += (FinvT * B).squaredNorm();
    Smean0 += B.squaredNorm();
  }
  double ratio = 1.0;
  if (selective)
    for (const auto& Bp : pg.B) {
      double sp = 0;
      for (const Vector3d& B : Bp) sp += B.squaredNorm();
      ratio = std::max(ratio, sp / Smean0);
    }
  const double S_eff = S * (K + 4.0 / 3.0 * Gt * ratio) / (K + 4.0 / 3.0 * Gt);
  return 1.0 / std::sqrt(2.0 * S_eff);
}

TEST(SolidBatch, StableStepOfUnitCubeAtRest) {
  // Cube of side h at rest: the mean gradients are (+-1, +-1, +-1)/(4h), sum_a |B_a|^2 = 3/(2h^2),
  // so l = 1/sqrt(2 * 3/(2h^2)) = h/sqrt(3) and dt = h/(sqrt(3) c), c = sqrt((K + 4/3 G0)/rho)
  // (the shear tangent equals G0 at C = I). This is the exact highest frequency of a free cube
  // with lumped mass when K dominates: w = 2 sqrt(3) c / h.
  const double h = 0.01;
  const OgdenParams mat = muscle(0.4999);
  const double G0 = 214858.0;
  const double c = std::sqrt((mat.K + 4.0 / 3.0 * G0) / mat.rho);
  const Mesh m = block(1, h);
  SolidBatch b(make_init(SolidFormulation::Hex1Point, mat, m), m.X.data());
  std::vector<double> dts;
  b.element_steps(m.X.data(), dts);
  ASSERT_EQ(dts.size(), 1u);
  const double dt1 = h / std::sqrt(3.0) / c;
  EXPECT_NEAR(dts[0], dt1, 1e-14 * dt1);
  const std::vector<double> v(m.X.size(), 0.0);
  const SolidPassResult r = b.compute(m.X.data(), v.data(), 1e-6);
  EXPECT_EQ(r.dt_elem, 0);
  EXPECT_NEAR(r.dt_min, dt1, 1e-14 * dt1);
  // Selective hex: at a Gauss point of the cube sum_a |B_a|^2 = 3 * (2/h)^2 * 2/9 = 8/(3h^2),
  // 16/9 of the mean value, applied to the deviatoric share of the modulus.
  SolidBatch s(make_init(SolidFormulation::HexSelectiveReduced, mat, m), m.X.data());
  s.element_steps(m.X.data(), dts);
  const double dt2 = dt1 * std::sqrt((mat.K + 4.0 / 3.0 * G0) / (mat.K + 4.0 / 3.0 * G0 * 16.0 / 9.0));
  EXPECT_NEAR(dts[0], dt2, 1e-14 * dt2);
}

TEST(SolidBatch, StableStepOfABoxIsTheFlanaganBelytschkoBound) {
  // Box a x b x c at rest: B_a = (+-1/(4a), +-1/(4b), +-1/(4c)), sum_a |B_a|^2 =
  // (1/a^2 + 1/b^2 + 1/c^2)/2, so l = 1/sqrt(1/a^2 + 1/b^2 + 1/c^2).
  const double a = 0.01, bb = 0.004, cc = 0.02;
  const OgdenParams mat = neo_hookean(1e5, 0.3);
  const double c = std::sqrt((mat.K + 4.0 / 3.0 * mat.G0) / mat.rho);
  Mesh m = block(1, 1.0);
  for (int n = 0; n < m.nodes(); ++n) {
    m.X[3 * n] *= a;
    m.X[3 * n + 1] *= bb;
    m.X[3 * n + 2] *= cc;
  }
  SolidBatch box(make_init(SolidFormulation::Hex1Point, mat, m), m.X.data());
  std::vector<double> dts;
  box.element_steps(m.X.data(), dts);
  const double expected = 1.0 / std::sqrt(1 / (a * a) + 1 / (bb * bb) + 1 / (cc * cc)) / c;
  EXPECT_NEAR(dts[0], expected, 1e-13 * expected);
}

TEST(SolidBatch, StableStepOfDeformedElementMatchesDefinition) {
  // Non-affine deformation at rest: dt = l / c with l the Flanagan-Belytschko length of the
  // current mean gradients and c from the largest shear tangent over the formulation's points,
  // all evaluated here with the test's own gradients and the material functions.
  const double h = 0.01;
  const OgdenParams mat = muscle(0.495);
  for (const auto& fc : kForms) {
    const Mesh m = fc.wedge ? distorted_wedge(h) : distorted_hex(h);
    std::vector<double> x = m.X;
    for (int n = 0; n < m.nodes(); ++n) {
      const double X = m.X[3 * n] / h, Y = m.X[3 * n + 1] / h, Z = m.X[3 * n + 2] / h;
      x[3 * n] += h * (0.15 * X * Y + 0.05 * Z);
      x[3 * n + 1] += h * (-0.1 * Y * Z);
      x[3 * n + 2] += h * (0.2 * X * Z - 0.05 * Y);
    }
    const PointGradients pg = test_gradients(m, 0, fc.wedge);
    const auto& cn = m.conn[0];
    const Matrix3d Fm = grad(x, cn, pg.Bmean);
    const bool selective = fc.form != SolidFormulation::Hex1Point;
    double Gt = 0;
    if (!selective)
      Gt = ogden_isochoric(mat, right_cauchy_green(Fm)).shear_tangent;
    else
      for (const auto& B : pg.B)
        Gt = std::max(Gt, ogden_isochoric(mat, right_cauchy_green(grad(x, cn, B))).shear_tangent);
    const double expected = fb_length(pg, Fm, mat.K, Gt, selective) / wave_speed(mat, Gt);
    SolidBatch b(make_init(fc.form, mat, m), m.X.data());
    std::vector<double> dts;
    b.element_steps(x.data(), dts);
    // Same formulas, different summation order: rounding only.
    EXPECT_NEAR(dts[0], expected, 1e-12 * expected) << fc.name;
    const std::vector<double> v(x.size(), 0.0);
    EXPECT_NEAR(b.compute(x.data(), v.data(), 1e-6).dt_min, expected, 1e-12 * expected);
  }
}

TEST(SolidBatch, BulkViscosityUnderUniformCompressionRate) {
  // At x = X with v = d (X - X0), d < 0: F = I, Fdot = d I, edot = tr(D) = 3 d. Hyperelastic
  // stress is zero, so sigma = -q I with q = rho l (Q1 l edot^2 - Q2 c edot), l = V^(1/3); and
  // dt = l_e / (Qb + sqrt(Qb^2 + c^2)), Qb = Q2 c + Q1 l_e |edot|, l_e the Flanagan-Belytschko
  // length (F = I, shear tangent G0).
  const double h = 0.01, d = -50.0;
  const OgdenParams mat = muscle(0.495);
  const double c = std::sqrt((mat.K + 4.0 / 3.0 * mat.G0) / mat.rho);
  const double edot = 3 * d, q1 = 1.5, q2 = 0.06;
  const Mesh cube = block(1, h);
  for (const auto& fc : kForms) {
    const Mesh m = fc.wedge ? split_to_wedges(cube) : cube;
    SolidBatch b(make_init(fc.form, mat, m, 1, 0.1), m.X.data());
    std::vector<double> v(m.X.size());
    for (size_t k = 0; k < v.size(); ++k) v[k] = d * (m.X[k] - 0.3 * h);
    const SolidPassResult r = b.compute(m.X.data(), v.data(), 1e-6);
    const double V = fc.wedge ? h * h * h / 2 : h * h * h;
    const double l = std::cbrt(V);
    const bool selective = fc.form != SolidFormulation::Hex1Point;
    const double le = fb_length(test_gradients(m, 0, fc.wedge), Matrix3d::Identity(), mat.K, mat.G0, selective);
    if (fc.form == SolidFormulation::Hex1Point) EXPECT_NEAR(le, h / std::sqrt(3.0), 1e-15);
    const double q = mat.rho * l * (q1 * l * edot * edot - q2 * c * edot);
    const double Qb = q2 * c + q1 * le * std::abs(edot);
    const double dt = le / (Qb + std::sqrt(Qb * Qb + c * c));
    for (int e = 0; e < b.size(); ++e) {
      const Sym6 s = b.cauchy_stress(e, m.X.data());
      // Only rounding in F = I (exact nodes) and in q: 1e-12 relative.
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(s[k], -q, 1e-12 * q) << fc.name;
      for (int k = 3; k < 6; ++k) EXPECT_NEAR(s[k], 0.0, 1e-12 * q) << fc.name;
    }
    EXPECT_NEAR(r.dt_min, dt, 1e-13 * dt) << fc.name;
    // At rest every element gives l_e / c (the two wedges of the cube are mirror images).
    std::vector<double> dts;
    b.element_steps(m.X.data(), dts);
    for (int e = 0; e < b.size(); ++e) EXPECT_NEAR(dts[e], le / c, 1e-13 * le / c) << fc.name;
  }
}

// ---- failure, threads ---------------------------------------------------------------------

TEST(SolidBatch, FailureReportsLowestElement) {
  const double h = 0.01;
  for (const auto& fc : kForms) {
    const Mesh m = fc.wedge ? split_to_wedges(block(2, h)) : block(2, h);
    SolidBatch b(make_init(fc.form, muscle(0.495), m), m.X.data());
    const std::vector<double> v(m.X.size(), 0.0);
    // Push the interior node (13, a bottom corner of every top-layer hex) up. 5h: even the
    // mean-gradient J of the top cubes is 1 + 5h * (-1/(4h)) = -1/4. 2.5h: mean J = 3/8 > 0
    // but at the Gauss point next to node 13 J = 1 - 2.5 (1 + 1/sqrt3)^2 / 4 = -0.55: only
    // the selective forms (which evaluate F there) see an inversion.
    for (double push : {2.5, 5.0}) {
      std::vector<double> x = m.X;
      x[3 * 13 + 2] += push * h;
      int expected = -1;
      for (int e = 0; e < b.size() && expected < 0; ++e) {
        const PointGradients pg = test_gradients(m, e, fc.wedge);
        double Jmin = grad(x, m.conn[e], pg.Bmean).determinant();
        if (fc.form != SolidFormulation::Hex1Point)
          for (const auto& B : pg.B) Jmin = std::min(Jmin, grad(x, m.conn[e], B).determinant());
        if (Jmin <= 0) expected = e;
      }
      if (push == 5.0 || fc.form != SolidFormulation::Hex1Point) ASSERT_GE(expected, 0);
      if (push == 2.5 && fc.form == SolidFormulation::Hex1Point) ASSERT_EQ(expected, -1);
      const SolidPassResult r = b.compute(x.data(), v.data(), 1e-6);
      EXPECT_EQ(r.failed, expected) << fc.name << " push " << push;
      EXPECT_FALSE(r.failed_nan);
      if (r.failed >= 0) {  // a failed element contributes no force and reports no stress
        const size_t nf = static_cast<size_t>(b.nodes_per_element()) * 3;
        for (size_t k = 0; k < nf; ++k) EXPECT_EQ(b.element_forces()[r.failed * nf + k], 0.0) << fc.name;
        expect_rows_are_group_sums(b, fc.name);  // and it is left out of the node rows
        if (fc.form == SolidFormulation::Hex1Point)
          for (double s : b.cauchy_stress(r.failed, x.data())) EXPECT_EQ(s, 0.0) << fc.name;
      }
    }
    std::vector<double> x = m.X;
    x[3 * 26] = std::nan("");
    const SolidPassResult r = b.compute(x.data(), v.data(), 1e-6);
    EXPECT_EQ(r.failed, fc.wedge ? 14 : 7) << fc.name;  // node 26 belongs to the last hex only
    EXPECT_TRUE(r.failed_nan);
  }
}

TEST(SolidBatch, ThreadCountDoesNotChangeResults) {
  const double h = 0.01;
  Mesh hexes = block(10, h);
  for (int n = 0; n < hexes.nodes(); ++n)  // smooth deterministic distortion
    move(hexes, n, 0.1 * h * std::sin(n * 1.3), 0.1 * h * std::cos(n * 0.7),
         0.1 * h * std::sin(n * 2.1));
  const OgdenParams mat = muscle(0.495, 1);
  for (const auto& fc : kForms) {
    const Mesh m = fc.wedge ? split_to_wedges(hexes) : hexes;
    std::vector<double> x = m.X, v(m.X.size());
    for (int n = 0; n < m.nodes(); ++n) {
      const double X = m.X[3 * n], Y = m.X[3 * n + 1], Z = m.X[3 * n + 2];
      x[3 * n] += 0.1 * X + 0.003 * Y * Z / h;  // gradients up to ~0.1: no inversion
      x[3 * n + 1] += -0.05 * Y + 0.002 * X * X / h;
      x[3 * n + 2] += 0.02 * X;
      v[3 * n] = -3.0 * X / h;
      v[3 * n + 1] = std::sin(Y / h);
      v[3 * n + 2] = -Z / h;
    }
    std::vector<double> f[2];
    double dt[2];
    for (int t = 0; t < 2; ++t) {
      omp_set_num_threads(t + 1);
      SolidBatch b(make_init(fc.form, mat, m, 1, 0.1), m.X.data());
      const SolidPassResult r = b.compute(x.data(), v.data(), 1e-5);
      ASSERT_EQ(r.failed, -1);
      f[t] = element_forces(b);
      expect_rows_are_group_sums(b, fc.name);
      ASSERT_GE(b.force_rows(), 8);  // 1000 (2000) elements: several groups
      for (int k = 0; k < b.force_rows(); ++k)
        f[t].insert(f[t].end(), b.force_row(k), b.force_row(k) + 3);
      dt[t] = r.dt_min;
    }
    omp_set_num_threads(omp_get_num_procs());
    ASSERT_EQ(f[0].size(), f[1].size());
    EXPECT_EQ(std::memcmp(f[0].data(), f[1].data(), f[0].size() * sizeof(double)), 0) << fc.name;
    EXPECT_EQ(dt[0], dt[1]);
  }
}
