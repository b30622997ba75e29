// Dilatational wave speed in a laterally constrained bar (1-D strain),
// free axial vibration of a fixed-free bar (period and energy conservation over 10 periods).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference.hpp"

namespace {

using namespace ver;

// A bar of n cubes of edge h along x, one element across; every node SPC'd in y and z.
struct BarSpec {
  int n;
  double h;
  int elform;
  bool ogden;  // true: muscle Ogden PR 0.495; false: *MAT_ELASTIC
};
const double kE = 1.0e7, kNu = 0.3, kRho = 1000.0;

MatRef bar_material(const BarSpec& b) { return b.ogden ? muscle(0.495) : elastic(kE, kNu, kRho); }

void bar_deck_common(Deck& d, const Mesh& m, const BarSpec& b) {
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1);
  d.section(1, b.elform);
  if (b.ogden) d.ogden(1, muscle(0.495));
  else d.mat_elastic(1, kRho, kE, kNu);
  d.no_bulk_viscosity();
  d.node_set(10, m.nodes_where([](int, int, int) { return true; }));
  d.spc_set(10, false, true, true);
}

// ---------------------------------------------------------------------------------------------
class WaveSpeed : public ::testing::TestWithParam<BarSpec> {};

TEST_P(WaveSpeed, PulseTravelTimeBetweenStations) {
  const BarSpec b = GetParam();
  const MatRef mat = bar_material(b);
  const double c = mat.c_dil();  // sqrt((K + 4/3 G)/rho)
  Mesh m = block(b.n, 1, 1, b.n * b.h, b.h, b.h, [](int, int, int) { return std::make_pair(1, false); });
  // Velocity pulse v0 sin^2(pi t / Tp) at x = 0, wavelength about 30 elements.
  const double Tp = 30.0 * b.h / c, v0 = 0.01;
  std::vector<double> ta, va;
  for (int q = 0; q <= 200; ++q) {
    ta.push_back(Tp * q / 200);
    va.push_back(v0 * std::pow(std::sin(M_PI * q / 200.0), 2));
  }
  ta.push_back(100 * Tp);
  va.push_back(0.0);
  const int s1 = b.n / 4, s2 = 3 * b.n / 4;
  const double t_end = (2 * b.n - s2 - 5) * b.h / c;  // before the reflection from x = L returns to s2
  Deck d;
  bar_deck_common(d, m, b);
  d.curve(1, ta, va);
  d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
  d.motion_set(1, 1, 0, 1, 1.0);
  d.termination(t_end);
  SimRun r(d.write("wave_" + std::to_string(b.elform) + (b.ogden ? "_ogden" : "_elastic")));
  // Centroid in time of the velocity at each station: t_c = int t v dt / int v dt.
  double m0[2] = {0, 0}, m1[2] = {0, 0};
  double t_prev = 0, v_prev[2] = {0, 0};
  const int64_t st[2] = {m.nid(s1, 0, 0), m.nid(s2, 0, 0)};
  while (!r.sim->finished()) {
    r.sim->step();
    const double t = r.sim->time();
    for (int k = 0; k < 2; ++k) {
      const double v = r.v(st[k])(0);
      m0[k] += 0.5 * (v + v_prev[k]) * (t - t_prev);
      m1[k] += 0.5 * (v * t + v_prev[k] * t_prev) * (t - t_prev);
      v_prev[k] = v;
    }
    t_prev = t;
  }
  const double tc1 = m1[0] / m0[0], tc2 = m1[1] / m0[1];
  const double c_meas = (s2 - s1) * b.h / (tc2 - tc1);
  std::printf("[wave %s elform %d] c measured %.6g, sqrt((K+4/3G)/rho) = %.6g, rel %.2e (pulse area %.3e / %.3e)\n",
              b.ogden ? "ogden" : "elastic", b.elform, c_meas, c, c_meas / c - 1, m0[0], m0[1]);
  EXPECT_NEAR(c_meas, c, 0.02 * c);
  // The pulse must have passed both stations intact (same displacement area).
  EXPECT_NEAR(m0[1], m0[0], 0.02 * m0[0]);
}

