#include <algorithm>
// Hourglass control of the one-point hexahedron (ELFORM 1).
//  a) an hourglass velocity pattern on a free block stays bounded with the stiffness forms
//     (IHQ 4, 5, 6): KE + IE + HG never exceeds its initial value, the mode is resisted.
//  b) cantilever bending under a slowly ramped body load: hourglass energy < 5 % of the internal
//     energy with IHQ 4, 5, 6 (default QM).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference.hpp"

namespace {

using namespace ver;

const double kE = 1.0e6, kNu = 0.3, kRho = 1000.0;

class HourglassMode : public ::testing::TestWithParam<int> {};

TEST_P(HourglassMode, StaysBoundedWithStiffnessForm) {
  const int ihq = GetParam();
  const int n = 4;
  const double L = 0.01;
  Mesh m = block(n, n, n, L, L, L, [](int, int, int) { return std::make_pair(1, false); });
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1, 1);
  d.section(1, 1);
  d.mat_elastic(1, kRho, kE, kNu);
  d.hourglass(1, ihq, 0.1);
  d.no_bulk_viscosity();
  const int ncyc = 3000;
  d.termination(10.0, ncyc);
  const double v0 = 0.01;
  for (int64_t id = 1; id <= static_cast<int64_t>(m.X.size()); ++id) {
    const auto [i, j, k] = m.ijk(id);
    d.initial_velocity_node(id, 0.0, 0.0, ((i + j + k) % 2 ? -v0 : v0));  // checkerboard: hourglass in every element
  }
  SimRun r(d.write("hourglass_mode_ihq" + std::to_string(ihq)));
  // Bounded = no growth: the energy measured with the averaged velocity oscillates by about
  // (omega dt)^2/4 for a mode of frequency omega under central differences (about 2 % for this
  // stiff-ish hourglass mode), so compare the first and the last quarter of the run.
  const double E0 = r.sim->energies().total;
  double max_total_first = 0, max_total_last = 0, max_ke = 0, max_hg = 0, max_err = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    const neckdyn::Energies en = r.sim->energies();
    if (r.sim->cycle() <= ncyc / 4) max_total_first = std::max(max_total_first, en.total);
    if (r.sim->cycle() > 3 * ncyc / 4) max_total_last = std::max(max_total_last, en.total);
    max_ke = std::max(max_ke, en.kinetic);
    max_hg = std::max(max_hg, en.hourglass);
    max_err = std::max(max_err, std::fabs(en.energy_error));
  }
  std::printf("[hourglass mode IHQ %d] E0 %.4e, max(KE+IE+HG)/E0 first quarter %.6f, last quarter %.6f, "
              "max KE/E0 %.6f, max HG/E0 %.4f, max |energy_error| %.2e\n",
              ihq, E0, max_total_first / E0, max_total_last / E0, max_ke / E0, max_hg / E0, max_err);
  EXPECT_LE(max_total_last, 1.001 * max_total_first) << "energy grows";
  EXPECT_LE(max_ke, 1.001 * E0) << "the mode's velocity grows";
  EXPECT_GT(max_hg, 0.5 * E0) << "the hourglass stiffness should take up the mode's energy";
}

