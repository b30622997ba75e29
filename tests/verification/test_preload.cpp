// The preload phase (*CONTROL_DYNAMIC_RELAXATION IDRFLG = 1, docs/theory.md "Dynamic relaxation"):
//   a. a hexa cantilever under its own weight: the relaxed tip deflection against Timoshenko beam
//      theory, the equilibrium residual of the relaxed state, and the transient from that state
//      staying at rest under the same load;
//   b. a rigid body hanging on three springs under gravity: the relaxed centre and rotation
//      against the exact (geometrically nonlinear) equilibrium, solved here by Newton's method on
//      the three in-plane equations;
//   c. SIDR: which load curves act in which phase; the deck errors of the keyword; a phase that
//      does not converge stops with SolverError.
// Implicit statics (IDRFLG = 5, docs/theory.md "Implicit statics"):
//   d. the cantilever: beam theory, and the equilibrium of dynamic relaxation within 1e-5;
//   e. an Ogden block (with Prony terms, relaxed in statics) under an end load ramped over
//      pseudo-time with automatic steps: the closed-form stretch within 1e-8; Newton's residual
//      ratios near the solution (quadratic convergence);
//   f. the rigid body on springs: the exact equilibrium;
//   g. a singular tangent names the dof; no convergence within ILIMIT x MAXREF: SolverError, and
//      from the command line exit 3 with the history in preload.csv.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "neckdyn/deck/reader.hpp"
#include "neckdyn/implicit/preload.hpp"
#include "neckdyn/implicit/static_solve.hpp"
#include "reference.hpp"

