// Solid muscle + Hill element in parallel between two rigid end plates.
//
// An Ogden block (muscle parameters, PR 0.495), 20 x 5 x 5 mm, 8 x 2 x 2 ELFORM 1 hexa with
// IHQ 4, lies along x. Its x = 0 face nodes are *CONSTRAINED_EXTRA_NODES_SET of bone A (a
// *PART_INERTIA rigid body held by CMO 1, CON1 7, CON2 7). Its x = L face nodes are either extra
// nodes of bone B (a *PART_INERTIA body, CMO 1 CON1 5 CON2 7, pulled in x by
// *BOUNDARY_PRESCRIBED_MOTION_RIGID VAD 0) or, variant 2, a *CONSTRAINED_NODAL_RIGID_BODY that
// is itself driven by *BOUNDARY_PRESCRIBED_MOTION_RIGID (x: the velocity curve; y, z and the
// three rotations: velocity 0). A *MAT_SPRING_MUSCLE element joins the centre node of plate A
// to the centre node of plate B (on the block axis, so parallel to the block and without
// moment). The velocity ramps smoothly (quintic, 10 ms, six periods of the block's first axial
// mode) to V = 0.1 m/s (strain rate 5/s) and stays there.
//
// Checks, at several times of the constant-velocity phase:
//  1. bone B's reaction_force x = F_solid + F_hill within 1 %,
//  2. bone A's reaction_force x = -(F_solid,A + F_hill) within 1 %,
//  where F_hill = FMAX f_TL(l/L0) f_TV(v/VMAX) with curves interpolated by hand here, and
//  F_solid = sum over the four elements of the layer next to the plate of (sigma . a)_x:
//  sigma the element's Cauchy stress, a = J Fbar^-T e_x A0 the element's current x-section
//  area (Nanson) with Fbar its mean deformation gradient, taken from the node positions
//  (columns: face-centre differences / cell size). That is the section area of the homogeneous
//  deformation the one-point element represents, the one its sigma belongs to. The exact
//  mid-section vector area of the trilinear shape, (A(+x face) + A(-x face)) / 2 with the
//  bilinear quad area (p3 - p1) x (p4 - p2) / 2, differs from it at second order in the
//  element's non-uniformity (the plate end is a tapered element): printed as Fmid/FsB-1,
//  measured 3e-4 at lambda 1.05 rising to 1e-2 at lambda 1.275; with it check 1 reads 0.74 %.
//  Why that is the force the solid transmits: cut the block at the layer's mid-section; the free
//  body "plate + half layer" is in equilibrium under the reaction, the Hill force, the traction
//  sigma . n over the cut and its inertia. The half-layer's mass is lumped on the plate nodes,
//  which belong to the prescribed body (a = 0 at constant velocity), so the inertia term
//  vanishes exactly at the plate; as a bound for using the stress of the *layer* we also report
//  rho V_layer max|a_x| of the layer's free nodes, and the block's total inertia force
//  sum m a_x (the difference between the two plates' solid forces). For one-point elements
//  (f_a = -V0 F S Bbar0_a) the x = L face nodes receive exactly J sigma Fbar^-T e_x A0 =
//  sigma . a in total, so check 1
//  tests the bone bookkeeping (extra nodes / nodal rigid body, prescribed-motion reaction, Hill
//  force, element stress output) and not the discretisation; hourglass forces (IHQ 4) sum to
//  zero over a face up to terms in (h . x), small here.
//  3. F_solid against the uniaxial closed form P(lambda) A0 of the compressible Ogden material
//     (lambda = current plate distance / L, lateral stretch from sigma_yy = 0). The plates stop
//     the lateral contraction at the ends, which can only stiffen the block; the printed ratio is
//     asserted loosely (see the bound at the assertion).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "reference.hpp"

