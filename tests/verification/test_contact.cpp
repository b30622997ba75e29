// Contact, whole runs through read_deck + Simulation, each against a closed form or a hand
// calculation written here:
//
//   a. rigid shells: mass = area x thickness x density (a hand sum over the shells).
//   b. an elastic block dropped on a rigid shell plane (frictionless, VDC = 0): it rebounds (at
//      more than 0.9 of its impact speed: little energy stays in vibrations); no
//      node penetrates the plane's contact surface by more than 1 % of the element size; the
//      energy balance (kinetic + internal + sliding = initial) holds within 1 % over the impact.
//   c. a block sliding on a rigid plane under gravity with Coulomb friction mu: the centre's
//      deceleration is mu g within 1 %; friction work = lost kinetic energy within 1 %.
//   d. the same block pushed by a horizontal load below mu_s N: it sticks.
//   e. two identical blocks colliding head-on (surface to surface): the momentum stays zero to
//      round-off and the response is mirror-symmetric.
//   f. the same two blocks as one part under single-surface contact: no node of one block gets
//      into the other, and the energy balance holds within 2 %.
//   g. the exterior faces of a block part: 2 (nx ny + ny nz + nz nx) faces, each pointing out of
//      the block, with the SOFT = 0 factor K A^2 / V = K h of a cube of size h.
//   i. outputs: rcforc.csv's slave and master forces are equal and opposite and push the block
//      up during the impact; sleout.csv's total is glstat.csv's sliding energy.
//   j. determinism: a contact run of more than 1024 solids (the element pass threaded) gives
//      bitwise the same positions and sliding energy on 1 and 2 threads.
//   k. a free rigid shell plate (a bone) hitting a block at rest: once they separate, the total
//      momentum (block nodes + rigid body) is the plate's initial momentum to round-off.
//   l. *MAT_NULL shells as a contact skin on the block's bottom: they add area x thickness x RO
//      to the nodes, and as the slave surface (stiffness from YM) they make the block rebound.
//   h. initial penetrations: IGNORE = 0 moves the slave nodes onto the surface (and reports
//      them); IGNORE = 1 keeps them without a force, so a block resting in the plane stays at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "neckdyn/contact/contact_set.hpp"
#include "neckdyn/output/writers.hpp"
#include "reference.hpp"

namespace {

using namespace ver;
using Eigen::Vector3d;

constexpr int64_t kPlaneNode0 = 100000;  // plane node ids start here
constexpr int64_t kPlaneShell0 = 900000;

// Comma-format writers for the contact keywords.
struct CDeck : Deck {
  // A square rigid plane of n x n shells of thickness t, centred at (cx, cy), its mid-surface at
  // z = z0, all six dofs held (CMO = 1, CON1 = CON2 = 7).
  void rigid_plane(int pid, int secid, int mid, double cx, double cy, double half, int n, double z0, double t,
                   double rho, bool held = true) {
    line("*SECTION_SHELL\n" + std::to_string(secid) + ", 2\n" + num(t) + ", " + num(t) + ", " + num(t) + ", " +
         num(t));
    line("*MAT_RIGID\n" + std::to_string(mid) + ", " + num(rho) + ", 1.0e9, 0.3\n" + (held ? "1.0, 7, 7" : "0.0, 0, 0"));
    line("*PART\nplane\n" + std::to_string(pid) + ", " + std::to_string(secid) + ", " + std::to_string(mid));
    line("*NODE");
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        line(std::to_string(kPlaneNode0 + i + (n + 1) * j) + ", " + num(cx - half + 2.0 * half * i / n) + ", " +
             num(cy - half + 2.0 * half * j / n) + ", " + num(z0));
    line("*ELEMENT_SHELL");
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        auto id = [&](int a, int b) { return std::to_string(kPlaneNode0 + (i + a) + (n + 1) * (j + b)); };
        line(std::to_string(kPlaneShell0 + i + n * j) + ", " + std::to_string(pid) + ", " + id(0, 0) + ", " +
             id(1, 0) + ", " + id(1, 1) + ", " + id(0, 1));
      }
  }
  void contact(const std::string& kw, int ssid, int msid, int sstyp, int mstyp, double fs, double fd, double vdc,
               int soft = 0, int ignore = 0) {
    line(kw + "\n" + std::to_string(ssid) + ", " + std::to_string(msid) + ", " + std::to_string(sstyp) + ", " +
         std::to_string(mstyp) + "\n" + num(fs) + ", " + num(fd) + ", 0.0, 0.0, " + num(vdc) + "\n1.0, 1.0\n" +
         std::to_string(soft) + ", 0.1\n0.0\n1, " + std::to_string(ignore));
  }
};