// Stability of the default step (TSSFAC 0.9) for an element whose nodes are not shared: a free
// single cube with small velocities must not gain energy (with LS-DYNA's l = V/A_max it inverts
// within 10 cycles; docs/theory.md, "Stable time step"). The measured KE + IE of a central-
// difference run oscillates by about (w dt)^2/4 within a period, so the check is on growth: the
// largest total in the last quarter of the run against the largest in the first quarter.
TEST(StableStep, FreeSingleHexDefaultTssfac) {
  const double L = 0.01;
  for (int elform : {1, 2}) {
    Mesh m = block(1, 1, 1, L, L, L, [](int, int, int) { return std::make_pair(1, false); });
    Deck d;
    d.nodes(m);
    d.elements(m);
    d.part(1, 1, 1);
    d.section(1, elform);
    d.mat_elastic(1, kRho, kE, kNu);
    d.no_bulk_viscosity();
    d.termination(10.0, 2000);
    for (int64_t id = 1; id <= 8; ++id)
      d.initial_velocity_node(id, 1e-3 * std::sin(3.0 * id), 1e-3 * std::cos(5.0 * id),
                              1e-3 * std::sin(7.0 * id + 1));
    SimRun r(d.write("stable_step_single_hex_" + std::to_string(elform)));
    std::vector<double> totals;
    try {
      while (!r.sim->finished()) {
        r.sim->step();
        totals.push_back(r.sim->energies().total);
      }
    } catch (const neckdyn::SolverError& e) {
      ADD_FAILURE() << "unstable at the default step: " << e.what() << " (cycle " << r.sim->cycle() << ")";
      continue;
    }
    const size_t n = totals.size(), q = n / 4;
    ASSERT_GT(q, 100u);
    const double first = *std::max_element(totals.begin(), totals.begin() + q);
    const double last = *std::max_element(totals.end() - q, totals.end());
    std::printf("[stable step] single free hex ELFORM %d, dt %.3e (l/c = %.3e): max total first/last "
                "quarter %.6e / %.6e\n",
                elform, r.sim->dt(), L / elastic(kE, kNu, kRho).c_dil(), first, last);
    EXPECT_LT(last, 1.01 * first) << "ELFORM " << elform;
  }
}

INSTANTIATE_TEST_SUITE_P(Verification, HourglassMode, ::testing::Values(4, 5, 6),
                         [](const auto& info) { return "ihq" + std::to_string(info.param); });

// ---------------------------------------------------------------------------------------------
class HourglassBending : public ::testing::TestWithParam<int> {};

TEST_P(HourglassBending, CantileverHourglassEnergyBelow5Percent) {
  const int ihq = GetParam();
  const double L = 0.1, h = 0.01, b = 0.0025;
  Mesh m = block(40, 1, 4, L, b, h, [](int, int, int) { return std::make_pair(1, false); });
  const double c_bar = std::sqrt(kE / kRho);
  const double T1 = 2 * M_PI / (1.875104 * 1.875104) * L * L * std::sqrt(12.0 * kRho / (kE * h * h));
  (void)c_bar;
  const double tr = 2.0 * T1, t_end = 3.0 * T1;
  std::vector<double> ta, ga;
  for (int q = 0; q <= 400; ++q) {
    ta.push_back(tr * q / 400);
    ga.push_back(smooth5(q / 400.0));
  }
  ta.push_back(100.0);
  ga.push_back(1.0);
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1, 1);
  d.section(1, 1);
  d.mat_elastic(1, kRho, kE, kNu);
  d.hourglass(1, ihq, 0.1);
  d.no_bulk_viscosity();
  d.termination(t_end);
  d.curve(1, ta, ga);
  d.body_z(1, 1.0);  // 1 m/s^2 downwards: tip deflection about 1.5 % of L
  d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
  d.spc_set(1, true, true, true);
  SimRun r(d.write("hourglass_bending_ihq" + std::to_string(ihq)));
  double max_ratio_end = 0;
  while (!r.sim->finished()) {
    r.sim->step();
    if (r.sim->time() > tr) {
      const neckdyn::Energies en = r.sim->energies();
      max_ratio_end = std::max(max_ratio_end, en.hourglass / en.internal);
    }
  }
  const neckdyn::Energies en = r.sim->energies();
  const double tip = -(r.x(m.nid(40, 0, 2))(2) - 0.5 * h);
  const double EI = kE * b * h * h * h / 12.0, q = kRho * 1.0 * b * h;
  std::printf("[hourglass bending IHQ %d] HG/IE at end %.4f, max over hold %.4f; IE %.4e HG %.4e; tip %.4e "
              "(Euler-Bernoulli %.4e); energy_error %.2e\n",
              ihq, en.hourglass / en.internal, max_ratio_end, en.internal, en.hourglass, tip,
              q * L * L * L * L / (8 * EI), en.energy_error);
  EXPECT_GT(en.internal, 0.0);
  EXPECT_LT(en.hourglass, 0.05 * en.internal);
  EXPECT_LT(max_ratio_end, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Verification, HourglassBending, ::testing::Values(4, 5, 6),
                         [](const auto& info) { return "ihq" + std::to_string(info.param); });

}  // namespace
