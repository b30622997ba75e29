// Discrete elements and rigid bodies, whole runs through read_deck + Simulation,
// each against a closed form or a hand calculation written here.
//
//   a. spring-mass oscillator: T = 2 pi sqrt(m/k). Central difference: sin(w~ dt/2) = w dt/2,
//      so the period is short by about (w dt)^2/24 (4e-4 at w dt = 0.1, TSSFAC 0.05).
//   b. damped free vibration: T_d = 2 pi / (w_n sqrt(1 - z^2)), peak ratio exp(-z w_n T_d).
//      The damper sees the velocity of t^(n+1/2) at t^(n+1): c v(t - dt/2) ~ c v + (c dt/2) w^2 x,
//      a stiffness gain of z w dt, so T_d is short by about z w dt/2 + (w dt)^2/24 (2.8e-3 here).
//   c. tension-only *MAT_SPRING_NONLINEAR_ELASTIC: F = 0 in compression, k dl in tension.
//   d. Hill muscle: isometric F = FMAX f_TL(L); constant rate F = FMAX f_TV(v / VMAX);
//      activation F(t) = FMAX a(t).
//   e. free rigid body near its intermediate axis: L = I w conserved, R orthonormal.
//   f. rigid pendulum on a stiff elastic pivot: T = 2 pi sqrt(I_pivot / (m g d)).
//   g. prescribed rigid motion (x, z, rotation y) with VAD 2, 0, 1.
//   h. energy balance of a rigid body on springs under gravity.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "neckdyn/output/writers.hpp"
#include "reference.hpp"

namespace {

using namespace ver;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// Comma-format card writers for the keywords of this file.
struct DDeck : Deck {
  bool has_node = false;
  void node(int64_t id, double x, double y, double z, int tc = 0) {
    has_node = true;
    line("*NODE");
    line(std::to_string(id) + ", " + num(x) + ", " + num(y) + ", " + num(z) + ", " + std::to_string(tc) + ", 0");
  }
  void section_discrete(int secid) { line("*SECTION_DISCRETE\n" + std::to_string(secid) + ", 0\n0.0, 0.0"); }
  void discrete(int64_t eid, int pid, int64_t n1, int64_t n2) {
    line("*ELEMENT_DISCRETE\n" + std::to_string(eid) + ", " + std::to_string(pid) + ", " + std::to_string(n1) +
         ", " + std::to_string(n2));
  }
  void mass(int64_t eid, int64_t nid, double m) {
    line("*ELEMENT_MASS\n" + std::to_string(eid) + ", " + std::to_string(nid) + ", " + num(m));
  }
  void spring(int mid, double k) { line("*MAT_SPRING_ELASTIC\n" + std::to_string(mid) + ", " + num(k)); }
  void damper(int mid, double c) { line("*MAT_DAMPER_VISCOUS\n" + std::to_string(mid) + ", " + num(c)); }
  void timestep2(double dtinit, double tssfac) { line("*CONTROL_TIMESTEP\n" + num(dtinit) + ", " + num(tssfac)); }
  // A rigid part with given mass properties (tensor components about the centre).
  void rigid_inertia(int pid, int secid, int mid, const Vector3d& c, double m, const Matrix3d& I) {
    if (!has_node) node(99, 10.0, 10.0, 10.0, 7);  // a deck needs a node; this one is idle
    line("*SECTION_SOLID\n" + std::to_string(secid) + ", 1");
    line("*MAT_RIGID\n" + std::to_string(mid) + ", 1000.0, 1.0e9, 0.3\n0, 0, 0");
    line("*PART_INERTIA\nrigid body");
    line(std::to_string(pid) + ", " + std::to_string(secid) + ", " + std::to_string(mid));
    line(num(c[0]) + ", " + num(c[1]) + ", " + num(c[2]) + ", " + num(m) + ", 0, 0");
    line(num(I(0, 0)) + ", " + num(I(0, 1)) + ", " + num(I(0, 2)) + ", " + num(I(1, 1)) + ", " + num(I(1, 2)) +
         ", " + num(I(2, 2)));
    line("0.0, 0.0, 0.0, 0.0, 0.0, 0.0");
  }
  void rigid_velocity(int pid, const Vector3d& v, const Vector3d& w) {
    line("*INITIAL_VELOCITY_RIGID_BODY\n" + std::to_string(pid) + ", " + num(v[0]) + ", " + num(v[1]) + ", " +
         num(v[2]) + ", " + num(w[0]) + ", " + num(w[1]) + ", " + num(w[2]));
  }
  void extra_node(int pid, int64_t nid) {
    line("*CONSTRAINED_EXTRA_NODES_NODE\n" + std::to_string(pid) + ", " + std::to_string(nid) + ", 0");
  }
  void rigid_motion(int pid, int dof, int vad, int lcid, double sf) {
    line("*BOUNDARY_PRESCRIBED_MOTION_RIGID\n" + std::to_string(pid) + ", " + std::to_string(dof) + ", " +
         std::to_string(vad) + ", " + std::to_string(lcid) + ", " + num(sf));
  }
};

// Piecewise-linear function (as *DEFINE_CURVE, constant beyond the ends) with its first and
// second integrals from 0, evaluated segment by segment in closed form.
struct PL {
  std::vector<double> t, y;
  double at(double s) const {
    if (s <= t.front()) return y.front();
    if (s >= t.back()) return y.back();
    size_t q = 1;
    while (t[q] < s) ++q;
    return y[q - 1] + (y[q] - y[q - 1]) * (s - t[q - 1]) / (t[q] - t[q - 1]);
  }
  // {int_0^s f, int_0^s int_0^u f}; t.front() must be 0.
  std::pair<double, double> integrals(double s) const {
    double I1 = 0, I2 = 0, u = 0;
    for (size_t q = 0; q + 1 <= t.size() && u < s; ++q) {
      const bool last = q + 1 == t.size();
      const double a0 = y[q];
      const double slope = last ? 0.0 : (y[q + 1] - y[q]) / (t[q + 1] - t[q]);
      const double tau = last ? s - u : std::min(s, t[q + 1]) - u;
      I2 += I1 * tau + a0 * tau * tau / 2 + slope * tau * tau * tau / 6;
      I1 += a0 * tau + slope * tau * tau / 2;
      u += tau;
    }
    return {I1, I2};
  }
};

void add_curve(DDeck& d, int lcid, const PL& c) { d.curve(lcid, c.t, c.y); }

// Upward zero crossings of y(t) (linear interpolation), skipping t = 0.
std::vector<double> up_crossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> c;
  for (size_t i = 1; i < y.size(); ++i)
    if (y[i - 1] < 0.0 && y[i] >= 0.0) c.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
  return c;
}

