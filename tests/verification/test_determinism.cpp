// The same deck run with 1 and with 2 OpenMP threads gives bitwise identical
// positions, velocities, accelerations and energies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "reference.hpp"

namespace {

using namespace ver;

TEST(Determinism, OneAndTwoThreadsBitwiseIdentical) {
  // Three parts along x: ELFORM 1 (stiffness hourglass), ELFORM 2, wedges; Ogden + Prony;
  // default bulk viscosity; clamped at x = 0, nonuniform initial velocity, body load.
  MatRef mat = muscle(0.495);
  mat.G = {0.5 * mat.G0()};
  mat.beta = {200.0};
  const double h = 0.005;
  Mesh m = block(6, 3, 3, 6 * h, 3 * h, 3 * h, [](int i, int, int) {
    return i < 2 ? std::make_pair(1, false) : (i < 4 ? std::make_pair(2, false) : std::make_pair(3, true));
  });
  Deck d;
  d.nodes(m);
  d.elements(m);
  d.part(1, 1, 1, 1);
  d.part(2, 2, 1);
  d.part(3, 2, 1);
  d.section(1, 1);
  d.section(2, 2);
  d.ogden(1, mat);
  d.hourglass(1, 5, 0.1, 1.5, 0.06);
  d.termination(1.0, 400);
  d.curve(1, {0.0, 1.0}, {0.0, 50.0});
  d.body_z(1, 1.0);
  d.node_set(1, m.nodes_where([](int i, int, int) { return i == 0; }));
  d.spc_set(1, true, true, true);
  for (int64_t id = 1; id <= static_cast<int64_t>(m.X.size()); ++id) {
    const auto& X = m.X[id - 1];
    d.initial_velocity_node(id, 0.3 * std::sin(97.0 * X[1]), 2.0 * X[0] / (6 * h), -0.7 * std::cos(53.0 * X[2] + X[0]));
  }
  const std::string deck = d.write("determinism");
  SimRun r1(deck, 1), r2(deck, 2);
  while (!r1.sim->finished()) r1.sim->step();
  while (!r2.sim->finished()) r2.sim->step();
  ASSERT_EQ(r1.sim->cycle(), r2.sim->cycle());
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  EXPECT_TRUE(same(r1.sim->x(), r2.sim->x()));
  EXPECT_TRUE(same(r1.sim->v(), r2.sim->v()));
  EXPECT_TRUE(same(r1.sim->a(), r2.sim->a()));
  const neckdyn::Energies e1 = r1.sim->energies(), e2 = r2.sim->energies();
  const double f1[] = {e1.kinetic, e1.internal, e1.hourglass, e1.damping, e1.external_work, e1.total, e1.energy_error};
  const double f2[] = {e2.kinetic, e2.internal, e2.hourglass, e2.damping, e2.external_work, e2.total, e2.energy_error};
  EXPECT_EQ(std::memcmp(f1, f2, sizeof f1), 0);
  const double t1 = r1.sim->time(), t2 = r2.sim->time();
  EXPECT_EQ(std::memcmp(&t1, &t2, sizeof t1), 0);
  // The run must actually have done something.
  EXPECT_GT(e1.internal, 0.0);
  EXPECT_GT(e1.hourglass, 0.0);
}

}  // namespace