namespace {

using namespace ver;
using Eigen::Matrix3d;
using Eigen::Vector3d;

struct PDeck : Deck {
  void curve_sidr(int lcid, int sidr, const std::vector<double>& a, const std::vector<double>& o) {
    s << "*DEFINE_CURVE\n" << lcid << ", " << sidr << ", 1.0, 1.0, 0.0, 0.0\n";
    for (size_t q = 0; q < a.size(); ++q) s << num(a[q]) << ", " << num(o[q]) << "\n";
  }
  // *CONTROL_IMPLICIT_SOLUTION card 1 and *CONTROL_IMPLICIT_GENERAL/AUTO.
  void implicit(double dt0, int iauto, int ilimit, int maxref, double dctol, double ectol, double abstol) {
    s << "*CONTROL_IMPLICIT_GENERAL\n0, " << num(dt0) << "\n";
    s << "*CONTROL_IMPLICIT_SOLUTION\n12, " << ilimit << ", " << maxref << ", " << num(dctol) << ", " << num(ectol)
      << ", 0.0, 0.9, " << num(abstol) << "\n";
    s << "*CONTROL_IMPLICIT_AUTO\n" << iauto << ", 11, 5\n";
  }
  void relaxation(int nrcyck, double drtol, double drfctr, double drterm = 0.0, int idrflg = 1) {
    s << "*CONTROL_DYNAMIC_RELAXATION\n"
      << nrcyck << ", " << num(drtol) << ", " << num(drfctr) << ", " << num(drterm) << ", 0.0, 0, 0.0, " << idrflg
      << "\n";
  }
};

// ---------------------------------------------------------------------------------------------
// a. Cantilever L/h = 10 (L = 100 mm, h = 10 mm, width 10 mm), 40 x 1 x 4 ELFORM 2 hexas of
// *MAT_ELASTIC (neo-Hooke, E = 1 MPa, nu = 0: no clamp or anticlastic Poisson effects beside
// beam theory), under g = 0.3 m/s^2 (tip deflection 0.45 % of L: linear). Reference: Timoshenko,
//   delta = q L^4 / (8 E I) + q L^2 / (2 kappa G A),  q = rho g A, kappa = 5/6.
// Mesh: 20 x 1 x 2 gives 0.9635 of it, 40 x 1 x 4 0.9897; second-order extrapolation of the two,
// 0.998: the finer mesh is within 1.1 % of beam theory and its discretisation error explains it.
// The root face is held in x and z, one root node in y (the clamp of beam theory, free to
// contract across). DRFCTR is chosen for critical damping of the first bending mode: the
// velocity factor f per step is a damping c/m = (1 - f)/dt, critical at 2 omega_1.
struct CantileverSetup {
  double nu = 0.0;
  MatRef mat = elastic(1.0e6, nu, 1000.0);
  double L = 0.1, h = 0.01, b = 0.01, g = 0.3;
  int nx = 40, nz = 4;
  Mesh m = block(nx, 1, nz, L, b, h, [](int, int, int) { return std::make_pair(1, false); });
  double E() const { return 2.0 * mat.G0() * (1.0 + nu); }
  double omega1() const {
    const double A = b * h, I = b * h * h * h / 12.0;
    return 1.875104 * 1.875104 * std::sqrt(E() * I / (mat.rho * A * L * L * L * L));
  }
  double timoshenko() const {
    const double A = b * h, I = b * h * h * h / 12.0, G = mat.G0(), kappa = 5.0 / 6.0, q = mat.rho * g * A;
    return q * L * L * L * L / (8 * E() * I) + q * L * L / (2 * kappa * G * A);
  }
  // relax < 0: no *CONTROL_DYNAMIC_RELAXATION card.
  std::string deck(const std::string& name, double drfctr, double endtim, bool implicit = false,
                   const std::string& extra = "") const {
    PDeck d;
    d.nodes(m);
    d.elements(m);
    d.part(1, 1, 1);
    d.section(1, 2);
    d.mat_elastic(1, mat.rho, E(), nu);
    d.termination(endtim);
    d.curve_sidr(1, 2, {0.0, 100.0}, {1.0, 1.0});
    d.body_z(1, g);
    d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
    d.spc_set(1, true, false, true);
    d.spc_node(m.nid(0, 0, 0), false, true, false);
    if (drfctr > 0) d.relaxation(100, 1e-12, drfctr);
    if (implicit) {
      d.relaxation(0, 0.0, 0.0, 0.0, 5);
      d.implicit(0.0, 0, 11, 15, 1e-10, 1e-16, 1e-14);
    }
    d.line(extra);
    return d.write(name);
  }
  double tip(const SimRun& r) const {
    const auto tips = m.nodes_where([&](int i, int, int) { return i == nx; });
    double w = 0;
    for (int64_t id : tips) w -= r.x(id)(2) - m.X[id - 1][2];
    return w / tips.size();
  }
};

TEST(Preload, CantileverDynamicRelaxationMatchesBeamTheory) {
  const CantileverSetup c;
  double dt = 0;
  {
    SimRun probe(c.deck("preload_cantilever_probe", -1.0, 1.0));
    dt = probe.sim->initial_dt();
  }
  const double drfctr = 1.0 - 2.0 * c.omega1() * dt;
  const double T1 = 2 * M_PI / c.omega1();
  SimRun r(c.deck("preload_cantilever", drfctr, 0.5 * T1));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  const neckdyn::PreloadResult res = neckdyn::run_preload(*r.sim, po);
  ASSERT_TRUE(res.ran);
  ASSERT_TRUE(res.converged);
  EXPECT_EQ(r.sim->time(), 0.0);
  EXPECT_EQ(r.sim->cycle(), 0);
  const double d_dr = c.tip(r), d_ref = c.timoshenko();
  // Equilibrium residual of the relaxed state: |m a| over the free dofs against the weight.
  const auto& a = r.sim->a();
  const auto& ms = r.sim->mass();
  double res2 = 0, w2 = 0;
  for (size_t i = 0; i < ms.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      res2 += ms[i] * a[3 * i + d] * ms[i] * a[3 * i + d];
      if (d == 2) w2 += ms[i] * c.g * ms[i] * c.g;
    }
  const double residual = std::sqrt(res2 / w2);
  std::printf("[preload cantilever] DR: %lld cycles (DRFCTR %.6f), tip %.6e, Timoshenko %.6e, ratio %.5f, "
              "residual / weight %.3e\n",
              static_cast<long long>(res.cycles), drfctr, d_dr, d_ref, d_dr / d_ref, residual);
  EXPECT_NEAR(d_dr, d_ref, 0.02 * d_ref);
  EXPECT_LT(residual, 1e-5);
  // The transient from the relaxed state under the same (SIDR = 2) load stays at rest.
  double worst = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    worst = std::max(worst, std::fabs(c.tip(r) - d_dr));
  }
  std::printf("[preload cantilever] transient over T1/2: max |tip - relaxed tip| = %.3e (%.2e of the tip)\n", worst,
              worst / d_dr);
  EXPECT_LT(worst, 1e-4 * d_dr);
}