Matrix3d R_of(const neckdyn::Simulation::RigidBodyResult& r) {
  Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = r.R[3 * i + j];
  return R;
}

// ------------------------------------------------------------------------------------------
// a. Spring-mass oscillator
TEST(DiscreteRigid, SpringMassPeriodAndEnergy) {
  const double k = 1000.0, m = 1.0, L = 1.0, v0 = 1.0;
  const double w = std::sqrt(k / m), T = 2 * kPi / w;
  DDeck d;
  d.node(1, 0, 0, 0, 7);
  d.node(2, L, 0, 0, 5);
  d.section_discrete(1);
  d.spring(1, k);
  d.part(1, 1, 1);
  d.discrete(1, 1, 1, 2);
  d.mass(1, 2, m);
  d.initial_velocity_node(2, v0, 0, 0);
  d.timestep(0.05);
  d.termination(5.2 * T);
  SimRun r(d.write("spring_mass"));
  std::vector<double> ts, us;
  double worst_energy = 0, worst_sim = 0;
  const double E0 = 0.5 * m * v0 * v0;
  while (!r.sim->finished()) {
    r.sim->step();
    const double u = r.x(2)(0) - L;
    ts.push_back(r.sim->time());
    us.push_back(u);
    const double ve = r.v(2)(0);
    worst_energy = std::max(worst_energy, std::fabs(0.5 * m * ve * ve + 0.5 * k * u * u - E0) / E0);
    worst_sim = std::max(worst_sim, std::fabs(r.sim->energies().energy_error));
  }
  const auto c = up_crossings(ts, us);
  ASSERT_GE(c.size(), 4u);
  const double Tm = (c.back() - c.front()) / (c.size() - 1);
  const double wdt = w * r.sim->dt();
  std::printf("spring-mass: T = %.8g (closed form %.8g, rel %.3e; (w dt)^2/24 = %.3e), energy error own %.3e sim %.3e\n",
              Tm, T, Tm / T - 1, wdt * wdt / 24, worst_energy, worst_sim);
  EXPECT_NEAR(Tm / T, 1.0, 0.005);
  EXPECT_LT(worst_energy, 0.01);
  EXPECT_LT(worst_sim, 0.01);
}

// b. Damped free vibration
TEST(DiscreteRigid, DampedFreeVibration) {
  const double k = 1000.0, m = 1.0, L = 1.0, v0 = 1.0, zeta = 0.05;
  const double wn = std::sqrt(k / m), c = 2 * zeta * std::sqrt(k * m);
  const double Td = 2 * kPi / (wn * std::sqrt(1 - zeta * zeta));
  const double ratio = std::exp(-zeta * wn * Td);
  DDeck d;
  d.node(1, 0, 0, 0, 7);
  d.node(2, L, 0, 0, 5);
  d.section_discrete(1);
  d.spring(1, k);
  d.damper(2, c);
  d.part(1, 1, 1);
  d.part(2, 1, 2);
  d.discrete(1, 1, 1, 2);
  d.discrete(2, 2, 1, 2);
  d.mass(1, 2, m);
  d.initial_velocity_node(2, v0, 0, 0);
  d.timestep(0.05);
  d.termination(4.5 * Td);
  SimRun r(d.write("damped"));
  std::vector<double> ts, us;
  while (!r.sim->finished()) {
    r.sim->step();
    ts.push_back(r.sim->time());
    us.push_back(r.x(2)(0) - L);
  }
  // Peaks by a parabola through three samples (the step is constant here).
  std::vector<double> pt, pv;
  for (size_t i = 1; i + 1 < us.size(); ++i)
    if (us[i] > us[i - 1] && us[i] >= us[i + 1]) {
      const double a = us[i - 1], b = us[i], e = us[i + 1];
      const double delta = 0.5 * (a - e) / (a - 2 * b + e);
      pt.push_back(ts[i] + delta * (ts[i + 1] - ts[i]));
      pv.push_back(b - 0.25 * (a - e) * delta);
    }
  ASSERT_GE(pv.size(), 3u);
  const double Tm = (pt.back() - pt.front()) / (pt.size() - 1);
  const double rm = std::pow(pv.back() / pv.front(), 1.0 / (pv.size() - 1));
  std::printf("damped: T_d = %.8g (closed form %.8g, rel %.3e), peak ratio %.8g (closed form %.8g, rel %.3e)\n", Tm,
              Td, Tm / Td - 1, rm, ratio, rm / ratio - 1);
  EXPECT_NEAR(Tm / Td, 1.0, 0.01);
  EXPECT_NEAR(rm / ratio, 1.0, 0.01);
}

