// Simulation set-up: selective mass scaling (DT2MS < 0), the initial step, body loads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "neckdyn/deck/reader.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace fs = std::filesystem;

namespace {

// Two unconnected boxes of neo-Hookean material (E = 1e6 Pa, nu = 0.3, rho = 1000 kg/m^3):
// element 1 a 10 mm cube, element 2 a 10 x 10 x 1 mm plate, both ELFORM 1.
std::string two_boxes(const std::string& extra) {
  return "*KEYWORD\n*CONTROL_TERMINATION\n1.0e-3\n" + extra +
         "*PART\nboxes\n1,1,1\n*SECTION_SOLID\n1,1\n*MAT_ELASTIC\n1,1000.0,1.0e6,0.3\n*NODE\n"
         "1,0,0,0\n2,0.01,0,0\n3,0.01,0.01,0\n4,0,0.01,0\n5,0,0,0.01\n6,0.01,0,0.01\n7,0.01,0.01,0.01\n"
         "8,0,0.01,0.01\n"
         "11,0.1,0,0\n12,0.11,0,0\n13,0.11,0.01,0\n14,0.1,0.01,0\n15,0.1,0,0.001\n16,0.11,0,0.001\n"
         "17,0.11,0.01,0.001\n18,0.1,0.01,0.001\n"
         "*ELEMENT_SOLID\n1,1\n1,2,3,4,5,6,7,8\n2,1\n11,12,13,14,15,16,17,18\n*END\n";
}

neckdyn::Model model_of(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("neckdyn_sim_" + name + ".k");
  std::ofstream(p) << text;
  return neckdyn::read_deck(p.string());
}

// Hand values: c = sqrt((K + 4/3 G)/rho) with K = E/(3(1-2nu)) = 833333.33, G = E/(2(1+nu)) =
// 384615.38 -> c = 36.68997; Flanagan-Belytschko length of an a x b x c box
// l = (a^-2 + b^-2 + c^-2)^(-1/2) (docs/theory.md).
const double kC = std::sqrt((1.0e6 / 1.2 + 4.0 / 3.0 * 1.0e6 / 2.6) / 1000.0);
double box_step(double a, double b, double c) { return 1.0 / std::sqrt(1 / (a * a) + 1 / (b * b) + 1 / (c * c)) / kC; }

}  // namespace

TEST(Simulation, InitialStepIsTssfacTimesSmallestElementStep) {
  neckdyn::Simulation sim(model_of("plain", two_boxes("")));
  const double expected = 0.9 * box_step(0.01, 0.01, 0.001);  // the plate
  EXPECT_NEAR(sim.initial_dt(), expected, 1e-12 * expected);
  EXPECT_EQ(sim.initial_dt_element(), 1);  // Model::solids index of element 2
  EXPECT_DOUBLE_EQ(sim.added_mass(), 0.0);
  EXPECT_NEAR(sim.total_mass(), 1000.0 * (1e-6 + 1e-7), 1e-15);
}

// DT2MS < 0: the plate's density is raised so that its step equals TSSFAC*|DT2MS|; the cube, whose
// own step is larger, is left alone. Added mass = ((target / step)^2 - 1) rho V_plate.
TEST(Simulation, SelectiveMassScalingAddsMassToSlowElementsOnly) {
  neckdyn::Simulation sim(model_of("ms", two_boxes("*CONTROL_TIMESTEP\n0.0,0.9,0,0.0,-1.0e-4\n")));
  const double target = 0.9 * 1.0e-4;
  const double plate = 0.9 * box_step(0.01, 0.01, 0.001);
  ASSERT_LT(plate, target);
  ASSERT_GT(0.9 * box_step(0.01, 0.01, 0.01), target);
  const double added = ((target / plate) * (target / plate) - 1.0) * 1000.0 * 1e-7;
  EXPECT_NEAR(sim.added_mass(), added, 1e-12 * added);
  EXPECT_NEAR(sim.initial_dt(), target, 1e-12 * target);
  EXPECT_NEAR(sim.total_mass(), 1000.0 * (1e-6 + 1e-7), 1e-15);  // physical mass unchanged
  // The nodal masses carry it: the plate's nodes share rho V factor / 8 each.
  double sum = 0.0;
  for (double m : sim.mass()) sum += m;
  EXPECT_NEAR(sum, 1000.0 * (1e-6 + 1e-7) + added, 1e-12 * sum);
  for (int i = 0; i < 20; ++i) sim.step();
  // DT2MS < 0 is a floor (LS-DYNA: the minimum step permitted), not a cap. The plate was scaled
  // with the set-up step, which counts the linear bulk viscosity (Q2 = 0.06) as at edot <= 0:
  // dt = l / (c (0.06 + sqrt(1 + 0.06^2))) = l / (1.0618 c). At rest round-off makes edot either
  // sign, so the running step is the target or 1.0618 x the target (the q2 term off).
  const double ratio = sim.dt() / target, q2_off = 0.06 + std::sqrt(1.0 + 0.06 * 0.06);
  EXPECT_TRUE(std::fabs(ratio - 1.0) < 1e-9 || std::fabs(ratio - q2_off) < 1e-9) << "dt / target = " << ratio;
}