namespace {

using namespace ver;
using Eigen::Vector3d;

// Piecewise-linear interpolation with constant ends (as *DEFINE_CURVE), evaluated here.
double lin(const std::vector<double>& x, const std::vector<double>& y, double s) {
  if (s <= x.front()) return y.front();
  if (s >= x.back()) return y.back();
  size_t q = 1;
  while (x[q] < s) ++q;
  return y[q - 1] + (y[q] - y[q - 1]) * (s - x[q - 1]) / (x[q] - x[q - 1]);
}

struct Setup {
  double L = 0.020, W = 0.005, H = 0.005;
  int nx = 8, ny = 2, nz = 2;
  double V = 0.1, t_ramp = 0.010, t_end = 0.060;
  double FMAX = 4.0, L0 = 0.020, VMAX = 0.4;
  std::vector<double> tlx = {0.5, 1.0, 1.2, 1.5, 2.0}, tly = {0.0, 1.0, 0.9, 0.6, 0.2};
  std::vector<double> tvx = {-1.0, 0.0, 0.5, 1.0}, tvy = {0.0, 1.0, 1.4, 1.6};
  MatRef mat = muscle(0.495);
};

constexpr int kBoneA = 11, kBoneB = 12, kPlateB = 100;

std::string end_plate_deck(const Setup& s, const Mesh& m, bool nodal_plate) {
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.section(1, 1);
  d.ogden(1, s.mat);
  d.hourglass(1, 4, 0.1);
  d.part(1, 1, 1, 1);
  const auto faceA = m.nodes_where([](int i, int, int) { return i == 0; });
  const auto faceB = m.nodes_where([&](int i, int, int) { return i == m.nx; });
  d.node_set(1, faceA);
  d.node_set(2, faceB);
  // Bones: rigid bodies with given mass properties beyond the ends of the block.
  d.line("*SECTION_SOLID\n11, 1");
  d.line("*MAT_RIGID\n11, 1000.0, 1.0e9, 0.3\n1, 7, 7");
  d.line("*MAT_RIGID\n12, 1000.0, 1.0e9, 0.3\n1, 5, 7");
  auto bone = [&](int pid, int mid, double xc) {
    d.line("*PART_INERTIA\nbone " + std::to_string(pid));
    d.line(std::to_string(pid) + ", 11, " + std::to_string(mid));
    d.line(num(xc) + ", " + num(0.5 * s.W) + ", " + num(0.5 * s.H) + ", 0.05, 0, 0");
    d.line("1.0e-5, 0.0, 0.0, 1.0e-5, 0.0, 1.0e-5");
    d.line("0.0, 0.0, 0.0, 0.0, 0.0, 0.0");
  };
  bone(kBoneA, 11, -0.005);
  d.line("*CONSTRAINED_EXTRA_NODES_SET\n" + std::to_string(kBoneA) + ", 1, 0");
  // Velocity: quintic smooth ramp to V (sampled), then constant.
  std::vector<double> tc, vc;
  for (int q = 0; q <= 40; ++q) {
    tc.push_back(s.t_ramp * q / 40.0);
    vc.push_back(smooth5(q / 40.0));
  }
  tc.push_back(10.0);
  vc.push_back(1.0);
  d.curve(1, tc, vc);
  d.curve(2, {0.0, 10.0}, {0.0, 0.0});
  if (!nodal_plate) {
    bone(kBoneB, 12, s.L + 0.005);
    d.line("*CONSTRAINED_EXTRA_NODES_SET\n" + std::to_string(kBoneB) + ", 2, 0");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID\n" + std::to_string(kBoneB) + ", 1, 0, 1, " + num(s.V));
  } else {
    d.line("*CONSTRAINED_NODAL_RIGID_BODY\n" + std::to_string(kPlateB) + ", 0, 2");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID\n" + std::to_string(kPlateB) + ", 1, 0, 1, " + num(s.V));
    for (int dof : {2, 3, 5, 6, 7})
      d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID\n" + std::to_string(kPlateB) + ", " + std::to_string(dof) +
             ", 0, 2, 1.0");
  }
  // Hill muscle between the plate centres. MID L0 VMAX SV A FMAX TL TV / FPE LMAX KSH.
  d.line("*SECTION_DISCRETE\n21, 0\n0.0, 0.0");
  d.line("*MAT_SPRING_MUSCLE\n21, " + num(s.L0) + ", " + num(s.VMAX) + ", 1.0, 1.0, " + num(s.FMAX) +
         ", -3, -4\n1.0, 0.0, 0.0");
  d.curve(3, s.tlx, s.tly);
  d.curve(4, s.tvx, s.tvy);
  d.line("*PART\nhill\n21, 21, 21");
  d.line("*ELEMENT_DISCRETE\n1, 21, " + std::to_string(m.nid(0, m.ny / 2, m.nz / 2)) + ", " +
         std::to_string(m.nid(m.nx, m.ny / 2, m.nz / 2)));
  d.line("*CONTROL_TIMESTEP\n0.0, 0.9");
  d.termination(s.t_end);
  return d.write(nodal_plate ? "end_plates_nodal" : "end_plates_extra");
}

// Vector area of the quad p1 p2 p3 p4 (exact for a bilinear face).
Vector3d quad_area(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& e) {
  return 0.5 * (c - a).cross(e - b);
}

struct Measured {
  double t = 0, stretch = 0;
  double RB = 0, RA = 0, FsB = 0, FsA = 0, Fh = 0, Fh_sim = 0, Fh_ref = 0;
  double inertia_layer = 0, inertia_block = 0, uniaxial = 0, FsB_mid = 0;
};