// c. Tension-only spring
TEST(DiscreteRigid, TensionOnlySpring) {
  const double k = 500.0, L = 0.3;
  // Displacement of node 2: compress to -0.05, back through 0, stretch to +0.04.
  const PL disp{{0.0, 0.1, 0.3, 0.4}, {0.0, -0.05, 0.04, 0.04}};
  DDeck d;
  d.node(1, 0, 0, 0, 7);
  d.node(2, L, 0, 0, 5);
  d.section_discrete(1);
  d.line("*MAT_SPRING_NONLINEAR_ELASTIC\n1, 7, 0");
  d.curve(7, {-1.0, 0.0, 1.0}, {0.0, 0.0, k});
  d.part(1, 1, 1);
  d.discrete(1, 1, 1, 2);
  add_curve(d, 8, disp);
  d.motion_node(2, 1, 2, 8, 1.0);
  d.timestep2(1e-3, 0.9);
  d.termination(0.4);
  SimRun r(d.write("tension_only"));
  int n_comp = 0, n_tens = 0;
  double worst_comp = 0, worst_tens = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    const double dl = disp.at(r.sim->time());
    const double F = r.sim->discrete_result(0).force;
    if (dl < -1e-9) {
      ++n_comp;
      worst_comp = std::max(worst_comp, std::fabs(F));
    } else if (dl > 1e-6) {
      ++n_tens;
      worst_tens = std::max(worst_tens, std::fabs(F / (k * dl) - 1));
    }
  }
  std::printf("tension-only: %d compression cycles max |F| = %g, %d tension cycles max rel err %.3e\n", n_comp,
              worst_comp, n_tens, worst_tens);
  EXPECT_GT(n_comp, 100);
  EXPECT_GT(n_tens, 100);
  EXPECT_EQ(worst_comp, 0.0);
  EXPECT_LT(worst_tens, 1e-9);
}

// d. Hill muscle, isometric at 0.6 ... 1.6 L0
TEST(DiscreteRigid, MuscleIsometric) {
  const double L0 = 0.1, FMAX = 250.0;
  // f_TL table, and the stretches: nodes and midpoints with hand-interpolated values.
  const std::vector<double> tlx = {0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7};
  const std::vector<double> tly = {0.0, 0.18, 0.4, 0.65, 0.88, 1.0, 0.95, 0.8, 0.6, 0.4, 0.22, 0.1, 0.0};
  const std::vector<std::pair<double, double>> cases = {
      {0.6, 0.18}, {0.65, 0.29}, {0.7, 0.4},  {0.75, 0.525}, {0.8, 0.65}, {0.85, 0.765}, {0.9, 0.88},
      {0.95, 0.94}, {1.0, 1.0},  {1.05, 0.975}, {1.1, 0.95}, {1.15, 0.875}, {1.2, 0.8},  {1.25, 0.7},
      {1.3, 0.6},  {1.35, 0.5},  {1.4, 0.4},  {1.45, 0.31},  {1.5, 0.22}, {1.55, 0.16},  {1.6, 0.1}};
  DDeck d;
  d.section_discrete(1);
  // MID L0 VMAX SV A FMAX TL TV / FPE LMAX KSH (FPE > 0: no passive force).
  d.line("*MAT_SPRING_MUSCLE\n1, " + num(L0) + ", 0.0, 1.0, 1.0, " + num(FMAX) + ", -3, 1.0\n1.0, 0.0, 0.0");
  d.curve(3, tlx, tly);
  d.curve(4, {0.0, 0.1, 1.0}, {0.0, 1.0, 1.0});  // ramp, then hold
  d.part(1, 1, 1);
  for (size_t i = 0; i < cases.size(); ++i) {
    const int64_t a = 10 * (i + 1), b = a + 1;
    d.node(a, 0, 0.5 * i, 0, 7);
    d.node(b, L0, 0.5 * i, 0, 5);
    d.discrete(i + 1, 1, a, b);
    d.motion_node(b, 1, 2, 4, (cases[i].first - 1.0) * L0);
  }
  d.timestep2(1e-3, 0.9);
  d.termination(0.2);
  SimRun r(d.write("muscle_isometric"));
  while (!r.sim->finished()) r.sim->step();
  double worst = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto res = r.sim->discrete_result(static_cast<int32_t>(i));
    const double ref = FMAX * cases[i].second;
    worst = std::max(worst, std::fabs(res.force / ref - 1));
    EXPECT_NEAR(res.length / L0, cases[i].first, 1e-12);
    EXPECT_NEAR(res.force / ref, 1.0, 1e-3) << "L = " << cases[i].first;
  }
  std::printf("muscle isometric: 21 stretches 0.6..1.6, max rel error %.3e\n", worst);
}

