// The muscle generator (src/neck/muscles*.cpp, docs/model/muscles.md): the real tables, the
// generated Hill / passive / damper cards read back through the deck reader and run in a tiny deck,
// and the table errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "muscle_model.hpp"
#include "muscles_springs.hpp"
#include "neckdyn/deck/reader.hpp"
#include "neckdyn/materials/discrete.hpp"
#include "neckdyn/model/model.hpp"
#include "neckdyn/neck/builder.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace fs = std::filesystem;
using namespace neckdyn;
using namespace neckdyn::neck;

namespace {

const fs::path kRoot = NECKDYN_SOURCE_DIR;
const fs::path kBad = fs::path(NECKDYN_TEST_DIR) / "data" / "neck_bad";

// The KTH targets of the model specification: name, target mass (g), target length (mm); then the three muscles
// without a solid. PCSA (cm2): the specification's figures; where it gives none, the data-file sum
// named in materials/muscles.csv (Barrett 2016 per-fascicle sums, AMMR multifidus), re-added here
// from NECK_DATA.md §2.2 / §2.3 by hand.
struct Expected {
  const char* name;
  double mass_g, length_mm, pcsa_cm2;
};
const Expected kExpected[25] = {
    {"rectus_capitis_posterior_major", 4.44, 61, 3 * 0.56},   // Barrett 3 x 0.56
    {"obliquus_capitis_superior", 1.86, 51, 1.0},             // KTH list
    {"obliquus_capitis_inferior", 3.45, 51, 1.95},            // Barrett
    {"rectus_capitis_posterior_minor", 1.66, 33, 1.0},        // KTH list
    {"semispinalis_capitis", 57.2, 285, 8.6},                 // KTH list
    {"semispinalis_cervicis", 24.2, 200, 6 * 0.51},           // Barrett 6 x 0.51
    {"longissimus_capitis", 16.6, 237, 2.5},                  // KTH list
    {"iliocostalis_cervicis", 4.8, 150, 4 * 0.26},            // Barrett 4 x 0.26
    {"multifidus", 55, 440, 6 * 0.15 + 2 * 0.20 + 2 * 0.40 + 1.10 + 1.30},  // AMMR
    {"splenius_capitis", 36.0, 260, 4.5},                     // KTH list
    {"splenius_cervicis", 17.0, 290, 2 * 0.715},              // Barrett 2 x 0.715
    {"levator_scapulae", 49, 160, 3.1},                       // KTH list
    {"trapezius", 226, 591, 13.7},                            // KTH list
    {"rectus_capitis_anterior", 0.66, 33, 0.88},              // Barrett
    {"rectus_capitis_lateralis", 1.1, 29, 0.9},               // KTH list
    {"longus_colli", 10.5, 188, 1.4},                         // KTH list
    {"longus_capitis", 9.0, 115, 1.7},                        // KTH list
    {"scalenus_anterior", 8.4, 115, 3 * 0.6267},              // Barrett 3 x 0.6267
    {"scalenus_medius", 14.7, 139, 4.3},                      // KTH list
    {"scalenus_posterior", 6.9, 84, 3 * 0.35},                // Barrett 3 x 0.35
    {"sternocleidomastoid", 53.8, 229, 4.9},                  // KTH list
    {"infrahyoid", 14.9, 105, 1.3},                           // KTH list
    {"interspinales", 0, 0, 1.0},                             // KTH list
    {"longissimus_cervicis", 0, 0, 4 * 0.3725},               // Barrett 4 x 0.3725
    {"suprahyoid", 0, 0, 1.0},                                // KTH list
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("neckdyn_muscles_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const Muscle& muscle(const std::vector<Muscle>& all, const std::string& name, int side) {
  for (const Muscle& m : all)
    if (m.name == name && m.side == side) return m;
  throw std::runtime_error("no muscle " + name);
}

// A tiny deck: the generated materials (Hill + DMM), an activation curve 1.0 for every key, two
// fixed nodes 0.05 m apart (with masses) joined by one element of part `pid` with scale S = 1.
std::string tiny_deck(int64_t pid, double length) {
  std::string d = "*KEYWORD\n*CONTROL_TERMINATION\n1.0e-4\n*SECTION_DISCRETE\n3,0\n0.0,0.0\n";
  for (int k = 1; k <= 50; ++k)
    d += "*DEFINE_CURVE\n" + std::to_string(ids::activation_curve(k)) + "\n0.0,1.0\n1.0,1.0\n";
  d += "*INCLUDE\nhill.k\n*INCLUDE\ndmm.k\n";
  d += "*NODE\n1,0.0,0.0,0.0,7\n2," + std::to_string(length) + ",0.0,0.0,7\n";
  d += "*ELEMENT_MASS\n1,1,1.0\n2,2,1.0\n";
  d += "*PART\ntest\n" + std::to_string(pid) + ",3," + std::to_string(pid) + "\n";
  d += "*ELEMENT_DISCRETE\n1," + std::to_string(pid) + ",1,2\n*END\n";
  return d;
}

// Writes the generated material decks and the tiny deck into a temp folder; returns the deck path.
fs::path write_tiny(const std::string& name, int64_t pid, double length) {
  const std::vector<Muscle> all = read_muscles(kRoot);
  DeckWriter hill, dmm;
  springs::emit_hill_materials(all, hill);
  springs::emit_dmm_materials(all, dmm);
  const fs::path dir = temp_dir(name);
  std::ofstream(dir / "hill.k") << hill.text() << "*END\n";
  std::ofstream(dir / "dmm.k") << dmm.text() << "*END\n";
  std::ofstream(dir / "tiny.k") << tiny_deck(pid, length);
  return dir / "tiny.k";
}

const Material& material(const Model& m, int64_t id) {
  for (const Material& mat : m.materials)
    if (mat.id == id) return mat;
  throw std::runtime_error("no material " + std::to_string(id));
}
const Curve& curve(const Model& m, int64_t id) {
  for (const Curve& c : m.curves)
    if (c.id == id) return c;
  throw std::runtime_error("no curve " + std::to_string(id));
}

void expect_error(const std::string& dir, const std::string& where, const std::string& what) {
  try {
    (void)read_muscles(kBad / dir);
    ADD_FAILURE() << dir << ": no error";
  } catch (const BuildError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

}  // namespace

// The tables: 25 muscles x 2 sides in key order, the KTH names and targets, valid bones,
// left = mirror image of right.
TEST(NeckMuscles, TablesHold25MusclesOnBothSidesMirrored) {
  const std::vector<Muscle> all = read_muscles(kRoot);
  ASSERT_EQ(all.size(), 50u);
  for (size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].key(), static_cast<int>(i) + 1) << all[i].name;
  for (int m = 1; m <= 25; ++m) {
    const Muscle& left = all[2 * (m - 1)];
    const Muscle& right = all[2 * (m - 1) + 1];
    const Expected& e = kExpected[m - 1];
    EXPECT_EQ(right.name, e.name);
    EXPECT_EQ(left.side, 0);
    EXPECT_EQ(right.side, 1);
    EXPECT_EQ(right.cmm_solid, e.mass_g > 0) << e.name;
    EXPECT_DOUBLE_EQ(right.target_mass_g, e.mass_g) << e.name;
    EXPECT_DOUBLE_EQ(right.target_length_mm, e.length_mm) << e.name;
    EXPECT_NEAR(right.pcsa_cm2, e.pcsa_cm2, 0.006) << e.name;  // the table rounds to 0.01 cm2
    ASSERT_EQ(left.fascicles.size(), right.fascicles.size());
    double share = 0.0;
    for (size_t f = 0; f < right.fascicles.size(); ++f) {
      const Fascicle& r = right.fascicles[f];
      const Fascicle& l = left.fascicles[f];
      share += r.share;
      ASSERT_EQ(r.points.size(), l.points.size());
      EXPECT_GE(r.points.size(), 2u);
      EXPECT_EQ(r.bone, l.bone);
      for (size_t p = 0; p < r.points.size(); ++p) {
        EXPECT_GE(r.bone[p], 0) << e.name << " " << r.name << " point " << p;
        EXPECT_LT(r.bone[p], ids::kBones);
        EXPECT_EQ(l.points[p][0], r.points[p][0]);
        EXPECT_EQ(l.points[p][1], -r.points[p][1]);
        EXPECT_EQ(l.points[p][2], r.points[p][2]);
        // The right side is y <= 0 (right of the midline, to 3 mm for the spinous processes).
        EXPECT_LE(r.points[p][1], 0.0) << e.name << " " << r.name;
      }
    }
    EXPECT_NEAR(share, 1.0, 2e-3) << e.name;
    EXPECT_DOUBLE_EQ(left.path_length(), right.path_length());
  }
}

// Muscle length = sum of the fascicles' polyline lengths: within 10 % of the KTH target. A
// hand-checked value: the obliquus capitis inferior is HYOID's single line, C2 (-0.0769, 0.4457,
// 0.0055) to C1 (-0.0461, 0.4734, 0.0379) in the OpenSim frame: sqrt(30.8^2 + 27.7^2 + 32.4^2) mm.
TEST(NeckMuscles, LengthsAreWithinTenPercentOfTheKthTargets) {
  const std::vector<Muscle> all = read_muscles(kRoot);
  for (const Muscle& m : all) {
    if (!m.cmm_solid) continue;
    const double len_mm = 1e3 * m.path_length();
    EXPECT_NEAR(len_mm, m.target_length_mm, 0.10 * m.target_length_mm) << m.name;
  }
  const double oci = std::sqrt(30.8 * 30.8 + 27.7 * 27.7 + 32.4 * 32.4);
  EXPECT_NEAR(1e3 * muscle(all, "obliquus_capitis_inferior", 1).path_length(), oci, 0.01);
}

// The generated Hill materials read back through the deck reader: FMAX = PCSA x 0.5 MPa.
TEST(NeckMuscles, HillFmaxIsPcsaTimesSpecificTension) {
  const fs::path deck = write_tiny("fmax", ids::muscle_hill_pid(1), 0.05);
  const Model model = read_deck(deck.string());
  const std::vector<Muscle> all = read_muscles(kRoot);
  for (const Muscle& m : all) {
    const Material& mat = material(model, ids::muscle_hill_pid(m.key()));
    const auto* s15 = std::get_if<MatSpringMuscle>(&mat.data);
    ASSERT_NE(s15, nullptr) << m.name;
    const double pcsa = kExpected[m.index - 1].pcsa_cm2 * 1e-4;  // m2
    EXPECT_NEAR(s15->fmax, pcsa * 0.5e6, 0.006e-4 * 0.5e6) << m.name;
    EXPECT_EQ(s15->l0, 0.0);
    EXPECT_GT(s15->fpe, 0.0);  // no passive part in the Hill springs
    ASSERT_GE(s15->a_curve, 0);
    EXPECT_EQ(model.curves[s15->a_curve].id, 5000 + m.key());
  }
}

// One Hill spring of the right sternocleidomastoid (key 42), both ends held at the initial length,
// activation 1: the force is FMAX = 4.9 cm2 x 50 N/cm2 = 245 N (f_TL(1) = f_TV(0) = 1); with
// --set SPECT=350000 it is 4.9 x 35 = 171.5 N.
TEST(NeckMuscles, HillSpringHeldAtL0GivesFmax) {
  const int k = ids::muscle_key(21, 1);
  ASSERT_EQ(k, 42);
  const fs::path deck = write_tiny("hill", ids::muscle_hill_pid(k), 0.05);
  {
    Simulation sim(read_deck(deck.string()));
    sim.step();
    sim.step();
    EXPECT_NEAR(sim.discrete_result(0).force, 245.0, 1e-9 * 245.0);
    EXPECT_NEAR(sim.discrete_result(0).activation, 1.0, 1e-12);
  }
  ReadOptions o;
  o.parameter_overrides = {{"SPECT", "350000.0"}};
  Simulation sim(read_deck(deck.string(), o));
  sim.step();
  EXPECT_NEAR(sim.discrete_result(0).force, 171.5, 1e-9 * 171.5);
}

// The passive spring of the right sternocleidomastoid (A = 4.9 cm2): at 6 % strain
// F = A 0.5 MPa 0.06 = 14.7 N; at 20 %: A (0.5 MPa 0.12 + 1.8 MPa 0.08) = 99.96 N; none in
// compression. Evaluated through the deck reader's material and the S15 law; PSCALE = 2 doubles it.
TEST(NeckMuscles, PassiveSpringIsBilinearInStrain) {
  const int k = ids::muscle_key(21, 1);
  const fs::path deck = write_tiny("passive", ids::muscle_passive_pid(k), 0.05);
  for (double pscale : {1.0, 2.0}) {
    ReadOptions o;
    if (pscale != 1.0) o.parameter_overrides = {{"PSCALE", "2.0"}};
    const Model model = read_deck(deck.string(), o);
    const auto& mat = std::get<MatSpringMuscle>(material(model, ids::muscle_passive_pid(k)).data);
    ASSERT_GE(mat.fpe_curve, 0);
    discrete::SpringMuscle law;
    law.fmax = mat.fmax;
    law.passive = discrete::PassiveForce::Curve;
    law.fpe = &model.curves[mat.fpe_curve];
    law.a = mat.a;
    ASSERT_EQ(mat.a, 0.0);      // passive: no activation
    ASSERT_LT(mat.a_curve, 0);
    const double l0 = 0.1145;
    const auto force = [&](double strain) {
      discrete::DiscreteState s;
      return discrete::update(law, s, {l0 * (1 + strain), l0, 0.0, 0.0, 0.0}).force;
    };
    EXPECT_NEAR(force(0.06), pscale * 4.9e-4 * 0.5e6 * 0.06, 1e-9);
    EXPECT_NEAR(force(0.20), pscale * 4.9e-4 * (0.5e6 * 0.12 + 1.8e6 * 0.08), 1e-8);
    EXPECT_NEAR(force(0.20), pscale * 99.96, 1e-8);
    EXPECT_EQ(force(-0.05), 0.0);
  }
}

// The damper of a sternocleidomastoid element: for a small rate the force is
// eta A_el v / l0 with eta = 1e4 Pa s (docs/model/muscles.md), A_el = share x PCSA.
TEST(NeckMuscles, DamperForceIsEtaTimesAreaTimesStrainRate) {
  const int k = ids::muscle_key(21, 1);
  const std::vector<Muscle> all = read_muscles(kRoot);
  const Muscle& scm = muscle(all, "sternocleidomastoid", 1);
  const springs::SpringLayout L = springs::layout(scm);
  ASSERT_EQ(L.elements.size(), 2u);
  const fs::path deck = write_tiny("damper", ids::muscle_damper_pid(k), 0.05);
  const Model model = read_deck(deck.string());
  const auto& mat = std::get<MatDamperNonlinearViscous>(material(model, ids::muscle_damper_pid(k)).data);
  discrete::DamperNonlinearViscous law{&model.curves[mat.lcdr]};
  for (const auto& el : L.elements) {
    const double S = el.share * L.mean_length / el.length0;  // what the mesh writes (checked below)
    discrete::DiscreteState s;
    const double v = 0.01;  // m/s, well below saturation (5 L/s ~ 0.57 m/s)
    const double f = S * discrete::update(law, s, {el.length0, el.length0, v, 0.0, 0.0}).force;
    EXPECT_NEAR(f, 1.0e4 * 4.9e-4 * v / el.length0, 1e-9);
  }
  // The DMM mesh writes that S on the damper elements.
  DeckWriter w;
  springs::emit_dmm_mesh({scm}, w);
  const std::string text = w.text();
  EXPECT_NE(text.find(fmt::format("{:>16.9e}", L.elements[0].share * L.mean_length / L.elements[0].length0)),
            std::string::npos);
}

// Spring nodes sit on the path points, are tied to their bones with IFLAG 1, and the elements
// follow the path in series; the counts are n_series per fascicle (less segments inside one bone).
TEST(NeckMuscles, HillMeshTiesEveryNodeToItsBone) {
  const std::vector<Muscle> all = read_muscles(kRoot);
  const Muscle& scm = muscle(all, "sternocleidomastoid", 1);
  const springs::SpringLayout L = springs::layout(scm);
  ASSERT_EQ(L.nodes.size(), 3u);  // one fascicle, 2 springs in series
  EXPECT_EQ(L.nodes[0].id, 42LL * 100000 + 90000);
  EXPECT_EQ(L.nodes[0].bone, 8);  // sternum: T1 with the shoulder girdle
  EXPECT_EQ(L.nodes[2].bone, 0);  // mastoid: skull
  EXPECT_EQ(L.elements[0].n2, L.elements[1].n1);
  EXPECT_NEAR(L.elements[0].length0 + L.elements[1].length0, 0.229, 0.0005);
  DeckWriter w;
  springs::emit_hill_mesh({scm}, w);
  const std::string t = w.text();
  // Sets 42 x 100 + 50 + bone: skull (part 1), C4 (part 5), T1 (part 9), each with IFLAG 1.
  for (const char* row : {"         1      4250         1\n", "         5      4254         1\n",
                          "         9      4258         1\n"})
    EXPECT_NE(t.find(row), std::string::npos) << row << t;
  // The iliocostalis' first segment lies inside T1 (rib origin and HYOID's rib via point): no spring.
  const springs::SpringLayout ic = springs::layout(muscle(all, "iliocostalis_cervicis", 1));
  EXPECT_EQ(ic.nodes.size(), 3u);
  EXPECT_EQ(ic.elements.size(), 1u);
}

// Same tables, same bytes.
TEST(NeckMuscles, OutputIsDeterministic) {
  const std::vector<Muscle> all = read_muscles(kRoot);
  DeckWriter a, b;
  springs::emit_hill_mesh(all, a);
  springs::emit_hill_mesh(read_muscles(kRoot), b);
  EXPECT_EQ(a.text(), b.text());
}

// Errors in the tables name file:line and the column.
TEST(NeckMuscles, TableErrorsNameFileLineAndColumn) {
  expect_error("bad_bone", "muscle_paths.csv:3: column bone", "'C8' is not a bone");
  expect_error("bad_pcsa", "muscles.csv:4: column pcsa_cm2", "'1.2.3' is not a number");
  expect_error("bad_points", "muscle_paths.csv:4: column point", "needs 3");
  expect_error("bad_share", "muscle_paths.csv:4: column share", "differs");
}