// ---------------------------------------------------------------------------------------------
// b. A rigid body (m = 2 kg, Iyy = 0.03 kg m^2, centre at the origin) hangs from two vertical
// springs attached at x = -a and x = +b (k1, k2, from fixed points L above) and is held
// sideways by a horizontal spring k3 at its centre (fixed point at x = -c). Everything lies in
// the x-z plane: the equilibrium is a translation (ux, uz) and a rotation theta about y.
struct RigidSprings {
  double m = 2.0, a = 0.2, b = 0.3, L = 0.4, c = 0.3, g = 9.81;
  double k1 = 2000.0, k2 = 3000.0, k3 = 1500.0;
  Matrix3d I = Vector3d(0.02, 0.03, 0.04).asDiagonal();

  // Forces and moment (Fx, Fz, My) on the body at (ux, uz, theta), exact geometry.
  Vector3d residual(const Vector3d& q) const {
    const Matrix3d R = Eigen::AngleAxisd(q[2], Vector3d::UnitY()).toRotationMatrix();
    const Vector3d u(q[0], 0, q[1]);
    const Vector3d r_att[3] = {{-a, 0, 0}, {b, 0, 0}, {0, 0, 0}};
    const Vector3d fixed[3] = {{-a, 0, L}, {b, 0, L}, {-c, 0, 0}};
    const double k[3] = {k1, k2, k3};
    Vector3d F(0, 0, -m * g), M(0, 0, 0);
    for (int s = 0; s < 3; ++s) {
      const Vector3d rr = R * r_att[s], xn = u + rr, d = xn - fixed[s];
      const double l0 = (r_att[s] - fixed[s]).norm();
      const Vector3d f = -k[s] * (d.norm() - l0) * d / d.norm();
      F += f;
      M += rr.cross(f);
    }
    return {F[0], F[2], M[1]};
  }
  Vector3d equilibrium() const {
    Vector3d q = Vector3d::Zero();
    for (int it = 0; it < 50; ++it) {
      const Vector3d r = residual(q);
      Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        Vector3d dq = Vector3d::Zero();
        dq[j] = 1e-7;
        J.col(j) = (residual(q + dq) - residual(q - dq)) / 2e-7;
      }
      q -= J.lu().solve(r);
      if (residual(q).norm() < 1e-12 * m * g) break;
    }
    return q;
  }
  std::string deck(const std::string& name, double drfctr, int nrcyck = 100, double drtol = 1e-16,
                   bool implicit = false, bool springs = true) const {
    PDeck d;
    auto node = [&](int64_t id, double x, double y, double z, int tc) {
      d.line("*NODE");
      d.line(std::to_string(id) + ", " + num(x) + ", " + num(y) + ", " + num(z) + ", " + std::to_string(tc) + ", 0");
    };
    node(1, -a, 0, L, 7);
    node(2, b, 0, L, 7);
    node(3, -c, 0, 0, 7);
    node(4, -a, 0, 0, 0);
    node(5, b, 0, 0, 0);
    node(6, 0, 0, 0, 0);
    d.line("*SECTION_SOLID\n1, 1");
    // Implicit: the dofs out of the plane (y, rotations about x and z) have no stiffness while
    // the springs are unstretched (a singular tangent), so *MAT_RIGID CMO = 1 holds them
    // (CON1 = 2: y; CON2 = 6: z and x). Nothing loads them: the equilibrium is the same.
    d.line(std::string("*MAT_RIGID\n1, 1000.0, 1.0e9, 0.3\n") + (implicit ? "1, 2, 6" : "0, 0, 0"));
    d.line("*PART_INERTIA\nrigid body\n1, 1, 1");
    d.line("0.0, 0.0, 0.0, " + num(m) + ", 0, 0");
    d.line(num(I(0, 0)) + ", 0.0, 0.0, " + num(I(1, 1)) + ", 0.0, " + num(I(2, 2)));
    d.line("0.0, 0.0, 0.0, 0.0, 0.0, 0.0");
    d.line("*CONSTRAINED_EXTRA_NODES_NODE\n1, 4, 0\n1, 5, 0\n1, 6, 0");
    d.line("*SECTION_DISCRETE\n2, 0\n0.0, 0.0");
    const double k[3] = {k1, k2, k3};
    for (int s = 0; s < 3; ++s) {
      d.line("*MAT_SPRING_ELASTIC\n" + std::to_string(2 + s) + ", " + num(k[s]));
      d.part(2 + s, 2, 2 + s);
    }
    if (springs) d.line("*ELEMENT_DISCRETE\n1, 2, 1, 4\n2, 3, 2, 5\n3, 4, 3, 6");
    d.curve_sidr(9, 2, {0.0, 100.0}, {1.0, 1.0});
    d.body_z(9, g);
    if (springs) d.timestep(0.1);
    else d.line("*CONTROL_TIMESTEP\n1.0e-3, 0.1");
    d.termination(0.05);
    if (drfctr > 0) d.relaxation(nrcyck, drtol, drfctr);
    if (implicit) {
      d.relaxation(0, 0.0, 0.0, 0.0, 5);
      d.implicit(0.0, 0, 11, 15, 1e-12, 1e-20, 1e-12);
    }
    return d.write(name);
  }
};