// d. Hill muscle at constant lengthening / shortening rate: F = FMAX f_TV(v / VMAX).
TEST(DiscreteRigid, MuscleForceVelocity) {
  const double L0 = 0.2, VMAX = 0.5, FMAX = 100.0;
  // f_TV(V): V = -1 -> 0, -0.5 -> 0.25, 0 -> 1, 0.5 -> 1.4, 1 -> 1.6; hand-interpolated cases.
  const std::vector<std::pair<double, double>> cases = {{-0.8, 0.1},  {-0.5, 0.25}, {-0.25, 0.625},
                                                        {0.25, 1.2},  {0.5, 1.4},   {0.8, 1.52}};
  DDeck d;
  d.section_discrete(1);
  d.line("*MAT_SPRING_MUSCLE\n1, " + num(L0) + ", " + num(VMAX) + ", 1.0, 1.0, " + num(FMAX) +
         ", 1.0, -3\n1.0, 0.0, 0.0");
  d.curve(3, {-1.0, -0.5, 0.0, 0.5, 1.0}, {0.0, 0.25, 1.0, 1.4, 1.6});
  d.curve(4, {0.0, 1.0}, {1.0, 1.0});  // constant velocity
  d.part(1, 1, 1);
  for (size_t i = 0; i < cases.size(); ++i) {
    const int64_t a = 10 * (i + 1), b = a + 1;
    d.node(a, 0, 0.5 * i, 0, 7);
    d.node(b, L0, 0.5 * i, 0, 5);
    d.discrete(i + 1, 1, a, b);
    d.motion_node(b, 1, 0, 4, cases[i].first * VMAX);
  }
  d.timestep2(1e-3, 0.9);
  d.termination(0.1);
  SimRun r(d.write("muscle_velocity"));
  double worst = 0;
  int n = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    ++n;
    for (size_t i = 0; i < cases.size(); ++i) {
      const auto res = r.sim->discrete_result(static_cast<int32_t>(i));
      const double ref = FMAX * cases[i].second;
      worst = std::max(worst, std::fabs(res.force / ref - 1));
      ASSERT_NEAR(res.velocity, cases[i].first * VMAX, 1e-9);
      ASSERT_NEAR(res.length, L0 + cases[i].first * VMAX * r.sim->time(), 1e-9);
    }
  }
  std::printf("muscle force-velocity: %d cycles x 6 rates, max rel error %.3e\n", n, worst);
  EXPECT_LT(worst, 1e-3);
}

// d. Activation curve a(t) at fixed length L0: F(t) = FMAX a(t).
TEST(DiscreteRigid, MuscleActivationInTime) {
  const double L0 = 0.15, FMAX = 80.0;
  const PL act{{0.0, 0.1, 0.2, 0.3}, {0.0, 1.0, 0.5, 0.5}};
  DDeck d;
  d.node(1, 0, 0, 0, 7);
  d.node(2, L0, 0, 0, 7);
  d.section_discrete(1);
  d.line("*MAT_SPRING_MUSCLE\n1, " + num(L0) + ", 0.0, 1.0, -5, " + num(FMAX) + ", 1.0, 1.0\n1.0, 0.0, 0.0");
  add_curve(d, 5, act);
  d.part(1, 1, 1);
  d.discrete(1, 1, 1, 2);
  d.timestep2(1e-3, 0.9);
  d.termination(0.3);
  SimRun r(d.write("muscle_activation"));
  double worst = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    const auto res = r.sim->discrete_result(0);
    const double a = act.at(r.sim->time());
    worst = std::max(worst, std::fabs(res.force - FMAX * a) / FMAX);
    EXPECT_NEAR(res.activation, a, 1e-12);
  }
  std::printf("muscle activation: max |F - FMAX a(t)| / FMAX = %.3e\n", worst);
  EXPECT_LT(worst, 1e-9);
}

// ------------------------------------------------------------------------------------------
// e. Free rigid body spinning near its intermediate axis (it tumbles).
TEST(DiscreteRigid, FreeRigidBodyAngularMomentum) {
  const Matrix3d Q = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Matrix3d Iref = Q * Vector3d(1.0, 2.0, 2.5).asDiagonal() * Q.transpose();
  const Vector3d w0 = Q * Vector3d(0.01, 10.0, 0.01);
  const Vector3d L0 = Iref * w0;
  const double T_end = 10.0;  // 16 revolutions
  DDeck d;
  d.rigid_inertia(1, 1, 1, Vector3d(0.1, -0.2, 0.3), 3.0, Iref);
  d.rigid_velocity(1, Vector3d(0.5, 0, 0), w0);
  d.timestep2(1e-3, 0.9);
  d.termination(T_end);
  SimRun r(d.write("free_rigid"));
  ASSERT_EQ(r.sim->rigid_body_count(), 1);
  double worst_L = 0, worst_naive = 0, worst_orth = 0, min_w2 = 1e9;
  int n = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    ++n;
    const auto b = r.sim->rigid_body_result(0);
    const Matrix3d R = R_of(b);
    const Vector3d w(b.w[0], b.w[1], b.w[2]);
    // w is the angular velocity of t^(n-1/2), R the rotation at t^n; the inertia of the same
    // time is that of R^(n-1/2) = exp(-dt/2 w) R^n.
    const double dt = r.sim->dt();
    const Matrix3d Rh = Eigen::AngleAxisd(-0.5 * dt * w.norm(), w.normalized()).toRotationMatrix() * R;
    const Vector3d L = Rh * Iref * Rh.transpose() * w;
    const Vector3d Ln = R * Iref * R.transpose() * w;
    worst_L = std::max(worst_L, (L - L0).norm() / L0.norm());
    worst_naive = std::max(worst_naive, (Ln - L0).norm() / L0.norm());
    worst_orth = std::max(worst_orth, (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff());
    min_w2 = std::min(min_w2, (Q.transpose() * R.transpose() * w)(1));  // body-axis-2 component
  }
  const auto b = r.sim->rigid_body_result(0);
  std::printf("free rigid body: %d cycles, |L - L0|/|L0| max %.3e (with R^n instead of R^(n-1/2): %.3e), "
              "max |R^T R - 1| %.3e, min body w2 %.3g (tumbled if < 0)\n",
              n, worst_L, worst_naive, worst_orth, min_w2);
  EXPECT_LT(worst_L, 1e-6);
  EXPECT_LT(worst_orth, 1e-10);
  EXPECT_LT(min_w2, 0.0);  // the intermediate-axis spin did flip: the test exercised tumbling
  EXPECT_NEAR(b.x[0], 0.1 + 0.5 * T_end, 1e-9);
}