Vector3d centre_velocity(const SimRun& r, const std::vector<int64_t>& ids) {
  Vector3d p = Vector3d::Zero();
  double mt = 0.0;
  for (int64_t id : ids) {
    const double m = r.sim->mass()[r.node(id)];
    p += m * r.v(id);
    mt += m;
  }
  return p / mt;
}

std::vector<int64_t> all_ids(const Mesh& m) {
  std::vector<int64_t> ids;
  for (size_t q = 0; q < m.X.size(); ++q) ids.push_back(static_cast<int64_t>(q) + 1);
  return ids;
}

// ---------------------------------------------------------------------------------------------
TEST(ContactVerification, RigidShellMassFromAreaThicknessDensity) {
  CDeck d;
  const Mesh m = block(1, 1, 1, 0.01, 0.01, 0.01, [](int, int, int) { return std::pair{1, false}; });
  d.termination(1e-4);
  d.nodes(m);
  d.section(1, 1);
  d.mat_elastic(1, 1000.0, 1e6, 0.3);
  d.part(1, 1, 1);
  d.elements(m);
  // 4 x 4 shells of 0.05 x 0.05 m, 2 mm thick, density 2000: 16 * 0.0025 * 0.002 * 2000.
  d.rigid_plane(2, 2, 2, 0.0, 0.0, 0.1, 4, -0.5, 0.002, 2000.0);
  const double expect = 16 * (0.05 * 0.05) * 0.002 * 2000.0;
  SimRun r(d.write("contact_shell_mass"));
  ASSERT_EQ(r.sim->rigid_body_count(), 1);
  EXPECT_NEAR(r.sim->rigid_body_result(0).mass, expect, 1e-12 * expect);
}

// Block of nx x nx x nz elements of size h above a rigid plane whose contact surface (mid-surface
// + t/2) touches the block's bottom face.
struct DropSetup {
  double h = 0.01, E = 1e6, nu = 0.3, rho = 1000.0, t = 0.002;
  int nx = 4, nz = 4;
  Mesh mesh;
  double lift = 0.0;  // the plane's contact surface at z = lift (> 0: the block starts in it)
  int ignore = 0;
  int soft = 0;
  bool outputs = false;  // *DATABASE_RCFORC, *DATABASE_SLEOUT, *DATABASE_GLSTAT every 0.1 ms
  std::string deck(const std::string& name, double v0, double vx, double mu, double g, double gx, double endtim) {
    CDeck d;
    mesh = block(nx, nx, nz, nx * h, nx * h, nz * h, [](int, int, int) { return std::pair{1, false}; });
    d.termination(endtim);
    d.timestep(0.5);
    d.nodes(mesh);
    d.section(1, 2);
    d.mat_elastic(1, rho, E, nu);
    d.part(1, 1, 1);
    d.elements(mesh);
    d.rigid_plane(2, 2, 2, 0.5 * nx * h, 0.5 * nx * h, nx * h * 1.5, 6, lift - 0.5 * t, t, 1000.0);
    d.contact("*CONTACT_AUTOMATIC_NODES_TO_SURFACE", 1, 2, 3, 3, mu, mu, 0.0, soft, ignore);
    for (size_t q = 0; q < mesh.X.size(); ++q)
      if (v0 != 0.0 || vx != 0.0) d.initial_velocity_node(static_cast<int64_t>(q) + 1, vx, 0.0, -v0);
    // Gravity ramped over 20 ms and the horizontal load from 30 to 50 ms: quasi-static, so
    // that the normal force does not swing through zero.
    if (g != 0.0) {
      d.curve(1, {0.0, 0.02, 10.0}, {0.0, 1.0, 1.0});
      d.body_z(1, g);
    }
    if (gx != 0.0) {
      d.curve(2, {0.0, 0.03, 0.05, 10.0}, {0.0, 0.0, 1.0, 1.0});
      d.line("*LOAD_BODY_X\n2, " + num(gx));
    }
    d.no_bulk_viscosity();
    if (outputs)
      for (const char* kw : {"*DATABASE_RCFORC", "*DATABASE_SLEOUT", "*DATABASE_GLSTAT"}) d.line(std::string(kw) + "\n1.0e-4");
    return d.write(name);
  }
};