void run_variant(bool nodal_plate) {
  const Setup s;
  const Mesh m = block(s.nx, s.ny, s.nz, s.L, s.W, s.H, [](int, int, int) { return std::make_pair(1, false); });
  SimRun r(end_plate_deck(s, m, nodal_plate), 1);
  const char* name = nodal_plate ? "nodal-rigid-body plate B" : "extra-node plate B";
  int bA = -1, bB = -1;
  for (int b = 0; b < r.sim->rigid_body_count(); ++b) {
    const auto id = r.sim->rigid_body_result(b).id;
    if (id == kBoneA) bA = b;
    if (id == (nodal_plate ? kPlateB : kBoneB)) bB = b;
  }
  ASSERT_GE(bA, 0);
  ASSERT_GE(bB, 0);
  const double A0 = s.W * s.H;
  const int64_t hillA = m.nid(0, m.ny / 2, m.nz / 2), hillB = m.nid(m.nx, m.ny / 2, m.nz / 2);

  // Section force of the layer of cells i (4 elements): sum (sigma . A_mid)_x.
  auto layer_force = [&](int i, bool exact_mid = false) {
    double F = 0;
    for (int k = 0; k < m.nz; ++k)
      for (int j = 0; j < m.ny; ++j) {
        const int64_t eid = 1 + i + m.nx * (j + m.ny * k);
        const auto& c = m.elems[eid - 1].n;
        auto X = [&](int q) { return r.x(c[q]); };
        const Vector3d Ap = quad_area(X(1), X(2), X(6), X(5));  // +x face, normal +x
        const Vector3d Am = quad_area(X(0), X(3), X(7), X(4));  // -x face, normal +x
        const Eigen::Matrix3d sig = voigt_to_mat(r.elem(eid).stress);
        if (exact_mid) {
          F += (sig * (0.5 * (Ap + Am)))(0);
        } else {
          // Mean gradient of the element (columns: face-centre differences / cell size) and
          // Nanson's area J Fbar^-T N A0 of its x-section.
          const double h[3] = {m.lx / m.nx, m.ly / m.ny, m.lz / m.nz};
          const int plus[3][4] = {{1, 2, 5, 6}, {2, 3, 6, 7}, {4, 5, 6, 7}};
          const int minus[3][4] = {{0, 3, 4, 7}, {0, 1, 4, 5}, {0, 1, 2, 3}};
          Eigen::Matrix3d Fb;
          for (int dd = 0; dd < 3; ++dd) {
            Vector3d sp = Vector3d::Zero(), sm = Vector3d::Zero();
            for (int q = 0; q < 4; ++q) {
              sp += X(plus[dd][q]);
              sm += X(minus[dd][q]);
            }
            Fb.col(dd) = (sp - sm) / (4.0 * h[dd]);
          }
          const Vector3d An = Fb.determinant() * Fb.inverse().transpose() * Vector3d(h[1] * h[2], 0, 0);
          F += (sig * An)(0);
        }
      }
    return F;
  };
  // rho V_layer max |a_x| over the layer's free nodes (node plane ib), and sum m a_x over the
  // block's free nodes.
  auto layer_inertia = [&](int ib, double Vlayer) {
    double amax = 0;
    for (int64_t n : m.nodes_where([&](int i, int, int) { return i == ib; }))
      amax = std::max(amax, std::fabs(r.sim->a()[3 * r.node(n)]));
    return s.mat.rho * Vlayer * amax;
  };
  auto block_inertia = [&]() {
    double f = 0;
    for (int64_t n : m.nodes_where([&](int i, int, int) { return i > 0 && i < m.nx; }))
      f += r.sim->mass()[r.node(n)] * r.sim->a()[3 * r.node(n)];
    return f;
  };

  const std::vector<double> checks = {0.015, 0.020, 0.030, 0.040, 0.050, 0.060};
  size_t next = 0;
  std::vector<Measured> rows;
  double worst_B = 0, worst_A = 0, worst_hill = 0;
  int n_const = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    const double t = r.sim->time();
    if (t < s.t_ramp + 0.002) continue;
    // Every step of the constant-velocity phase is checked; the listed times are printed.
    const auto B = r.sim->rigid_body_result(bB), A = r.sim->rigid_body_result(bA);
    const double lh = (r.x(hillB) - r.x(hillA)).norm();
    const double vh = B.v[0] - A.v[0];
    const double Fh = s.FMAX * lin(s.tlx, s.tly, lh / s.L0) * lin(s.tvx, s.tvy, vh / s.VMAX);
    const double Fh_sim = r.sim->discrete_result(0).force;
    const double FsB = layer_force(m.nx - 1), FsA = layer_force(0);
    ++n_const;
    worst_B = std::max(worst_B, std::fabs(B.reaction_force[0] / (FsB + Fh) - 1));
    worst_A = std::max(worst_A, std::fabs(A.reaction_force[0] / (-(FsA + Fh)) - 1));
    worst_hill = std::max(worst_hill, std::fabs(Fh_sim / Fh - 1));
    if (next < checks.size() && (t >= checks[next] - 0.5 * r.sim->dt() || r.sim->finished())) {
      ++next;
      Measured q;
      q.t = t;
      q.RB = B.reaction_force[0];
      q.RA = A.reaction_force[0];
      q.FsB = FsB;
      q.FsA = FsA;
      q.FsB_mid = layer_force(m.nx - 1, true);
      q.Fh = Fh;
      q.Fh_sim = Fh_sim;
      // Plate distance: mean x of face B minus mean x of face A.
      double xa = 0, xb = 0;
      const auto fa = m.nodes_where([](int i, int, int) { return i == 0; });
      const auto fb = m.nodes_where([&](int i, int, int) { return i == m.nx; });
      for (int64_t n : fa) xa += r.x(n)(0) / fa.size();
      for (int64_t n : fb) xb += r.x(n)(0) / fb.size();
      q.stretch = (xb - xa) / s.L;
      q.uniaxial = nominal_compressible(s.mat, q.stretch) * A0;
      const double Vlayer = A0 * s.L / s.nx;
      q.inertia_layer = std::max(layer_inertia(m.nx - 1, Vlayer), layer_inertia(1, Vlayer));
      q.inertia_block = block_inertia();
      rows.push_back(q);
    }
  }
  ASSERT_GT(n_const, 100);
  ASSERT_GE(rows.size(), 5u);
  std::printf("end plates, %s: %d constant-velocity cycles, dt %.3e\n", name, n_const, r.sim->dt());
  std::printf("  %7s %7s %9s %9s %9s %9s %9s %9s %10s %10s %9s %10s %10s %9s %10s\n", "t", "lambda", "R_B", "Fs_B",
              "F_hill", "Fhill_sim", "R_B/sum-1", "R_A", "-R_A/sum-1", "Fs_A", "P*A0", "FsB/PA0-1", "rhoV|a|",
              "sum m a", "Fmid/FsB-1");
  for (const auto& q : rows) {
    std::printf("  %7.4f %7.4f %9.5f %9.5f %9.5f %9.5f %9.2e %9.5f %10.2e %10.5f %9.5f %10.4f %10.2e %9.2e %10.2e\n", q.t,
                q.stretch, q.RB, q.FsB, q.Fh, q.Fh_sim, q.RB / (q.FsB + q.Fh) - 1, q.RA, -q.RA / (q.FsA + q.Fh) - 1,
                q.FsA, q.uniaxial, q.FsB / q.uniaxial - 1, q.inertia_layer, q.inertia_block, q.FsB_mid / q.FsB - 1);
    EXPECT_NEAR(q.RB / (q.FsB + q.Fh), 1.0, 0.01) << name << " t = " << q.t;
    EXPECT_NEAR(-q.RA / (q.FsA + q.Fh), 1.0, 0.01) << name << " t = " << q.t;
    // The layer inertia that a layer-stress section force neglects is small against the force.
    EXPECT_LT(q.inertia_layer, 0.01 * q.FsB) << name << " t = " << q.t;
    // Uniaxial closed form: the end constraint only stiffens (>= -1 %, allowing the dynamic
    // ripple), and for a 4:1 block constrained over 1/8 of its length at each end a
    // stiffening beyond 15 % would mean a wrong force (measured values are printed above).
    EXPECT_GT(q.FsB / q.uniaxial, 0.99) << name << " t = " << q.t;
    EXPECT_LT(q.FsB / q.uniaxial, 1.15) << name << " t = " << q.t;
  }
  std::printf("  max over all constant-velocity cycles: |R_B/(Fs_B+F_hill)-1| %.3e, |-R_A/(Fs_A+F_hill)-1| %.3e, "
              "|F_hill,sim/F_hill-1| %.3e\n",
              worst_B, worst_A, worst_hill);
  EXPECT_LT(worst_B, 0.01) << name;
  EXPECT_LT(worst_A, 0.01) << name;
  EXPECT_LT(worst_hill, 1e-3) << name;
  // The Hill force must be a real share of the total, or check 1 would not test it.
  EXPECT_GT(rows.back().Fh, 0.2 * rows.back().FsB);
}

TEST(EndPlates, ExtraNodesBothBones) { run_variant(false); }
TEST(EndPlates, NodalRigidBodyPlatePulled) { run_variant(true); }

}  // namespace