// f. Rigid pendulum: body hung from an elastic pivot (a node of the body tied to fixed nodes by
// two stiff springs, one vertical and one horizontal).
struct Pendulum {
  double m = 1.0, d = 0.5, g = 9.81, k = 1.0e5, h = 0.5;
  double Ixx = 0.02, Iyy = 0.03, Izz = 0.015;
  double theta0 = 0.01;  // amplitude
  double I_pivot() const { return Iyy + m * d * d; }
  double w_p() const { return std::sqrt(m * g * d / I_pivot()); }
  std::string deck(double periods, double tssfac) const {
    DDeck dk;
    dk.node(1, 0, 0, h, 7);   // above the pivot
    dk.node(2, h, 0, 0, 7);   // beside the pivot
    dk.node(3, 0, 0, 0, 0);   // pivot, on the body
    Matrix3d I = Matrix3d::Zero();
    I.diagonal() << Ixx, Iyy, Izz;
    dk.rigid_inertia(1, 1, 1, Vector3d(0, 0, -d), m, I);
    dk.extra_node(1, 3);
    dk.section_discrete(2);
    dk.spring(2, k);
    dk.part(2, 2, 2);
    dk.discrete(1, 2, 1, 3);
    dk.discrete(2, 2, 2, 3);
    // Rotation about the pivot at w = theta0 w_p about +y: centre velocity w x (c - pivot).
    const double w = theta0 * w_p();
    dk.rigid_velocity(1, Vector3d(-d * w, 0, 0), Vector3d(0, w, 0));
    dk.curve(9, {0.0, 100.0}, {1.0, 1.0});
    dk.body_z(9, g);
    dk.timestep(tssfac);
    dk.termination(periods * 2 * kPi / w_p());
    return dk.write("pendulum");
  }
};

TEST(DiscreteRigid, RigidPendulumPeriod) {
  const Pendulum p;
  const double T = 2 * kPi / p.w_p();
  // The pivot is elastic: horizontally k + m g / h (the vertical spring's tension adds its
  // geometric stiffness). Two-dof small oscillation (pivot x_A, angle theta):
  //   M = [[m, m d], [m d, m d^2 + Iyy]], K = diag(Kx, m g d); lower root of det(K - w^2 M) = 0.
  const double Kx = p.k + p.m * p.g / p.h;
  const double M11 = p.m, M12 = p.m * p.d, M22 = p.m * p.d * p.d + p.Iyy, K2 = p.m * p.g * p.d;
  const double A = M11 * M22 - M12 * M12, B = -(Kx * M22 + K2 * M11), C = Kx * K2;
  const double w2 = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A);
  const double T2 = 2 * kPi / std::sqrt(w2);
  ASSERT_LT(std::fabs(T2 / T - 1), 1e-3);  // the compliance correction is small
  SimRun r(p.deck(3.2, 0.3));
  std::vector<double> ts, th;
  while (!r.sim->finished()) {
    r.sim->step();
    const Matrix3d R = R_of(r.sim->rigid_body_result(0));
    ts.push_back(r.sim->time());
    th.push_back(std::atan2(R(0, 2), R(0, 0)));
  }
  const auto c = up_crossings(ts, th);
  ASSERT_GE(c.size(), 3u);
  const double Tm = (c.back() - c.front()) / (c.size() - 1);
  double amp = 0;
  for (double v : th) amp = std::max(amp, std::fabs(v));
  std::printf("pendulum: %zu cycles, T = %.8g (rigid pivot %.8g rel %.3e; elastic pivot %.8g rel %.3e), "
              "amplitude %.4g\n",
              ts.size(), Tm, T, Tm / T - 1, T2, Tm / T2 - 1, amp);
  EXPECT_NEAR(Tm / T, 1.0, 0.005);
  EXPECT_NEAR(amp, p.theta0, 0.05 * p.theta0);
}

// g. Prescribed rigid motion: x, z and rotation about y at once, VAD 2 / 0 / 1.
TEST(DiscreteRigid, PrescribedRigidMotion) {
  const PL cx{{0.0, 0.2, 0.5, 0.8, 1.0}, {0.0, 0.3, -0.2, 0.1, 0.1}};
  const PL cz{{0.0, 0.3, 0.6, 1.0}, {0.0, -0.4, 0.25, 0.0}};
  const PL cr{{0.0, 0.25, 0.5, 0.75, 1.0}, {0.0, 0.6, 0.2, -0.5, 0.3}};
  const double sfx = 1.0, sfz = 0.5, sfr = 2.0;
  const Vector3d c0(0.2, 0.1, -0.3);
  for (int vad : {2, 0, 1}) {
    DDeck d;
    Matrix3d I = Matrix3d::Zero();
    I.diagonal() << 0.02, 0.03, 0.04;
    d.rigid_inertia(1, 1, 1, c0, 2.0, I);
    add_curve(d, 1, cx);
    add_curve(d, 2, cz);
    add_curve(d, 3, cr);
    d.rigid_motion(1, 1, vad, 1, sfx);
    d.rigid_motion(1, 3, vad, 2, sfz);
    d.rigid_motion(1, 6, vad, 3, sfr);
    d.timestep2(1e-4, 0.9);
    d.termination(1.0);
    SimRun r(d.write("prescribed_rigid_" + std::to_string(vad)));
    // Reference displacement: the curve itself (VAD 2), its integral (0), its double integral (1).
    auto ref = [&](const PL& c, double t) {
      if (vad == 2) return c.at(t);
      const auto [i1, i2] = c.integrals(t);
      return vad == 0 ? i1 : i2;
    };
    double amp[3] = {0, 0, 0}, err[3] = {0, 0, 0}, other = 0;
    std::vector<std::array<double, 4>> rows;
    while (!r.sim->finished()) {
      r.sim->step();
      const double t = r.sim->time();
      const auto b = r.sim->rigid_body_result(0);
      const Matrix3d R = R_of(b);
      const double got[3] = {b.x[0] - c0[0], b.x[2] - c0[2], std::atan2(R(0, 2), R(0, 0))};
      const double want[3] = {sfx * ref(cx, t), sfz * ref(cz, t), sfr * ref(cr, t)};
      for (int q = 0; q < 3; ++q) {
        amp[q] = std::max(amp[q], std::fabs(want[q]));
        err[q] = std::max(err[q], std::fabs(got[q] - want[q]));
      }
      other = std::max({other, std::fabs(b.x[1] - c0[1]), std::fabs(R(1, 1) - 1.0)});
    }
    std::printf("prescribed rigid VAD %d: max error / amplitude x %.3e (amp %.3g), z %.3e (amp %.3g), "
                "rot y %.3e (amp %.3g); y and other rotations %.3e\n",
                vad, err[0] / amp[0], amp[0], err[1] / amp[1], amp[1], err[2] / amp[2], amp[2], other);
    for (int q = 0; q < 3; ++q) EXPECT_LT(err[q] / amp[q], 1e-6) << "VAD " << vad << " component " << q;
    EXPECT_LT(other, 1e-12);
  }
}