class DropSoft : public ::testing::TestWithParam<int> {};

TEST_P(DropSoft, BlockDroppedOnRigidPlaneRebounds) {
  DropSetup s;
  s.soft = GetParam();
  const double v0 = 0.01;
  SimRun r(s.deck("contact_drop_soft" + std::to_string(s.soft), v0, 0.0, 0.0, 0.0, 0.0, 0.012));
  const auto ids = all_ids(s.mesh);
  const double e0 = r.sim->energies().total;
  double worst_pen = 0.0, worst_err = 0.0;
  while (!r.sim->finished()) {
    r.sim->step();
    for (int64_t id : ids) worst_pen = std::max(worst_pen, -r.x(id)(2));  // the contact surface is z = 0
    const neckdyn::Energies e = r.sim->energies();
    worst_err = std::max(worst_err, std::fabs(e.kinetic + e.internal + e.hourglass + e.sliding - e0) / e0);
  }
  const Vector3d vc = centre_velocity(r, ids);
  EXPECT_GT(vc(2), 0.9 * v0) << "the block rebounds";
  EXPECT_LT(worst_pen, 0.01 * s.h);
  EXPECT_LT(worst_err, 0.01);
  EXPECT_EQ(r.sim->contacts()->result(0).contacts, 0) << "out of contact after the rebound";
}
INSTANTIATE_TEST_SUITE_P(ContactVerification, DropSoft, ::testing::Values(0, 1));