// *LOAD_BODY_Z with a constant 9.81 on a free cube: every node accelerates at -9.81 in z, and
// after n steps of the central-difference scheme the centre has fallen g t^2 / 2 exactly
// (constant acceleration is integrated exactly by the leapfrog scheme with a constant step).
TEST(Simulation, BodyLoadAcceleratesAFreeBodyDownwards) {
  neckdyn::Model m = model_of("grav", two_boxes("*DEFINE_CURVE\n1\n0.0,9.81\n1.0,9.81\n*LOAD_BODY_Z\n1\n"));
  neckdyn::Simulation sim(m);
  // The reference state carries round-off stresses of ~1e-14 E (J - 1 of order 1e-16 times K):
  // on these 0.1 g nodal masses that is ~1e-9 m/s^2, so 1e-8 m/s^2 (1e-9 g) is the resolution.
  for (double a : {sim.a()[2], sim.a()[3 * 10 + 2]}) EXPECT_NEAR(a, -9.81, 1e-8);
  for (int i = 0; i < 50; ++i) sim.step();
  const double t = sim.time();
  for (int n = 0; n < static_cast<int>(m.node_x.size()); ++n) {
    if (sim.mass()[n] == 0.0) continue;
    EXPECT_NEAR(sim.x()[3 * n + 2] - m.node_x[n][2], -0.5 * 9.81 * t * t, 1e-12) << "node " << m.node_ids[n];
  }
  // The velocity at t^n, v^{n-1/2} + dt/2 a^n, is formed when asked for: asked for at cycle 50,
  // then again after 7 cycles it was not, it is -g t at each (exact for constant acceleration).
  for (int n = 0; n < 8; ++n) EXPECT_NEAR(sim.v()[3 * n + 2], -9.81 * t, 1e-9) << "node " << m.node_ids[n];
  for (int i = 0; i < 7; ++i) sim.step();
  const double t2 = sim.time();
  ASSERT_GT(t2, t);
  for (int n = 0; n < 8; ++n) EXPECT_NEAR(sim.v()[3 * n + 2], -9.81 * t2, 1e-9) << "node " << m.node_ids[n];
}

// *SECTION_DISCRETE TDL: two free masses (1 and 2 kg) on a spring (k = 100 N/m), the first moving
// away at 1 m/s. Without the limit the stretch would peak at v sqrt(m_red/k) = 0.0816 m
// (m_red = 2/3 kg); with TDL = 0.05 the ends lock along the axis when the deflection reaches
// 0.05 (momentum-conserving: total momentum stays -1 kg m/s exactly), the relative kinetic
// energy at that moment is dissipated, and the pair then oscillates between -0.05 and +0.05.
TEST(Simulation, TensionDeflectionLimitStopsTheSpringAndConservesMomentum) {
  const std::string deck =
      "*KEYWORD\n*CONTROL_TERMINATION\n1.0\n*CONTROL_TIMESTEP\n0.0,0.05\n"
      "*NODE\n1,0,0,0\n2,1,0,0\n*PART\nspring\n1,1,1\n*SECTION_DISCRETE\n1,0\n0.0,0.05\n"
      "*MAT_SPRING_ELASTIC\n1,100.0\n*ELEMENT_DISCRETE\n1,1,1,2\n"
      "*ELEMENT_MASS\n1,1,1.0\n2,2,2.0\n*INITIAL_VELOCITY_NODE\n1,-1.0,0,0\n*END\n";
  neckdyn::Simulation sim(model_of("tdl", deck));
  double max_deflection = 0.0, min_deflection = 0.0, max_momentum_error = 0.0;
  bool stopped = false;
  while (!sim.finished()) {
    sim.step();
    const auto d = sim.discrete_result(0);
    const double deflection = d.length - 1.0;
    max_deflection = std::max(max_deflection, deflection);
    min_deflection = std::min(min_deflection, deflection);
    if (sim.energies().damping > 0.0) stopped = true;
    const double p = 1.0 * sim.v()[0] + 2.0 * sim.v()[3];
    max_momentum_error = std::max(max_momentum_error, std::fabs(p + 1.0));
  }
  EXPECT_TRUE(stopped);
  // The stop acts on the predicted position of the next step: the deflection may pass 0.05 by
  // at most the relative motion of one step (|dv| dt <= 1 m/s * 0.0041 s).
  const double dt = sim.dt();
  EXPECT_LE(max_deflection, 0.05 + 1.0 * dt);
  EXPECT_GE(max_deflection, 0.05 - 1.0 * dt);
  EXPECT_NEAR(min_deflection, -max_deflection, 0.02 * max_deflection);  // undamped afterwards
  EXPECT_LT(max_momentum_error, 1e-12);
  // Energy: 0.5 J = kinetic + spring + dissipated. The stop happens within one step, so the
  // bookkeeping of that step is first order: its error is bounded by the work the spring force
  // (at most k TDL = 5 N) can do over one step of relative motion (|v_rel| <= 1 m/s):
  // k TDL |v_rel| dt / E0.
  EXPECT_LT(std::fabs(sim.energies().energy_error), 100.0 * 0.05 * 1.0 * dt / 0.5);
}