TEST(Preload, RigidBodyOnSpringsClosedFormEquilibrium) {
  const RigidSprings rs;
  const Vector3d q = rs.equilibrium();
  double dt = 0;
  {
    SimRun probe(rs.deck("preload_rigid_probe", -1.0));
    dt = probe.sim->initial_dt();
  }
  // Critical damping of the slowest mode (sideways, omega^2 <= k3 / m at most).
  const double omega_min = std::sqrt(rs.k3 / rs.m);
  const double drfctr = 1.0 - 2.0 * omega_min * dt;
  ASSERT_GT(drfctr, 0.5);
  SimRun r(rs.deck("preload_rigid", drfctr));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  const neckdyn::PreloadResult res = neckdyn::run_preload(*r.sim, po);
  ASSERT_TRUE(res.converged);
  const auto body = r.sim->rigid_body_result(0);
  const double theta = std::atan2(body.R[2], body.R[0]);  // R = R_y(theta): R02 = sin, R00 = cos
  std::printf("[preload rigid on springs] %lld cycles (dt %.3e, DRFCTR %.5f); centre (%.9e, %.9e), reference (%.9e, %.9e); theta %.9e, "
              "reference %.9e\n",
              static_cast<long long>(res.cycles), dt, drfctr, body.x[0], body.x[2], q[0], q[1], theta, q[2]);
  const double scale = std::fabs(q[1]);
  EXPECT_NEAR(body.x[0], q[0], 1e-6 * scale);
  EXPECT_NEAR(body.x[2], q[1], 1e-6 * scale);
  EXPECT_NEAR(theta, q[2], 1e-6 * std::fabs(q[2]));
  EXPECT_NEAR(body.x[1], 0.0, 1e-12);
  EXPECT_GT(std::fabs(q[2]), 1e-3);  // the case does rotate
}