// h. Energy balance: a spinning rigid body on three springs, under gravity.
struct EnergyRun {
  double worst_own = 0, worst_sim = 0;
  int cycles = 0;
};
EnergyRun rigid_on_springs() {
  const double m = 2.0, k = 2000.0, g = 9.81;
  Matrix3d I = Matrix3d::Zero();
  I.diagonal() << 0.02, 0.03, 0.04;
  const Vector3d v0(0.1, 0.2, -0.1), w0(1.0, 0.5, 2.0);
  DDeck d;
  d.node(1, 0.2, 0, 0.4, 7);
  d.node(2, -0.2, 0.3, 0.1, 7);
  d.node(3, 0.5, 0, 0, 7);
  d.node(4, 0.2, 0, 0, 0);    // on the body
  d.node(5, -0.2, 0, 0.1, 0); // on the body
  d.rigid_inertia(1, 1, 1, Vector3d(0, 0, 0), m, I);
  d.extra_node(1, 4);
  d.extra_node(1, 5);
  d.section_discrete(2);
  d.spring(2, k);
  d.part(2, 2, 2);
  d.discrete(1, 2, 1, 4);
  d.discrete(2, 2, 2, 5);
  d.discrete(3, 2, 3, 4);
  d.rigid_velocity(1, v0, w0);
  d.curve(9, {0.0, 100.0}, {1.0, 1.0});
  d.body_z(9, g);
  d.timestep(0.1);
  d.termination(1.0);
  SimRun r(d.write("rigid_springs"));
  const double l0[3] = {0.4, 0.3, 0.3};
  // Own energy at t^n: kinetic energies of the half steps either side averaged, springs from the
  // lengths at t^n, gravity potential m g (z^n - z^0).
  auto kin = [&](const neckdyn::Simulation::RigidBodyResult& b, double dt) {
    const Vector3d v(b.v[0], b.v[1], b.v[2]), w(b.w[0], b.w[1], b.w[2]);
    const Matrix3d R = R_of(b);
    const Matrix3d Rh = w.norm() > 0 ? Matrix3d(Eigen::AngleAxisd(-0.5 * dt * w.norm(), w.normalized()).toRotationMatrix() * R) : R;
    return 0.5 * m * v.squaredNorm() + 0.5 * w.dot(Rh * I * Rh.transpose() * w);
  };
  const double E0 = 0.5 * m * v0.squaredNorm() + 0.5 * w0.dot(I * w0);
  double pot_prev = 0, kin_prev = 0, worst_own = 0, worst_sim = 0, scale = E0;
  int n = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    ++n;
    const auto b = r.sim->rigid_body_result(0);
    const double ke = kin(b, r.sim->dt());  // after n steps: v, w of t^(n-1/2); x, R of t^n
    if (n >= 2) {
      // pot_prev belongs to t^(n-1), kin_prev to t^(n-3/2), ke to t^(n-1/2).
      const double E = 0.5 * (kin_prev + ke) + pot_prev;
      worst_own = std::max(worst_own, std::fabs(E - E0) / scale);
    }
    kin_prev = ke;
    double pot = m * g * (b.x[2] - 0.0);
    for (int e = 0; e < 3; ++e) {
      const double dl = r.sim->discrete_result(e).length - l0[e];
      pot += 0.5 * k * dl * dl;
    }
    scale = std::max(scale, std::fabs(pot));
    pot_prev = pot;
    worst_sim = std::max(worst_sim, std::fabs(r.sim->energies().energy_error));
  }
  std::printf("rigid body on springs: %d cycles, own energy balance max %.3e, sim energy_error max %.3e\n", n,
              worst_own, worst_sim);
  return {worst_own, worst_sim, n};
}

// The balance from the run's own state: second order in dt (measured 3.5e-3, 8.8e-4, 2.2e-4 at
// TSSFAC 0.1, 0.05, 0.025).
TEST(DiscreteRigid, RigidBodyOnSpringsEnergyBalance) { EXPECT_LT(rigid_on_springs().worst_own, 0.01); }

