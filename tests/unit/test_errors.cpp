// The error channels (include/neckdyn/errors.hpp): NECKDYN_ASSERT names its file and line; a
// failing solid element reaches the caller as data (batch, element, Model::solids index, kind),
// at set-up (SetupError) and in the run (SolverError).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "neckdyn/deck/reader.hpp"
#include "neckdyn/errors.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace fs = std::filesystem;
using neckdyn::ElementFailureKind;

namespace {

neckdyn::Model model_of(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("neckdyn_errors_" + name + ".k");
  std::ofstream(p) << text;
  return neckdyn::read_deck(p.string());
}

// Two 10 mm cubes of one part (one batch, elements in deck order), E = 1e6 Pa, rho = 1000;
// `second` is the connectivity of element 2, `extra` more keywords.
std::string two_cubes(const std::string& second, const std::string& extra) {
  return "*KEYWORD\n*CONTROL_TERMINATION\n1.0e-3\n" + extra +
         "*PART\ncubes\n1,1,1\n*SECTION_SOLID\n1,1\n*MAT_ELASTIC\n1,1000.0,1.0e6,0.3\n*NODE\n"
         "1,0,0,0\n2,0.01,0,0\n3,0.01,0.01,0\n4,0,0.01,0\n5,0,0,0.01\n6,0.01,0,0.01\n7,0.01,0.01,0.01\n"
         "8,0,0.01,0.01\n"
         "11,0.1,0,0\n12,0.11,0,0\n13,0.11,0.01,0\n14,0.1,0.01,0\n15,0.1,0,0.01\n16,0.11,0,0.01\n"
         "17,0.11,0.01,0.01\n18,0.1,0.01,0.01\n"
         "*ELEMENT_SOLID\n1,1\n1,2,3,4,5,6,7,8\n2,1\n" +
         second + "\n*END\n";
}

int throw_line = 0;
void check_positive(double v) {
  throw_line = __LINE__ + 1;
  NECKDYN_ASSERT(v > 0, "v = " + std::to_string(v));
}

}  // namespace

TEST(Errors, AssertPassesWhenTheConditionHolds) { EXPECT_NO_THROW(check_positive(1.0)); }

TEST(Errors, AssertNamesFileLineConditionAndMessage) {
  try {
    check_positive(-2.0);
    FAIL() << "no exception";
  } catch (const neckdyn::InternalError& e) {
    const std::string expected = std::string(__FILE__) + ":" + std::to_string(throw_line) +
                                 ": internal error: v > 0: v = " + std::to_string(-2.0);
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

// Element 2 with its bottom and top faces swapped: negative reference volume. The failure is
// batch 0 (the only batch), its element 1, Model::solids index 1.
TEST(Errors, InvertedReferenceElementIsASetupErrorWithTheElement) {
  const neckdyn::Model m = model_of("setup", two_cubes("15,16,17,18,11,12,13,14", ""));
  try {
    neckdyn::Simulation sim(m);
    FAIL() << "no exception";
  } catch (const neckdyn::SetupError& e) {
    ASSERT_TRUE(e.element_failure().has_value()) << e.what();
    const neckdyn::ElementFailure& f = *e.element_failure();
    EXPECT_EQ(f.batch, 0);
    EXPECT_EQ(f.element, 1);
    EXPECT_EQ(f.solid, 1);
    EXPECT_EQ(f.kind, ElementFailureKind::ReferenceVolume);
    EXPECT_EQ(m.solids[f.solid].id, 2);
  }
}

// The top face of cube 1 moves down at 1000 m/s: with the step of a 10 mm cube (about 0.14 ms,
// c = 36.7 m/s) it passes the bottom face within the first cycle, so the first force pass after
// it finds a zero or negative Jacobian in element 1 (batch 0, element 0, solid 0); cube 2 is at
// rest.
TEST(Errors, ElementInvertedInTheRunIsASolverErrorWithTheElement) {
  std::string v = "*INITIAL_VELOCITY_NODE\n";
  for (int n = 5; n <= 8; ++n) v += std::to_string(n) + ",0,0,-1000.0\n";
  const neckdyn::Model m = model_of("run", two_cubes("11,12,13,14,15,16,17,18", v));
  neckdyn::Simulation sim(m);
  try {
    for (int i = 0; i < 10; ++i) sim.step();
    FAIL() << "no exception";
  } catch (const neckdyn::SolverError& e) {
    ASSERT_TRUE(e.element_failure().has_value()) << e.what();
    const neckdyn::ElementFailure& f = *e.element_failure();
    EXPECT_EQ(f.batch, 0);
    EXPECT_EQ(f.element, 0);
    EXPECT_EQ(f.solid, 0);
    EXPECT_EQ(f.kind, ElementFailureKind::NegativeVolume);
  }
}

// The same inverted element in a *MAT_RIGID part: the rigid body's volume batch is not one of
// the solver's batches (batch -1); the element is still named by its Model::solids index.
TEST(Errors, InvertedRigidElementIsASetupErrorWithTheElement) {
  std::string deck = two_cubes("15,16,17,18,11,12,13,14", "");
  const std::string elastic = "*MAT_ELASTIC\n1,1000.0,1.0e6,0.3\n";
  deck.replace(deck.find(elastic), elastic.size(), "*MAT_RIGID\n1,1000.0,1.0e9,0.3\n0,0,0\n");
  const neckdyn::Model m = model_of("rigid", deck);
  try {
    neckdyn::Simulation sim(m);
    FAIL() << "no exception";
  } catch (const neckdyn::SetupError& e) {
    ASSERT_TRUE(e.element_failure().has_value()) << e.what();
    const neckdyn::ElementFailure& f = *e.element_failure();
    EXPECT_EQ(f.batch, -1);
    EXPECT_EQ(f.element, 1);
    EXPECT_EQ(f.solid, 1);
    EXPECT_EQ(f.kind, ElementFailureKind::ReferenceVolume);
  }
}