INSTANTIATE_TEST_SUITE_P(Verification, WaveSpeed,
                         ::testing::Values(BarSpec{200, 0.001, 1, false}, BarSpec{200, 0.001, 2, true}),
                         [](const auto& info) {
                           return std::string(info.param.ogden ? "ogden" : "elastic") + "_elform" +
                                  std::to_string(info.param.elform);
                         });

// ---------------------------------------------------------------------------------------------
class Vibration : public ::testing::TestWithParam<BarSpec> {};

TEST_P(Vibration, FixedFreeBarPeriodAndEnergy) {
  const BarSpec b = GetParam();
  const MatRef mat = bar_material(b);
  const double c = mat.c_dil();
  const double L = b.n * b.h;
  const double T_ref = 4.0 * L / c;  // fixed-free, first axial mode
  Mesh m = block(b.n, 1, 1, L, b.h, b.h, [](int, int, int) { return std::make_pair(1, false); });
  const double v0 = 1e-4 * c;  // peak strain about 1e-4
  Deck d;
  bar_deck_common(d, m, b);
  d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
  d.spc_set(1, true, false, false);
  for (int64_t id = 1; id <= static_cast<int64_t>(m.X.size()); ++id) {
    const double X = m.X[id - 1][0];
    d.initial_velocity_node(id, v0 * std::sin(M_PI * X / (2 * L)), 0.0, 0.0);
  }
  d.termination(10.3 * T_ref);
  SimRun r(d.write("vibration_" + std::to_string(b.elform) + (b.ogden ? "_ogden" : "_elastic")));
  const int64_t tip = m.nid(b.n, 0, 0);
  const double Xtip = m.X[tip - 1][0];
  const double E0 = r.sim->energies().total;
  const double E0_own = r.kinetic() + r.internal();
  EXPECT_NEAR(E0_own, E0, 1e-12 * E0);
  std::vector<double> crossings;
  double u_prev = 0, t_prev = 0, max_drift = 0, max_drift_own = 0, max_err = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    const double t = r.sim->time();
    const double u = r.x(tip)(0) - Xtip;
    if (r.sim->cycle() > 1 && ((u_prev > 0) != (u > 0)))
      crossings.push_back(t_prev + (t - t_prev) * u_prev / (u_prev - u));
    u_prev = u;
    t_prev = t;
    const neckdyn::Energies en = r.sim->energies();
    max_drift = std::max(max_drift, std::fabs(en.total - E0) / E0);
    max_drift_own = std::max(max_drift_own, std::fabs(r.kinetic() + r.internal() - E0_own) / E0_own);
    max_err = std::max(max_err, std::fabs(en.energy_error));
  }
  ASSERT_GE(crossings.size(), 20u);
  const double T_meas = 2.0 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
  // Discrete (lumped mass, central difference) frequency, for information.
  const double kh = M_PI / (2 * b.n);
  const double w_h = 2.0 * c / b.h * std::sin(kh / 2);
  const double dt = r.sim->dt();
  const double T_disc = 2 * M_PI / (2.0 / dt * std::asin(w_h * dt / 2));
  std::printf("[vibration %s elform %d] T measured %.6e, 4L/c %.6e (rel %.2e), discrete %.6e (rel %.2e); "
              "energy drift %.2e (own KE+IE %.2e), max |energy_error| %.2e over %zu half periods\n",
              b.ogden ? "ogden" : "elastic", b.elform, T_meas, T_ref, T_meas / T_ref - 1, T_disc, T_meas / T_disc - 1,
              max_drift, max_drift_own, max_err, crossings.size());
  EXPECT_NEAR(T_meas, T_ref, 0.02 * T_ref);
  EXPECT_LT(max_drift, 0.005);
  EXPECT_LT(max_drift_own, 0.005);
  EXPECT_LT(max_err, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Verification, Vibration,
                         ::testing::Values(BarSpec{20, 0.005, 1, false}, BarSpec{20, 0.005, 2, true}),
                         [](const auto& info) {
                           return std::string(info.param.ogden ? "ogden" : "elastic") + "_elform" +
                                  std::to_string(info.param.elform);
                         });

}  // namespace