// Simulation::energies().energy_error of the same run: the rigid bodies' kinetic energy and
// external work are reported at whole steps like the nodes' (measured 1.3e-3 at TSSFAC 0.1; it
// was 2.9e-2, first order in dt, while they were taken at the half step).
TEST(DiscreteRigid, RigidBodyOnSpringsReportedEnergyError) {
  EXPECT_LT(rigid_on_springs().worst_sim, 0.01);
}



// Outputs: rbdout.csv and deforc.csv of the pendulum run.
TEST(DiscreteRigid, RbdoutAndDeforcFiles) {
  const Pendulum p;
  SimRun r(p.deck(0.2, 0.3));
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("neckdyn_verification_" + std::to_string(::getpid())) /
                           "pendulum.out").string();
  fs::remove_all(dir);
  int rows_expected = 0;
  {
    neckdyn::RunOutputs out(dir, *r.sim);
    out.sample(*r.sim);
    ++rows_expected;
    while (!r.sim->finished()) {
      r.sim->step();
      out.sample(*r.sim);
    }
    out.finish(*r.sim);
  }
  auto read = [](const std::string& path) {
    std::ifstream f(path);
    std::vector<std::string> lines;
    for (std::string s; std::getline(f, s);) lines.push_back(s);
    return lines;
  };
  const auto rb = read(dir + "/rbdout.csv");
  const auto df = read(dir + "/deforc.csv");
  ASSERT_FALSE(rb.empty());
  ASSERT_FALSE(df.empty());
  EXPECT_EQ(rb[0], "time,part,x,y,z,vx,vy,vz,ax,ay,az,wx,wy,wz,alphax,alphay,alphaz,r11,r12,r13,r21,r22,r23,r31,r32,r33");
  EXPECT_EQ(df[0], "time,element,length,velocity,force,activation");
  // ENDTIM/100 by default: 101 output times (t = 0 and each hundredth), one body, two springs.
  EXPECT_EQ(rb.size(), 1u + 101u);
  EXPECT_EQ(df.size(), 1u + 2u * 101u);
  // Last rows hold the final state.
  const auto b = r.sim->rigid_body_result(0);
  double vals[26];
  ASSERT_EQ(std::sscanf(rb.back().c_str(),
                        "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf",
                        &vals[0], &vals[1], &vals[2], &vals[3], &vals[4], &vals[5], &vals[6], &vals[7], &vals[8],
                        &vals[9], &vals[10], &vals[11], &vals[12], &vals[13], &vals[14], &vals[15], &vals[16],
                        &vals[17], &vals[18], &vals[19], &vals[20], &vals[21], &vals[22], &vals[23], &vals[24],
                        &vals[25]),
            26);
  EXPECT_EQ(vals[1], 1.0);
  EXPECT_NEAR(vals[0], r.sim->time(), 1e-8 * r.sim->time());
  EXPECT_NEAR(vals[4], b.x[2], 1e-8 * std::fabs(b.x[2]));
  EXPECT_NEAR(vals[12], b.w[1], 1e-8 * std::fabs(b.w[1]));
  EXPECT_NEAR(vals[19], b.R[2], 1e-8 * std::fabs(b.R[2]) + 1e-300);
  int id = 0;
  double len = 0, vel = 0, force = 0, act = 0, t = 0;
  ASSERT_EQ(std::sscanf(df.back().c_str(), "%lf,%d,%lf,%lf,%lf,%lf", &t, &id, &len, &vel, &force, &act), 6);
  EXPECT_EQ(id, 2);
  EXPECT_NEAR(force, r.sim->discrete_result(1).force, 1e-8 * std::fabs(force));
  (void)rows_expected;
}

}  // namespace

// i. Semi-implicit damping on free rigid bodies (docs/theory.md, "Damping on rigid bodies").
//    Two free bodies (m1 = 1 kg, m2 = 2 kg) joined along x by a damper c = 1000 N s/m through
//    their centres, initial relative velocity w0. The coupled update (M + dt_avg C) dV = dt_avg F
//    gives for the relative velocity w^{n+1/2} = w^{n-1/2} / (1 + dt_avg c / m_red), m_red =
//    m1 m2 / (m1 + m2): the backward-Euler factor, stable and of one sign for any step, and
//    the momentum m1 v1 + m2 v2 unchanged (the correction forces are equal and opposite). The
//    fully explicit update needs dt < 2 m1 / c = 2 ms on body 1 alone.
struct TwoBodyDamper {
  double m1 = 1.0, m2 = 2.0, c = 1000.0, w0 = 1.0;
  std::string deck(double dtinit, double endtim, double gravity = 0.0) const {
    DDeck d;
    d.node(4, 0.0, 0.0, 0.0, 0);  // body 1's centre
    d.node(5, 0.5, 0.0, 0.0, 0);  // body 2's centre
    Matrix3d I = Matrix3d::Identity() * 1e-3;
    d.rigid_inertia(1, 1, 1, Vector3d(0, 0, 0), m1, I);
    d.rigid_inertia(2, 2, 2, Vector3d(0.5, 0, 0), m2, 2.0 * I);
    d.extra_node(1, 4);
    d.extra_node(2, 5);
    d.section_discrete(3);
    d.damper(3, c);
    d.part(3, 3, 3);
    d.discrete(1, 3, 4, 5);
    // body 2 moves away at w0 relative to body 1, total momentum zero
    d.rigid_velocity(1, Vector3d(-w0 * m2 / (m1 + m2), 0, 0), Vector3d::Zero());
    d.rigid_velocity(2, Vector3d(w0 * m1 / (m1 + m2), 0, 0), Vector3d::Zero());
    if (gravity != 0.0) {
      d.curve(9, {0.0, 100.0}, {1.0, 1.0});
      d.body_z(9, gravity);
    }
    d.timestep2(dtinit, 0.9);
    d.termination(endtim);
    return d.write("two_body_damper");
  }
};