// *CONSTRAINED_RIGID_BODIES: two rigid unit cubes (rho 1000, 1000 kg each, centres 2 m apart on
// x). IFLAG = 0: one body of 2000 kg with its centre midway; IFLAG = 1: the lead's 1000 kg and
// centre are kept.
TEST(Simulation, RigidBodyMergeIflag) {
  for (int iflag : {0, 1}) {
    const std::string deck =
        "*KEYWORD\n*CONTROL_TERMINATION\n1.0e-3\n*CONTROL_TIMESTEP\n1.0e-4\n"
        "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n8,0,1,1\n"
        "11,2,0,0\n12,3,0,0\n13,3,1,0\n14,2,1,0\n15,2,0,1\n16,3,0,1\n17,3,1,1\n18,2,1,1\n"
        "*PART\nlead\n1,1,1\n*PART\nconstrained\n2,1,1\n*SECTION_SOLID\n1,1\n"
        "*MAT_RIGID\n1,1000.0,1.0e9,0.3\n0,0,0\n"
        "*ELEMENT_SOLID\n1,1\n1,2,3,4,5,6,7,8\n2,2\n11,12,13,14,15,16,17,18\n"
        "*CONSTRAINED_RIGID_BODIES\n1,2," + std::to_string(iflag) + "\n*END\n";
    neckdyn::Simulation sim(model_of("merge" + std::to_string(iflag), deck));
    ASSERT_EQ(sim.rigid_body_count(), 1);
    const auto b = sim.rigid_body_result(0);
    EXPECT_EQ(b.id, 1);
    EXPECT_NEAR(b.mass, iflag == 0 ? 2000.0 : 1000.0, 1e-9);
    EXPECT_NEAR(b.x[0], iflag == 0 ? 1.5 : 0.5, 1e-12);
    EXPECT_NEAR(b.x[1], 0.5, 1e-12);
    EXPECT_NEAR(b.x[2], 0.5, 1e-12);
  }
}

// DT2MS < 0 during the run (LS-DYNA re-evaluates the scaling every cycle): a free 10 mm cube
// (the one of two_boxes) squeezed by its initial velocity field (x faces at +-0.5 m/s) and
// drifting at u0 = 0.2 m/s in y, TSSFAC 0.1 (about 30 steps per vibration period). Its step at
// rest, TSSFAC l/c = 0.1 x 1.5735e-4 s, is above the target 0.1 x 1.5e-4; compression (shorter
// length, bulk viscosity) brings it below. With scaling no step is below the target, mass is
// added and moves with its nodes: the momentum is (0, (M + added) u0, 0) exactly (the field is
// symmetric, all nodes get the same mass), and the energy balance holds with the added mass's
// kinetic energy counted as external work. Without scaling the step falls below the target.
namespace {
std::string squeezed_cube(const std::string& timestep) {
  std::string s = "*KEYWORD\n*CONTROL_TERMINATION\n2.0e-3\n" + timestep +
                  "*PART\ncube\n1,1,1\n*SECTION_SOLID\n1,1\n*MAT_ELASTIC\n1,1000.0,1.0e6,0.3\n*NODE\n"
                  "1,0,0,0\n2,0.01,0,0\n3,0.01,0.01,0\n4,0,0.01,0\n5,0,0,0.01\n6,0.01,0,0.01\n"
                  "7,0.01,0.01,0.01\n8,0,0.01,0.01\n*ELEMENT_SOLID\n1,1\n1,2,3,4,5,6,7,8\n"
                  "*INITIAL_VELOCITY_NODE\n";
  for (int n : {1, 4, 5, 8}) s += std::to_string(n) + ",0.5,0.2,0\n";
  for (int n : {2, 3, 6, 7}) s += std::to_string(n) + ",-0.5,0.2,0\n";
  return s + "*END\n";
}
}  // namespace