// A phase that cannot converge in the cycles allowed (DRTOL 0 is never reached by a moving
// body) stops with SolverError naming the keyword.
TEST(Preload, NoConvergenceStops) {
  const RigidSprings rs;
  SimRun r(rs.deck("preload_rigid_noconv", 0.9999, 10, 0.0));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  po.max_cycles = 200;
  try {
    neckdyn::run_preload(*r.sim, po);
    FAIL() << "no SolverError";
  } catch (const neckdyn::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("*CONTROL_DYNAMIC_RELAXATION: not converged within 200 cycles"),
              std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// c. SIDR: load curves with SIDR 0 act only in the transient, 1 only in the preload phase, 2 in
// both; a curve that is not a load curve acts in both whatever its SIDR.
TEST(Preload, SidrSelectsThePhaseOfLoadCurves) {
  PDeck d;
  d.line("*NODE\n1, 0.0, 0.0, 0.0, 0, 0\n2, 1.0, 0.0, 0.0, 0, 0");
  d.line("*ELEMENT_MASS\n1, 1, 1.0\n2, 2, 1.0");
  d.curve_sidr(1, 0, {0.0, 1.0}, {2.0, 2.0});
  d.curve_sidr(2, 1, {0.0, 1.0}, {3.0, 3.0});
  d.curve_sidr(3, 2, {0.0, 1.0}, {4.0, 4.0});
  d.curve_sidr(4, 1, {0.0, 1.0}, {5.0, 5.0});  // no load refers to it
  d.line("*LOAD_BODY_X\n1, 1.0\n*LOAD_BODY_Y\n2, 1.0\n*LOAD_BODY_Z\n3, 1.0");
  d.termination(1.0);
  d.line("*CONTROL_TIMESTEP\n1.0e-3, 0.9");
  const neckdyn::Model m = neckdyn::read_deck(d.write("preload_sidr"));
  ASSERT_EQ(m.curves.size(), 4u);
  EXPECT_EQ(m.curves[1].sidr, 1);
  EXPECT_TRUE(neckdyn::preload_requested(m));  // a load curve with SIDR = 1 and no card
  const auto pre = neckdyn::phase_curves(m, true), tr = neckdyn::phase_curves(m, false);
  const double expect_pre[4] = {0.0, 3.0, 4.0, 5.0}, expect_tr[4] = {2.0, 0.0, 4.0, 5.0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(pre[i].eval(0.5), expect_pre[i]) << "curve " << i + 1;
    EXPECT_EQ(tr[i].eval(0.5), expect_tr[i]) << "curve " << i + 1;
  }
}

TEST(Preload, NoCardAndSidrZeroRunsNoPhase) {
  const CantileverSetup c;
  PDeck d;
  d.nodes(c.m);
  d.elements(c.m);
  d.part(1, 1, 1);
  d.section(1, 2);
  d.mat_elastic(1, c.mat.rho, c.E(), 0.3);
  d.termination(1.0);
  d.curve(1, {0.0, 100.0}, {1.0, 1.0});
  d.body_z(1, c.g);
  const neckdyn::Model m = neckdyn::read_deck(d.write("preload_none"));
  EXPECT_FALSE(neckdyn::preload_requested(m));
}

// The keyword's checks: unsupported IDRFLG and IRELAL are named with their field.
void expect_deck_error(const std::string& card, const std::string& field, const std::string& text) {
  PDeck d;
  d.line("*NODE\n1, 0.0, 0.0, 0.0, 0, 0");
  d.line("*ELEMENT_MASS\n1, 1, 1.0");
  d.termination(1.0);
  d.line("*CONTROL_DYNAMIC_RELAXATION\n" + card);
  try {
    neckdyn::read_deck(d.write("preload_bad"));
    FAIL() << "no DeckError for " << card;
  } catch (const neckdyn::DeckError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    const std::string msg = e.diagnostics()[0].format();
    EXPECT_NE(msg.find("*CONTROL_DYNAMIC_RELAXATION"), std::string::npos) << msg;
    EXPECT_NE(msg.find(field), std::string::npos) << msg;
    EXPECT_NE(msg.find(text), std::string::npos) << msg;
  }
}

TEST(Preload, KeywordErrors) {
  expect_deck_error("250, 0.001, 0.995, 0.0, 0.0, 0, 0.04, 2", "IDRFLG", "IDRFLG 2 is not supported");
  expect_deck_error("250, 0.001, 0.995, 0.0, 0.0, 1, 0.04, 1", "IRELAL", "automatic control");
  expect_deck_error("250, 0.001, 1.5, 0.0, 0.0, 0, 0.04, 1", "DRFCTR", "");
  expect_deck_error("250, 0.001, 0.995, 0.0, 0.0, 0, 0.04, 1\n3", "DRPSET", "part set");
}

// ---------------------------------------------------------------------------------------------
// d. The cantilever of a. by implicit statics (one load step: the load is constant, SIDR = 2),
// against beam theory and against the dynamic-relaxation equilibrium (DRTOL 1e-12).
TEST(Preload, CantileverImplicitMatchesBeamTheoryAndDynamicRelaxation) {
  const CantileverSetup c;
  double dt = 0;
  {
    SimRun probe(c.deck("preload_cantilever_probe2", -1.0, 1.0));
    dt = probe.sim->initial_dt();
  }
  neckdyn::PreloadOptions po;
  po.quiet = true;
  SimRun dr(c.deck("preload_cantilever_dr", 1.0 - 2.0 * c.omega1() * dt, 1.0));
  ASSERT_TRUE(neckdyn::run_preload(*dr.sim, po).converged);
  const double d_dr = c.tip(dr);
  SimRun im(c.deck("preload_cantilever_implicit", -1.0, 1.0, true));
  const neckdyn::PreloadResult res = neckdyn::run_preload(*im.sim, po);
  ASSERT_TRUE(res.converged);
  const double d_im = c.tip(im), d_ref = c.timoshenko();
  // the largest difference of any node between the two equilibria, relative to the tip deflection
  double worst = 0;
  for (int64_t id = 1; id <= static_cast<int64_t>(c.m.X.size()); ++id) worst = std::max(worst, (im.x(id) - dr.x(id)).norm());
  std::printf("[preload cantilever] implicit: %d Newton iterations, tip %.9e; DR tip %.9e; Timoshenko %.6e (ratio "
              "%.5f); max node difference implicit - DR %.3e of the tip\n",
              res.iterations, d_im, d_dr, d_ref, d_im / d_ref, worst / d_im);
  EXPECT_NEAR(d_im, d_ref, 0.02 * d_ref);
  EXPECT_LT(worst, 1e-5 * d_im);
  EXPECT_EQ(im.sim->time(), 0.0);
}

// The run folder of a preloaded run: the transient's first output (t = 0) is the equilibrium
// (nodout.csv of the tip node against the in-process solve), preload.csv holds the iterations.
TEST(Preload, RunFolderStartsFromTheEquilibrium) {
  const CantileverSetup c;
  const int64_t tip = c.m.nid(c.nx, 0, c.nz);
  const std::string extra = "*DATABASE_NODOUT\n1.0e-4\n*DATABASE_HISTORY_NODE\n" + std::to_string(tip);
  const std::string deck = c.deck("preload_run_folder", -1.0, 2.0e-4, true, extra);
  SimRun im(deck);
  neckdyn::PreloadOptions po;
  po.quiet = true;
  ASSERT_TRUE(neckdyn::run_preload(*im.sim, po).converged);
  const double dz = im.x(tip)(2) - c.m.X[tip - 1][2];
  const std::string dir = deck + ".out";
  const std::string cmd = std::string(NECKDYN_CLI) + " run " + deck + " -o " + dir + " --quiet > " + deck + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream nod(dir + "/nodout.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(nod, header) && std::getline(nod, row));
  std::vector<double> v;
  std::stringstream ss(row);
  for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
  ASSERT_GE(v.size(), 8u);
  EXPECT_EQ(v[0], 0.0);  // time
  EXPECT_EQ(static_cast<int64_t>(v[1]), tip);
  std::printf("[preload run folder] nodout dz at t = 0: %.9e, in-process equilibrium %.9e\n", v[7], dz);
  EXPECT_NEAR(v[7], dz, 1e-6 * std::fabs(dz));
  std::ifstream csv(dir + "/preload.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) rows += line.rfind("implicit,", 0) == 0;
  EXPECT_GE(rows, 2);
}

// ---------------------------------------------------------------------------------------------
// e. One ELFORM 2 hexa (10 mm cube) of the muscle Ogden law (PR 0.45) with a Prony term, held
// on its three symmetry faces; four point masses of 1 kg on the far face carry the end load as a
// body load in x ramped 0 -> 1 over pseudo-time 0 -> 1 (SIDR = 1). The block's own density is
// 1e-9 of the muscle's, so its own weight is 1e-15 of the end load. Homogeneous uniaxial
// tension: the stretch lambda solves P(lambda) A0 = F with the lateral stress zero (reference.hpp,
// independent of src/materials); the relaxed Prony term adds nothing.
struct OgdenBlock {
  MatRef mat = muscle(0.45);
  double L = 0.01, lambda = 1.5;
  Mesh m = block(1, 1, 1, 0.01, 0.01, 0.01, [](int, int, int) { return std::make_pair(1, false); });
  double force() const { return nominal_compressible(mat, lambda) * L * L; }
  std::string deck(const std::string& name, double dt0, int iauto, int ilimit, int maxref, bool imflag = false) const {
    MatRef light = mat;
    light.rho = 1e-9 * mat.rho;
    light.G = {5.0e4};
    light.beta = {10.0};
    PDeck d;
    d.nodes(m);
    d.elements(m);
    d.part(1, 1, 1);
    d.section(1, 2);
    d.ogden(1, light);
    d.termination(imflag ? 1.0 : 1.0e-3);
    int64_t eid = 100;
    for (int64_t id : m.nodes_where([](int i, int, int) { return i == 1; }))
      d.line("*ELEMENT_MASS\n" + std::to_string(eid++) + ", " + std::to_string(id) + ", 1.0");
    d.curve_sidr(1, imflag ? 0 : 1, {0.0, 1.0}, {0.0, 1.0});
    d.line("*LOAD_BODY_X\n1, " + num(-force() / 4.0));  // force -m a on each mass: +F/4 along x
    d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
    d.spc_set(1, true, false, false);
    d.node_set(2, m.nodes_where([](int, int j, int) { return j == 0; }));
    d.spc_set(2, false, true, false);
    d.node_set(3, m.nodes_where([](int, int, int k) { return k == 0; }));
    d.spc_set(3, false, false, true);
    if (!imflag) d.relaxation(0, 0.0, 0.0, 0.0, 5);
    d.implicit(dt0, iauto, ilimit, maxref, 1e-12, 1e-24, 1e-11);
    if (imflag) d.line("*CONTROL_IMPLICIT_GENERAL\n1, " + num(dt0));  // replaces the card above
    return d.write(name);
  }
};

TEST(Preload, OgdenBlockEndLoadClosedFormStretch) {
  const OgdenBlock b;
  SimRun r(b.deck("preload_ogden", 0.25, 1, 11, 15));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  const neckdyn::PreloadResult res = neckdyn::run_preload(*r.sim, po);
  ASSERT_TRUE(res.converged);
  const double lx = r.x(b.m.nid(1, 1, 1))(0) / b.L, ly = r.x(b.m.nid(1, 1, 1))(1) / b.L;
  const double q = lateral_stretch(b.mat, b.lambda);
  std::printf("[preload ogden block] %d Newton iterations; stretch %.12f (closed form %.12f), lateral %.12f (%.12f)\n",
              res.iterations, lx, b.lambda, ly, q);
  EXPECT_NEAR(lx, b.lambda, 1e-8);
  EXPECT_NEAR(ly, q, 1e-8);
}

// IMFLAG = 1: the whole analysis is the static solve to ENDTIM (the load curve of the transient,
// SIDR = 0, ramped over 0..ENDTIM = 1); the Simulation ends there, at ENDTIM, at rest.
TEST(Preload, ImflagOneIsAStaticAnalysisToEndtim) {
  const OgdenBlock b;
  SimRun r(b.deck("preload_ogden_imflag", 0.25, 1, 11, 15, true));
  ASSERT_EQ(r.model.implicit.imflag, 1);
  neckdyn::PreloadOptions po;
  po.quiet = true;
  const neckdyn::PreloadResult res = neckdyn::run_preload(*r.sim, po);
  ASSERT_TRUE(res.converged);
  EXPECT_EQ(r.sim->time(), 1.0);
  EXPECT_TRUE(r.sim->finished());
  EXPECT_NEAR(r.x(b.m.nid(1, 1, 1))(0) / b.L, b.lambda, 1e-8);
}

// Newton near the solution: one load step to the full load, the residual after each iteration.
// Quadratic convergence: log(r_k+1 / r_0) / log(r_k / r_0) close to 2 while the residual is
// above the rounding floor of the force pass (1e-10 of r_0).
TEST(Preload, NewtonConvergesQuadratically) {
  const OgdenBlock b;
  SimRun r(b.deck("preload_ogden_quadratic", 1.0, 0, 30, 1));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  neckdyn::StaticSolveOptions so;
  so.quiet = true;
  r.sim->set_curves(neckdyn::phase_curves(r.model, true));
  const neckdyn::StaticSolveResult res = neckdyn::solve_static(*r.sim, r.model.implicit, so);
  ASSERT_GE(res.history.size(), 4u);
  std::printf("[preload newton] residual ratios |r_k| / |r_0|:");
  for (const auto& it : res.history) std::printf(" %.3e", it.residual_ratio);
  std::printf("\n");
  int quadratic = 0;
  for (size_t k = 1; k + 1 < res.history.size(); ++k) {
    const double a = res.history[k].residual_ratio, c = res.history[k + 1].residual_ratio;
    if (a > 1e-2 || c < 1e-10) continue;  // not yet near the solution, or at the floor
    const double order = std::log(c) / std::log(a);
    std::printf("[preload newton] iteration %zu -> %zu: %.3e -> %.3e, order %.2f\n", k, k + 1, a, c, order);
    EXPECT_GT(order, 1.8);
    ++quadratic;
  }
  EXPECT_GE(quadratic, 1);
  EXPECT_LT(res.history.back().residual_ratio, 1e-10);
}

// f. The rigid body of b. by implicit statics (its out-of-plane dofs held, see deck()).
TEST(Preload, RigidBodyOnSpringsImplicit) {
  const RigidSprings rs;
  const Vector3d q = rs.equilibrium();
  SimRun r(rs.deck("preload_rigid_implicit", -1.0, 100, 0.0, true));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  const neckdyn::PreloadResult res = neckdyn::run_preload(*r.sim, po);
  ASSERT_TRUE(res.converged);
  const auto body = r.sim->rigid_body_result(0);
  const double theta = std::atan2(body.R[2], body.R[0]);
  std::printf("[preload rigid implicit] %d Newton iterations; centre (%.12e, %.12e) vs (%.12e, %.12e); theta %.12e vs "
              "%.12e\n",
              res.iterations, body.x[0], body.x[2], q[0], q[1], theta, q[2]);
  EXPECT_NEAR(body.x[0], q[0], 1e-8 * std::fabs(q[1]));
  EXPECT_NEAR(body.x[2], q[1], 1e-8 * std::fabs(q[1]));
  EXPECT_NEAR(theta, q[2], 1e-8 * std::fabs(q[2]));
}

// The coloured forward-difference tangent against plain central differences, every entry (also
// outside the assumed structure), at the undeformed start: the Ogden block (nodes only) and the
// rigid body on springs with a deformable node hung from it by two more springs (the body rows
// of a node column are filled by symmetry). Both errors are of the order of the difference step
// (1e-8): the colouring loses nothing.
TEST(Preload, ColouredTangentMatchesCentralDifferences) {
  {
    const OgdenBlock b;
    SimRun r(b.deck("preload_tangent_block", 1.0, 0, 11, 15));
    const double worst = neckdyn::tangent_check(*r.sim, r.model.implicit, 0.0);
    std::printf("[preload tangent] Ogden block: max |K - K_central| / max |K| = %.3e\n", worst);
    EXPECT_LT(worst, 1e-6);
  }
  const RigidSprings rs;
  std::string text = rs.deck("preload_tangent_body", -1.0, 100, 0.0, true);
  {
    std::ifstream in(text);
    std::string deck((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string more =
        "*NODE\n7, 0.0, 0.0, -0.3, 0, 0\n8, 0.1, 0.05, -0.6, 7, 7\n*ELEMENT_MASS\n70, 7, 0.5\n"
        "*ELEMENT_DISCRETE\n4, 2, 6, 7\n5, 3, 7, 8\n*END\n";
    deck.replace(deck.rfind("*END"), 5, more);
    std::ofstream(text) << deck;
  }
  SimRun r(text);
  const double worst = neckdyn::tangent_check(*r.sim, r.model.implicit, 1.0);
  std::printf("[preload tangent] rigid body + node on springs: max |K - K_central| / max |K| = %.3e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

// g. A singular tangent names what nothing holds: a rigid body without its springs, a node with
// mass and no element.
TEST(Preload, SingularTangentNamesTheDof) {
  const RigidSprings rs;
  {
    SimRun r(rs.deck("preload_singular_body", -1.0, 100, 0.0, true, false));
    neckdyn::PreloadOptions po;
    po.quiet = true;
    try {
      neckdyn::run_preload(*r.sim, po);
      FAIL() << "no SolverError";
    } catch (const neckdyn::SolverError& e) {
      EXPECT_NE(std::string(e.what()).find("singular: rigid body 1 (rigid body) translation x has no stiffness"),
                std::string::npos)
          << e.what();
    }
  }
  const CantileverSetup c;
  SimRun r(c.deck("preload_singular_node", -1.0, 1.0, true, "*NODE\n9999, 1.0, 1.0, 1.0, 0, 0\n*ELEMENT_MASS\n9999, 9999, 1.0"));
  neckdyn::PreloadOptions po;
  po.quiet = true;
  try {
    neckdyn::run_preload(*r.sim, po);
    FAIL() << "no SolverError";
  } catch (const neckdyn::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("singular: node 9999 x has no stiffness"), std::string::npos) << e.what();
  }
}

// No convergence within ILIMIT x MAXREF = 2 (one step to the full load needs more): from the
// command line, exit 3, the iterations printed and in preload.csv, run.json says error.
TEST(Preload, NoConvergenceExit3WithHistory) {
  const OgdenBlock b;
  const std::string deck = b.deck("preload_ogden_noconv", 1.0, 0, 2, 1);
  const std::string dir = deck + ".out", log = deck + ".log";
  const std::string cmd = std::string(NECKDYN_CLI) + " run " + deck + " -o " + dir + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::ifstream lf(log);
  const std::string text((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("not converged within ILIMIT x MAXREF = 2 iterations"), std::string::npos) << text;
  EXPECT_NE(text.find("preload: step   1"), std::string::npos) << text;
  std::ifstream csv(dir + "/preload.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) rows += line.rfind("implicit,", 0) == 0;
  EXPECT_EQ(rows, 3);  // iterations 0, 1, 2
  std::ifstream rj(dir + "/run.json");
  const std::string run((std::istreambuf_iterator<char>(rj)), std::istreambuf_iterator<char>());
  EXPECT_NE(run.find("\"status\": \"error\""), std::string::npos) << run;
}

}  // namespace