TEST(DiscreteRigid, ImplicitBodyDampingLargeStep) {
  const TwoBodyDamper p;
  const double mred = p.m1 * p.m2 / (p.m1 + p.m2);
  const double dt = 0.01;  // 5 x the explicit limit; dt c / m_red = 15
  SimRun r(p.deck(dt, 0.2));
  double w_expected = p.w0, worst_w = 0, worst_p = 0;
  int n = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    EXPECT_DOUBLE_EQ(r.sim->dt(), dt) << "the damper must not limit the step";
    const double dt_avg = n == 0 ? 0.5 * dt : dt;
    w_expected /= 1.0 + dt_avg * p.c / mred;
    ++n;
    const auto b1 = r.sim->rigid_body_result(0), b2 = r.sim->rigid_body_result(1);
    const double w = b2.v[0] - b1.v[0];
    EXPECT_GT(w, 0.0) << "relative velocity changed sign at step " << n;
    worst_w = std::max(worst_w, std::fabs(w - w_expected) / p.w0);
    worst_p = std::max(worst_p, std::fabs(p.m1 * b1.v[0] + p.m2 * b2.v[0]) / (p.m1 * p.w0));
    EXPECT_NEAR(b1.v[1], 0.0, 1e-15);
    EXPECT_NEAR(b1.w[2], 0.0, 1e-15);
  }
  std::printf("implicit damping, dt c/m_red = %.1f: %d steps, |w - backward Euler| max %.2e, momentum %.2e, "
              "energy_error %.2e\n", dt * p.c / mred, n, worst_w, worst_p, r.sim->energies().energy_error);
  EXPECT_EQ(n, 20);
  EXPECT_LT(worst_w, 1e-12);
  EXPECT_LT(worst_p, 1e-12);
  // No energy is created: kinetic + internal stays at or below the initial kinetic energy. (At
  // this step the damper's trapezoidal energy is far from the kinetic energy lost: the whole
  // relative motion is damped out within the first steps; the bookkeeping converges with the
  // step, see the next test.)
  const neckdyn::Energies en = r.sim->energies();
  EXPECT_LE(en.energy_error, 0.0);
  EXPECT_GT(en.energy_error, -1.0);
  EXPECT_GT(en.internal, 0.0);
}

TEST(DiscreteRigid, ImplicitBodyDampingConvergesToClosedForm) {
  // Small step: w(t) = w0 exp(-c t / m_red); first order in dt (backward Euler): at
  // dt c / m_red = 0.015 the relative error at t = 2 m_red / c is about 2 x 0.015 / 2 = 1.5 %.
  const TwoBodyDamper p;
  const double mred = p.m1 * p.m2 / (p.m1 + p.m2), tau = mred / p.c;
  const double dt = 0.015 * tau;
  SimRun r(p.deck(dt, 2.0 * tau));
  while (!r.sim->finished()) r.sim->step();
  const auto b1 = r.sim->rigid_body_result(0), b2 = r.sim->rigid_body_result(1);
  const double t_half = r.sim->time() - 0.5 * dt;  // the velocities are those of t^{n-1/2}
  const double w_exact = p.w0 * std::exp(-t_half / tau);
  std::printf("implicit damping, dt c/m_red = 0.015: w = %.8g, closed form %.8g (rel %.2e)\n", b2.v[0] - b1.v[0],
              w_exact, (b2.v[0] - b1.v[0]) / w_exact - 1);
  EXPECT_NEAR((b2.v[0] - b1.v[0]) / w_exact, 1.0, 0.02);
  // Energy: the damper's internal energy (trapezoid with the force the bodies were given) and
  // the kinetic energy balance to second order in dt c / m_red (measured 3.4e-2, 4.9e-3, 4.8e-4
  // at 0.5, 0.2, 0.045; the explicit update at its limit 1.8: 0.5).
  std::printf("energy_error %.3e\n", r.sim->energies().energy_error);
  EXPECT_LT(std::fabs(r.sim->energies().energy_error), 1e-3);
}

TEST(DiscreteRigid, ImplicitBodyDampingLeavesUniformMotionAlone) {
  // Gravity on both bodies: the damper sees no change of the relative velocity from it, so the
  // common fall is exactly free fall (a body-by-body implicit damping would slow it, as if the
  // damper added mass dt c to each body).
  const TwoBodyDamper p;
  const double dt = 0.01, g = 9.81;
  SimRun r(p.deck(dt, 0.2, g));
  int n = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    ++n;
    const double t_half = r.sim->time() - 0.5 * dt;
    for (int b = 0; b < 2; ++b)
      EXPECT_NEAR(r.sim->rigid_body_result(b).v[2], -g * t_half, 1e-12) << "body " << b << " step " << n;
  }
}

TEST(DiscreteRigid, ExplicitBodyDampingOptionKeepsTheDampingLimit) {
  // SimulationOptions::implicit_body_damping = false: LS-DYNA's fully explicit update, whose
  // step is limited by the damping of the relative motion: w' = -(c / m_red) w, stable for
  // dt < 2 m_red / c, so dt = TSSFAC 2 m_red / c = 0.9 x 2 (2/3) / 1000 = 1.2 ms.
  const TwoBodyDamper p;
  neckdyn::SimulationOptions opt;
  opt.implicit_body_damping = false;
  SimRun r(p.deck(0.01, 0.05), opt);
  r.sim->step();
  r.sim->step();
  const double mred = p.m1 * p.m2 / (p.m1 + p.m2);
  EXPECT_NEAR(r.sim->dt(), 0.9 * 2.0 * mred / p.c, 1e-12);
}