TEST(ContactVerification, SlidingBlockDeceleratesAtMuG) {
  DropSetup s;
  s.E = 1e8;  // stiff: the normal force settles fast
  s.nz = 2;
  const double mu = 0.3, g = 9.81, v0 = 0.5;
  SimRun r(s.deck("contact_slide", 0.0, v0, mu, g, 0.0, 0.1));
  const auto ids = all_ids(s.mesh);
  // Fit v_x(t) = a + b t over the sliding window (after the gravity transient, before a stop).
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  double mass = 0.0;
  for (int64_t id : ids) mass += r.sim->mass()[r.node(id)];
  const double ke0 = 0.5 * mass * v0 * v0;
  while (!r.sim->finished()) {
    r.sim->step();
    const double t = r.sim->time();
    if (t < 0.03) continue;
    const double vx = centre_velocity(r, ids)(0);
    st += t;
    sv += vx;
    stt += t * t;
    stv += t * vx;
    ++n;
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  EXPECT_NEAR(-slope, mu * g, 0.01 * mu * g);
  const Vector3d vc = centre_velocity(r, ids);
  const double lost = ke0 - 0.5 * mass * (vc(0) * vc(0));
  EXPECT_NEAR(r.sim->energies().friction, lost, 0.01 * lost);
}

TEST(ContactVerification, BlockSticksBelowStaticFriction) {
  DropSetup s;
  s.E = 1e8;
  s.nz = 2;
  const double mu = 0.3, g = 9.81;
  // Horizontal load 0.5 mu g per unit mass: below mu N, so the block must not slide. Sliding
  // freely it would move 0.5 * 0.5 mu g t^2 = 3.7 mm in 0.1 s.
  SimRun r(s.deck("contact_stick", 0.0, 0.0, mu, g, 0.5 * mu * g, 0.1));
  const auto ids = all_ids(s.mesh);
  while (!r.sim->finished()) r.sim->step();
  double ux = 0.0;
  for (int64_t id : ids) ux = std::max(ux, std::fabs(r.x(id)(0) - s.mesh.X[id - 1][0]));
  const double free_slide = 0.5 * 0.5 * mu * g * 0.1 * 0.1;
  EXPECT_LT(ux, 0.01 * free_slide);
}

// Two 3 x 3 x 3 blocks, the second above the first with a gap of h / 1000 (node and element ids
// + 1000), closing at 2 v0; `single`: both in part 1 with single-surface contact, otherwise
// parts 1 and 2 with surface-to-surface contact.
std::string head_on_deck(const Mesh& a, double h, double v0, bool single) {
  CDeck d;
  // The second block: the same mesh above the first with a gap of h / 1000, ids + 1000.
  const double gap = 1e-3 * h;
  d.termination(0.006);
  d.timestep(0.5);
  d.nodes(a);
  d.line("*NODE");
  for (size_t q = 0; q < a.X.size(); ++q)
    d.line(std::to_string(1000 + q + 1) + ", " + num(a.X[q][0]) + ", " + num(a.X[q][1]) + ", " +
           num(a.X[q][2] + 3 * h + gap));
  d.section(1, 2);
  d.mat_elastic(1, 1000.0, 1e6, 0.3);
  d.part(1, 1, 1);
  if (!single) d.part(2, 1, 1);
  d.elements(a);
  d.line("*ELEMENT_SOLID");
  for (const Elem& e : a.elems) {
    std::string row = std::to_string(1000 + e.id) + (single ? ", 1" : ", 2");
    for (int64_t n : e.n) row += ", " + std::to_string(1000 + n);
    d.line(row);
  }
  if (single) d.contact("*CONTACT_AUTOMATIC_SINGLE_SURFACE", 1, 0, 3, 0, 0.0, 0.0, 0.0);
  else d.contact("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", 1, 2, 3, 3, 0.0, 0.0, 0.0);
  for (size_t q = 0; q < a.X.size(); ++q) {
    d.initial_velocity_node(static_cast<int64_t>(q) + 1, 0.0, 0.0, v0);
    d.initial_velocity_node(1000 + static_cast<int64_t>(q) + 1, 0.0, 0.0, -v0);
  }
  d.no_bulk_viscosity();
  return d.write(single ? "contact_single_surface" : "contact_head_on");
}

TEST(ContactVerification, HeadOnBlocksConserveMomentumAndSymmetry) {
  const double h = 0.01, v0 = 0.01, gap = 1e-3 * h;
  const Mesh a = block(3, 3, 3, 3 * h, 3 * h, 3 * h, [](int, int, int) { return std::pair{1, false}; });
  SimRun r(head_on_deck(a, h, v0, false));
  const double zmid = 3 * h + 0.5 * gap;
  double worst_p = 0.0, worst_sym = 0.0, mass = 0.0;
  for (size_t q = 0; q < a.X.size(); ++q) mass += r.sim->mass()[r.node(static_cast<int64_t>(q) + 1)];
  bool touched = false;
  while (!r.sim->finished()) {
    r.sim->step();
    Vector3d p = Vector3d::Zero();
    for (size_t q = 0; q < a.X.size(); ++q) {
      const int64_t ia = static_cast<int64_t>(q) + 1;
      const int64_t ib = 1000 + ia;
      p += r.sim->mass()[r.node(ia)] * r.v(ia) + r.sim->mass()[r.node(ib)] * r.v(ib);
      // Node q of block B mirrors node (i, j, 3 - k) of block A about z = zmid.
      const auto ijk = a.ijk(ia);
      const int64_t mirror = a.nid(ijk[0], ijk[1], 3 - ijk[2]);
      const Vector3d xa = r.x(mirror), xb = r.x(ib);
      worst_sym = std::max({worst_sym, std::fabs(xa(0) - xb(0)), std::fabs(xa(1) - xb(1)),
                            std::fabs((zmid - xa(2)) - (xb(2) - zmid))});
    }
    worst_p = std::max(worst_p, p.norm());
    touched |= r.sim->contacts()->result(0).contacts > 0;
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(worst_p, 1e-12 * mass * v0);
  EXPECT_LT(worst_sym, 1e-8 * h);
  // The blocks rebound: each centre moves away from the other at the end.
  EXPECT_LT(centre_velocity(r, all_ids(a))(2), 0.0);
}

TEST(ContactVerification, SingleSurfaceKeepsBlocksApartAndBalancesEnergy) {
  const double h = 0.01, v0 = 0.01;
  const Mesh a = block(3, 3, 3, 3 * h, 3 * h, 3 * h, [](int, int, int) { return std::pair{1, false}; });
  SimRun r(head_on_deck(a, h, v0, true));
  const double e0 = r.sim->energies().total;
  double worst_err = 0.0, worst_in = 0.0;
  bool touched = false;
  while (!r.sim->finished()) {
    r.sim->step();
    const neckdyn::Energies e = r.sim->energies();
    worst_err = std::max(worst_err, std::fabs(e.kinetic + e.internal + e.hourglass + e.sliding - e0) / e0);
    // The bottom face of the upper block and the top face of the lower one: how far each node is
    // past the other block's face (positive = inside), relative to the element size.
    double top_a = -1e300, bottom_b = 1e300;
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 3; ++i) {
        top_a = std::max(top_a, r.x(a.nid(i, j, 3))(2));
        bottom_b = std::min(bottom_b, r.x(1000 + a.nid(i, j, 0))(2));
      }
    worst_in = std::max(worst_in, (top_a - bottom_b) / h);
    touched |= r.sim->contacts()->result(0).contacts > 0;
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(worst_in, 0.01) << "no interpenetration beyond 1 % of the element size";
  EXPECT_LT(worst_err, 0.02);
}

TEST(ContactVerification, ExteriorFacesOfABlockPointOutward) {
  CDeck d;
  const double h = 0.01, E = 1e6, nu = 0.3;
  const Mesh m = block(3, 2, 2, 3 * h, 2 * h, 2 * h, [](int, int, int) { return std::pair{1, false}; });
  d.termination(1e-4);
  d.nodes(m);
  d.section(1, 1);
  d.mat_elastic(1, 1000.0, E, nu);
  d.part(1, 1, 1);
  d.elements(m);
  const neckdyn::Model model = neckdyn::read_deck(d.write("contact_faces"));
  const auto segs = neckdyn::contact_segments(model, {neckdyn::ContactSide::Kind::Part, 0});
  ASSERT_EQ(segs.size(), 2u * (3 * 2 + 2 * 2 + 2 * 3));
  const Vector3d centre(1.5 * h, h, h);
  const double K = E / (3.0 * (1.0 - 2.0 * nu));
  for (const auto& sg : segs) {
    Vector3d c = Vector3d::Zero();
    for (int32_t n : sg.n) c += Vector3d(model.node_x[n][0], model.node_x[n][1], model.node_x[n][2]) / 4.0;
    auto X = [&](int k) { return Vector3d(model.node_x[sg.n[k]][0], model.node_x[sg.n[k]][1], model.node_x[sg.n[k]][2]); };
    const Vector3d normal = (X(2) - X(0)).cross(X(3) - X(1));
    EXPECT_GT(normal.dot(c - centre), 0.0) << "faces point out of the block";
    EXPECT_NEAR(sg.stiffness, K * h, 1e-9 * K * h);
    EXPECT_FALSE(sg.shell);
  }
}

TEST(ContactVerification, InitialPenetrationIgnore0MovesNodesOntoTheSurface) {
  DropSetup s;
  s.lift = 0.1 * s.h;  // the block's bottom layer of nodes starts 1 mm inside the plane
  s.ignore = 0;
  SimRun r(s.deck("contact_ignore0", 0.0, 0.0, 0.0, 0.0, 0.0, 1e-3));
  const auto& notes = r.sim->contacts()->notes();
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find(" 25 initially penetrating slave nodes"), std::string::npos) << notes[0];
  for (int64_t id : s.mesh.nodes_where([](int, int, int k) { return k == 0; }))
    EXPECT_NEAR(r.x(id)(2), s.lift, 1e-12);
}

TEST(ContactVerification, InitialPenetrationIgnore1KeepsItWithoutForce) {
  DropSetup s;
  s.lift = 0.1 * s.h;
  s.ignore = 1;
  SimRun r(s.deck("contact_ignore1", 0.0, 0.0, 0.0, 0.0, 0.0, 2e-3));
  ASSERT_EQ(r.sim->contacts()->notes().size(), 1u);
  EXPECT_NE(r.sim->contacts()->notes()[0].find("kept and tracked (IGNORE = 1)"), std::string::npos);
  while (!r.sim->finished()) r.sim->step();
  // Without the initial penetration subtracted the bottom nodes would be pushed out by 1 mm.
  for (int64_t id : all_ids(s.mesh)) EXPECT_NEAR(r.x(id)(2), s.mesh.X[id - 1][2], 1e-9);
}

// Rows of a CSV file as numbers (header checked against `header`).
std::vector<std::vector<double>> read_csv(const std::string& path, const std::string& header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, header) << path;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(ContactVerification, RcforcAndSleoutOutputs) {
  DropSetup s;
  s.outputs = true;
  SimRun r(s.deck("contact_outputs", 0.01, 0.0, 0.0, 0.0, 0.0, 0.006));
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("neckdyn_contact_out_" + std::to_string(::getpid()))).string();
  {
    neckdyn::RunOutputs out(dir, *r.sim);
    out.sample(*r.sim);
    while (!r.sim->finished()) {
      r.sim->step();
      out.sample(*r.sim);
    }
    out.finish(*r.sim);
  }
  const auto rc = read_csv(dir + "/rcforc.csv",
                           "time,interface,slave_fx,slave_fy,slave_fz,master_fx,master_fy,master_fz,contacts");
  ASSERT_GT(rc.size(), 10u);
  double peak = 0.0;
  for (const auto& row : rc) {
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(row[2 + d], -row[5 + d], 1e-12 * (1.0 + std::fabs(row[2 + d])));
    peak = std::max(peak, row[4]);
    EXPECT_GE(row[4], 0.0);
  }
  EXPECT_GT(peak, 0.0);
  const auto sl = read_csv(dir + "/sleout.csv", "time,interface,slave,master,friction,total");
  const auto gl = read_csv(dir + "/glstat.csv",
                           "time,kinetic,internal,hourglass,damping,external_work,total,energy_error,added_mass,dt,"
                           "sliding,friction");
  ASSERT_EQ(sl.size(), gl.size());
  for (size_t i = 0; i < sl.size(); ++i) EXPECT_NEAR(sl[i][5], gl[i][10], 1e-9 * (1.0 + std::fabs(gl[i][10])));
  fs::remove_all(dir);
}