TEST(Simulation, SelectiveMassScalingDuringTheRunKeepsTheStepAndTheMomentum) {
  const double target = 0.1 * 1.5e-4, M = 1000.0 * 1e-6, u0 = 0.2;
  ASSERT_GT(0.1 * box_step(0.01, 0.01, 0.01), target);
  neckdyn::Simulation sim(model_of("ms_run", squeezed_cube("*CONTROL_TIMESTEP\n0.0,0.1,0,0.0,-1.5e-4\n")));
  double worst_p = 0.0, worst_e = 0.0;
  while (!sim.finished()) {
    sim.step();
    EXPECT_GE(sim.dt(), target * (1 - 1e-12));
    double p[3] = {0, 0, 0};
    for (size_t i = 0; i < sim.mass().size(); ++i)
      for (int d = 0; d < 3; ++d) p[d] += sim.mass()[i] * sim.v()[3 * i + d];
    const double P = (M + sim.added_mass()) * u0;
    worst_p = std::max({worst_p, std::fabs(p[0]) / P, std::fabs(p[1] - P) / P, std::fabs(p[2]) / P});
    worst_e = std::max(worst_e, std::fabs(sim.energies().energy_error));
  }
  std::printf("squeezed cube, DT2MS -1.5e-4: added mass %.4g kg (%.2f %% of %.4g), momentum error %.2e, "
              "energy error max %.2e\n", sim.added_mass(), 100 * sim.added_mass() / M, M, worst_p, worst_e);
  EXPECT_GT(sim.added_mass(), 0.0);
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_e, 1e-2);

  neckdyn::Simulation plain(model_of("ms_run_off", squeezed_cube("*CONTROL_TIMESTEP\n0.0,0.1\n")));
  double dt_min = plain.initial_dt();
  while (!plain.finished()) {
    plain.step();
    dt_min = std::min(dt_min, plain.dt());
  }
  EXPECT_LT(dt_min, target);  // the scaling above had work to do
}

// The element pass is one parallel loop over the blocks of all batches (parts), from 1 024 solids
// in the model: a block of 16 x 10 x 8 = 1 280 elements in three parts of at most 480 (each part
// a batch below the old per-batch threshold), two ELFORM 1 and one ELFORM 2 (units of unequal
// cost), Ogden material, a non-uniform initial velocity field. 1 and 2 threads must give bitwise
// identical positions, velocities, element stresses and steps.
namespace {
std::string three_part_block() {
  const int nx = 16, ny = 10, nz = 8;
  const double h = 0.002;
  auto nid = [&](int i, int j, int k) { return 1 + i + (nx + 1) * (j + (ny + 1) * k); };
  std::string s = "*KEYWORD\n*CONTROL_TERMINATION\n1.0\n";
  s += "*MAT_OGDEN_RUBBER\n1,1060.0,0.49,0\n28643.0,172000.0\n12.0,0.5\n";
  s += "*SECTION_SOLID\n1,1\n*SECTION_SOLID\n2,2\n";
  for (int p = 1; p <= 3; ++p)
    s += "*PART\npart " + std::to_string(p) + "\n" + std::to_string(p) + "," + (p == 3 ? "2" : "1") + ",1\n";
  s += "*NODE\n";
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        s += std::to_string(nid(i, j, k)) + "," + std::to_string(i * h) + "," + std::to_string(j * h) + "," +
             std::to_string(k * h) + "\n";
  s += "*ELEMENT_SOLID\n";
  int eid = 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int part = i < 6 ? 1 : (i < 11 ? 2 : 3);
        s += std::to_string(eid++) + "," + std::to_string(part) + "\n";
        const int n[8] = {nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
                          nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1)};
        for (int a = 0; a < 8; ++a) s += std::to_string(n[a]) + (a < 7 ? "," : "\n");
      }
  s += "*INITIAL_VELOCITY_NODE\n";
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int n = nid(i, j, k);
        s += std::to_string(n) + "," + std::to_string(-0.3 * i + 0.2 * std::sin(1.3 * n)) + "," +
             std::to_string(0.1 * std::cos(0.7 * n)) + "," + std::to_string(0.05 * k) + "\n";
      }
  return s + "*END\n";
}
}  // namespace

TEST(Simulation, ElementPassOverManySmallPartsIsThreadCountIndependent) {
  const neckdyn::Model m = model_of("three_parts", three_part_block());
  ASSERT_EQ(m.solids.size(), 1280u);
  neckdyn::SimulationOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  neckdyn::Simulation a(m, o1);
  for (int i = 0; i < 30; ++i) a.step();
  const std::vector<double> xa = a.x(), va = a.v();
  const double dta = a.dt();
  std::vector<neckdyn::Simulation::ElementResult> ra;
  for (int e = 0; e < 1280; ++e) ra.push_back(a.element_result(e));
  neckdyn::Simulation b(m, o2);
  for (int i = 0; i < 30; ++i) b.step();
  EXPECT_EQ(b.dt(), dta);
  EXPECT_TRUE(b.x() == xa);
  EXPECT_TRUE(b.v() == va);
  for (int e = 0; e < 1280; ++e) {
    const auto r = b.element_result(e);
    for (int c = 0; c < 6; ++c) ASSERT_EQ(r.stress[c], ra[e].stress[c]) << "element " << e;
    ASSERT_EQ(r.energy_density, ra[e].energy_density) << "element " << e;
  }
  // the motion is not trivial: the block deforms
  double max_dx = 0.0;
  for (size_t k = 0; k < xa.size(); ++k) max_dx = std::max(max_dx, std::fabs(xa[k] - m.node_x[k / 3][k % 3]));
  EXPECT_GT(max_dx, 1e-6);
}

// On several threads the last thread computes the discrete elements before its share of the
// solid units, and the split of the units among the threads moves from cycle to cycle with the
// measured busy times. Neither may change a number: the three-part block with 40 springs and
// dampers across it (a stiff and a soft spring law, so their steps differ), on 1, 2 and 3
// threads, must give bitwise identical positions, velocities, steps and spring forces.
TEST(Simulation, DiscretesBesideTheElementPassAreThreadCountIndependent) {
  std::string deck = three_part_block();
  deck.resize(deck.size() - std::string("*END\n").size());
  deck += "*PART\nsprings\n4,4,4\n*SECTION_DISCRETE\n4,0\n0.0,0.0\n*MAT_SPRING_ELASTIC\n4,50.0\n"
          "*PART\ndampers\n5,5,5\n*SECTION_DISCRETE\n5,0\n0.0,0.0\n*MAT_DAMPER_VISCOUS\n5,0.002\n"
          "*ELEMENT_DISCRETE\n";
  const int nnodes = 17 * 11 * 9;
  for (int e = 0; e < 40; ++e) {
    const int n1 = 1 + (37 * e) % nnodes, n2 = 1 + (37 * e + 611) % nnodes;
    deck += std::to_string(1000 + e) + "," + (e % 2 == 0 ? "4" : "5") + "," + std::to_string(n1) + "," +
            std::to_string(n2) + "\n";
  }
  deck += "*END\n";
  const neckdyn::Model m = model_of("three_parts_springs", deck);
  ASSERT_EQ(m.solids.size(), 1280u);
  ASSERT_EQ(m.discretes.size(), 40u);
  struct Run {
    std::vector<double> x, v, dts, forces;
  };
  auto run = [&](int threads) {
    neckdyn::SimulationOptions o;
    o.threads = threads;
    neckdyn::Simulation sim(m, o);
    Run r;
    for (int i = 0; i < 60; ++i) {
      sim.step();
      r.dts.push_back(sim.dt());
    }
    r.x = sim.x();
    r.v = sim.v();
    for (int e = 0; e < 40; ++e) r.forces.push_back(sim.discrete_result(e).force);
    return r;
  };
  const Run a = run(1);
  for (int threads : {2, 3}) {
    const Run b = run(threads);
    EXPECT_TRUE(b.dts == a.dts) << threads << " threads";
    EXPECT_TRUE(b.x == a.x) << threads << " threads";
    EXPECT_TRUE(b.v == a.v) << threads << " threads";
    EXPECT_TRUE(b.forces == a.forces) << threads << " threads";
  }
  // the springs carry load
  double max_f = 0.0;
  for (double f : a.forces) max_f = std::max(max_f, std::fabs(f));
  EXPECT_GT(max_f, 1e-6);
}