TEST(ContactVerification, BitwiseIdenticalOnOneAndTwoThreads) {
  DropSetup s;
  s.nx = 11;
  s.nz = 9;  // 1089 solids: the element pass runs on several threads
  s.soft = 1;
  const std::string deck = s.deck("contact_threads", 0.05, 0.02, 0.3, 0.0, 0.0, 1.0);
  std::vector<double> x[2];
  double sliding[2] = {0, 0}, friction[2] = {0, 0};
  for (int t = 0; t < 2; ++t) {
    SimRun r(deck, t + 1);
    for (int c = 0; c < 60; ++c) r.sim->step();
    x[t] = r.sim->x();
    sliding[t] = r.sim->energies().sliding;
    friction[t] = r.sim->energies().friction;
    EXPECT_GT(r.sim->contacts()->result(0).contacts, 0);
  }
  ASSERT_EQ(x[0].size(), x[1].size());
  for (size_t i = 0; i < x[0].size(); ++i) ASSERT_EQ(x[0][i], x[1][i]) << "coordinate " << i;
  EXPECT_EQ(sliding[0], sliding[1]);
  EXPECT_EQ(friction[0], friction[1]);
  EXPECT_GT(friction[0], 0.0);
}

TEST(ContactVerification, FreeRigidPlateHitsBlockMomentumConserved) {
  CDeck d;
  const double h = 0.01, t = 0.002, V = 0.01;
  const Mesh m = block(3, 3, 3, 3 * h, 3 * h, 3 * h, [](int, int, int) { return std::pair{1, false}; });
  d.termination(0.008);
  d.timestep(0.5);
  d.nodes(m);
  d.section(1, 2);
  d.mat_elastic(1, 1000.0, 1e6, 0.3);
  d.part(1, 1, 1);
  d.elements(m);
  // The plate: 4 x 4 shells under the block, touching it, free, moving up at V.
  d.rigid_plane(2, 2, 2, 1.5 * h, 1.5 * h, 2.5 * h, 4, -0.5 * t, t, 3000.0, false);
  d.line("*INITIAL_VELOCITY_RIGID_BODY\n2, 0.0, 0.0, " + num(V));
  d.contact("*CONTACT_AUTOMATIC_NODES_TO_SURFACE", 1, 2, 3, 3, 0.0, 0.0, 0.0);
  d.no_bulk_viscosity();
  SimRun r(d.write("contact_free_plate"));
  ASSERT_EQ(r.sim->rigid_body_count(), 1);
  const double M = r.sim->rigid_body_result(0).mass;
  const double p0 = M * V;
  bool touched = false;
  while (!r.sim->finished()) {
    r.sim->step();
    touched |= r.sim->contacts()->result(0).contacts > 0;
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(r.sim->contacts()->result(0).contacts, 0) << "separated at the end";
  Vector3d p = Vector3d::Zero();
  for (int64_t id : all_ids(m)) p += r.sim->mass()[r.node(id)] * r.v(id);
  const double pz_block = p(2);
  p(2) += M * r.sim->rigid_body_result(0).v[2];
  EXPECT_NEAR(p(2), p0, 1e-10 * p0);
  EXPECT_NEAR(p(0), 0.0, 1e-10 * p0);
  EXPECT_NEAR(p(1), 0.0, 1e-10 * p0);
  EXPECT_GT(pz_block, 0.5 * p0) << "the block took most of the momentum";
}

TEST(ContactVerification, NullShellSkinCarriesTheContact) {
  DropSetup s;
  const double tskin = 0.001, rho_skin = 500.0;
  s.lift = -0.5 * tskin;  // the plane's contact surface touches the skin's (half its thickness below the block)
  // The deck of the drop test, with the block's bottom faces as *MAT_NULL shells (part 3) and the
  // contact's slave side those shells instead of the block.
  std::string deck = s.deck("contact_null_skin_base", 0.01, 0.0, 0.0, 0.0, 0.0, 0.012);
  std::ifstream in(deck);
  std::stringstream text;
  text << in.rdbuf();
  std::string k = text.str();
  const std::string old_contact = "*CONTACT_AUTOMATIC_NODES_TO_SURFACE\n1, 2, 3, 3";
  ASSERT_NE(k.find(old_contact), std::string::npos);
  k.replace(k.find(old_contact), old_contact.size(), "*CONTACT_AUTOMATIC_NODES_TO_SURFACE\n3, 2, 3, 3");
  std::string skin = "*SECTION_SHELL\n3, 2\n" + num(tskin) + "\n*MAT_NULL\n3, " + num(rho_skin) +
                     ", 0.0, 0.0, 0.0, 0.0, 1.0e6, 0.3\n*PART\nskin\n3, 3, 3\n*ELEMENT_SHELL\n";
  int64_t eid = 800000;
  for (int j = 0; j < s.nx; ++j)
    for (int i = 0; i < s.nx; ++i)
      skin += std::to_string(eid++) + ", 3, " + std::to_string(s.mesh.nid(i, j, 0)) + ", " +
              std::to_string(s.mesh.nid(i, j + 1, 0)) + ", " + std::to_string(s.mesh.nid(i + 1, j + 1, 0)) + ", " +
              std::to_string(s.mesh.nid(i + 1, j, 0)) + "\n";
  k.replace(k.rfind("*END"), 4, skin + "*END");
  const std::string path = deck.substr(0, deck.size() - 7) + ".k";  // contact_null_skin.k
  std::ofstream(path) << k;
  SimRun r(path);
  const auto ids = all_ids(s.mesh);
  double mass = 0.0;
  for (int64_t id : ids) mass += r.sim->mass()[r.node(id)];
  const double block_mass = s.rho * std::pow(s.nx * s.h, 2) * s.nz * s.h;
  const double skin_mass = rho_skin * std::pow(s.nx * s.h, 2) * tskin;
  EXPECT_NEAR(mass, block_mass + skin_mass, 1e-9 * mass);
  double worst_pen = 0.0;
  while (!r.sim->finished()) {
    r.sim->step();
    // The skin's contact surface is half its thickness below the block's bottom, the plane's at
    // s.lift = -tskin / 2: a node below z = 0 has penetrated.
    for (int64_t id : ids) worst_pen = std::max(worst_pen, -r.x(id)(2));
  }
  EXPECT_GT(centre_velocity(r, ids)(2), 0.9 * 0.01) << "the block rebounds on its skin";
  EXPECT_LT(worst_pen, 0.01 * s.h);
}

}  // namespace
