// Neck-model outputs of `neckdyn run` (docs/outputs.md): kinematics.csv and muscles.csv from the
// $NECKDYN directives, end to end (deck reader -> solver -> run folder), against closed-form
// values: prescribed rigid motions, a free rotation, a linear occipital-condyle joint, and a
// kinematically driven muscle column.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "run_folder.hpp"
#include "neckdyn/deck/reader.hpp"
#include "neckdyn/run/run.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kDecks = fs::path(NECKDYN_TEST_DIR) / "decks" / "good" / "neck";
constexpr double kG = 9.80665;
constexpr double kDeg = 180.0 / M_PI;

struct Csv {
  std::string header;
  std::vector<std::vector<std::string>> rows;
  double num(size_t r, size_t c) const { return std::stod(rows.at(r).at(c)); }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::getline(in, c.header);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    c.rows.push_back(f);
  }
  return c;
}

fs::path run(const fs::path& deck, const std::string& name) { return ver::run_into_temp(deck, "neckdyn_neck_" + name); }

const char* kKinHeader =
    "time_ms,head_rot_y_deg,t1_rot_y_deg,head_rot_rel_t1_deg,head_x_rel_t1_mm,head_y_rel_t1_mm,"
    "head_z_rel_t1_mm,head_ax_g,head_ay_g,head_az_g,head_alpha_y_rad_s2,occ_fx_n,occ_fz_n,occ_my_nm,t1_ax_g,"
    "t1_az_g";

}  // namespace

// The directives land in Model::neck (case-insensitive words, ids resolved to indices).
TEST(NeckDirectives, AreStoredInTheModel) {
  const neckdyn::Model m = neckdyn::read_deck((kDecks / "kinematics_prescribed.k").string());
  EXPECT_EQ(m.neck.head_part, m.find_part(2));
  EXPECT_EQ(m.neck.t1_part, m.find_part(1));
  ASSERT_GE(m.neck.t1_origin_node, 0);
  EXPECT_EQ(m.node_ids[m.neck.t1_origin_node], 7);
  EXPECT_EQ(m.neck.kinematics_dt, 0.001);
  EXPECT_EQ(m.neck.occ_joint, -1);
  EXPECT_TRUE(m.neck.muscles.empty());

  const neckdyn::Model j = neckdyn::read_deck((kDecks / "occ_joint_head_node2.k").string());
  EXPECT_EQ(j.neck.occ_joint, 0);  // read from the include file
  EXPECT_EQ(j.neck.head_loc.file.find("occ_joint_common.inc") != std::string::npos, true);
  EXPECT_EQ(j.neck.head_loc.line, 3);

  const neckdyn::Model mu = neckdyn::read_deck((kDecks / "muscles.k").string());
  ASSERT_EQ(mu.neck.muscles.size(), 3u);
  EXPECT_EQ(mu.neck.muscles[0].part, mu.find_part(10));
  EXPECT_EQ(mu.neck.muscles[0].name, "sternocleidomastoid");
  EXPECT_EQ(mu.neck.muscles[0].side, 'L');
  EXPECT_EQ(mu.neck.muscles[1].part, mu.find_part(12));
  EXPECT_EQ(mu.neck.muscles[1].side, 'R');
  EXPECT_EQ(mu.neck.muscles[2].part, mu.find_part(11));
  EXPECT_FALSE(mu.neck.has_kinematics());
}

// One segment, T1 below and the head above, with the motions of the deck above: the head turns
// by 20 t^2 about +y, T1 by 5 t, so the relative flexion is 20 t^2 - 5 t and the other two
// rotations are 0. The head's centre relative to T1's, in T1's axes (R_y(5 t)^T v with
// v = c_head - c_T1 = (g t^2 - 0.02 t, 0, 0.1)), minus its reference (0, 0, 0.1).
TEST(NeckSegments, PrescribedMotionRelativeRotationAndTranslation) {
  const fs::path out = run(kDecks / "segments_prescribed.k", "segments");
  const Csv c = read_csv(out / "segments.csv");
  EXPECT_EQ(c.header, "time_ms,T1-HEAD_lat_deg,T1-HEAD_flex_deg,T1-HEAD_axial_deg,T1-HEAD_x_mm,T1-HEAD_y_mm,T1-HEAD_z_mm");
  const Csv k = read_csv(out / "kinematics.csv");
  ASSERT_EQ(c.rows.size(), k.rows.size());  // the rows of kinematics.csv
  ASSERT_EQ(c.rows.size(), 51u);
  for (size_t r = 0; r < c.rows.size(); ++r) {
    const double t = 1e-3 * static_cast<double>(r);
    ASSERT_EQ(c.rows[r].size(), 7u);
    EXPECT_EQ(c.rows[r][0], k.rows[r][0]);
    EXPECT_NEAR(c.num(r, 1), 0.0, 1e-9);
    EXPECT_NEAR(c.num(r, 2), (20.0 * t * t - 5.0 * t) * kDeg, 1e-6) << "t " << t;
    EXPECT_NEAR(c.num(r, 3), 0.0, 1e-9);
    // The same relative angle as kinematics.csv's head_rot_rel_t1_deg (planar motion).
    EXPECT_NEAR(c.num(r, 2), k.num(r, 3), 1e-9);
    const double th = 5.0 * t, vx = kG * t * t - 0.02 * t, vz = 0.1;
    EXPECT_NEAR(c.num(r, 4), 1e3 * (std::cos(th) * vx - std::sin(th) * vz), 1e-6) << "t " << t;
    EXPECT_NEAR(c.num(r, 5), 0.0, 1e-9);
    EXPECT_NEAR(c.num(r, 6), 1e3 * (std::sin(th) * vx + std::cos(th) * vz - 0.1), 1e-6) << "t " << t;
  }
}

// T1: x = 0.02 t, rotation about +y 5 t; head: x acceleration 2 g and angular acceleration
// 40 rad/s^2 from rest (rotation 20 t^2). Origin = T1 node 7, r0 = (0.01, 0.01, 0.01) from T1's
// centre, so p(t) = (0.02 t, 0, 0) + Ry(5 t) r0, and the head centre c(t) = (g t^2, 0, 0.1).
TEST(NeckKinematics, PrescribedMotionAnglesRelativeDisplacementAndAcceleration) {
  const fs::path out = run(kDecks / "kinematics_prescribed.k", "prescribed");
  const Csv c = read_csv(out / "kinematics.csv");
  EXPECT_EQ(c.header, kKinHeader);
  ASSERT_EQ(c.rows.size(), 51u);  // 0, 1, ..., 50 ms
  EXPECT_FALSE(fs::exists(out / "muscles.csv"));
  auto rel = [](double t) {
    const double th = 5.0 * t, r0 = 0.01;
    const double px = 0.02 * t + std::cos(th) * r0 + std::sin(th) * r0, py = r0,
                 pz = -std::sin(th) * r0 + std::cos(th) * r0;
    return std::array<double, 3>{kG * t * t - px, -py, 0.1 - pz};
  };
  const auto d0 = rel(0.0);
  for (size_t k = 0; k < c.rows.size(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    ASSERT_EQ(c.rows[k].size(), 16u);
    EXPECT_NEAR(c.num(k, 0), 1e3 * t, 1e-9) << "row times are exact multiples of 1 ms";
    EXPECT_NEAR(c.num(k, 1), 20.0 * t * t * kDeg, 1e-6) << "t " << t;  // flexion positive
    EXPECT_NEAR(c.num(k, 2), 5.0 * t * kDeg, 1e-6) << "t " << t;
    EXPECT_NEAR(c.num(k, 3), (20.0 * t * t - 5.0 * t) * kDeg, 1e-6) << "t " << t;
    const auto d = rel(t);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.num(k, 4 + i), 1e3 * (d[i] - d0[i]), 1e-6) << "t " << t << " " << i;
    EXPECT_NEAR(c.num(k, 7), 2.0, 1e-9) << "t " << t;
    EXPECT_NEAR(c.num(k, 8), 0.0, 1e-9);
    EXPECT_NEAR(c.num(k, 9), 0.0, 1e-9);
    EXPECT_NEAR(c.num(k, 10), 40.0, 1e-6) << "t " << t;
    for (int i = 11; i < 14; ++i) EXPECT_EQ(c.rows[k][i], "") << "no OCC_JOINT: empty load columns";
    // T1 moves at a constant 0.02 m/s and turns at a constant rate: its centre does not accelerate
    // (after the first step, which takes it from rest to the prescribed 0.02 m/s).
    if (k > 0) {
      EXPECT_NEAR(c.num(k, 14), 0.0, 1e-9) << "t " << t;
      EXPECT_NEAR(c.num(k, 15), 0.0, 1e-9) << "t " << t;
    }
  }
  // Spot check of the signs: at 50 ms the head is flexed 2.86 deg, T1 14.3 deg (both positive,
  // chin down), so the head is extended relative to T1.
  EXPECT_GT(c.num(50, 1), 0.0);
  EXPECT_LT(c.num(50, 3), 0.0);
}

// A free head: initial v_x = 1 m/s, w_y = 100 rad/s -> rot_y = 100 t rad (5 rad = 286 deg at
// 50 ms: unwrapped past 180 deg), x_rel = 1000 t mm, zero accelerations.
TEST(NeckKinematics, FreeHeadTurnsAtConstantRateAndTheAngleUnwraps) {
  const fs::path out = run(kDecks / "free_rotation.k", "free");
  const Csv c = read_csv(out / "kinematics.csv");
  ASSERT_EQ(c.rows.size(), 51u);
  for (size_t k = 0; k < c.rows.size(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    EXPECT_NEAR(c.num(k, 0), 1e3 * t, 1e-9);
    EXPECT_NEAR(c.num(k, 1), 100.0 * t * kDeg, 1e-6 * (1.0 + 100.0 * t * kDeg)) << "t " << t;
    EXPECT_NEAR(c.num(k, 2), 0.0, 1e-9);
    EXPECT_NEAR(c.num(k, 4), 1e3 * t, 1e-6) << "t " << t;
    EXPECT_NEAR(c.num(k, 5), 0.0, 1e-9);
    EXPECT_NEAR(c.num(k, 6), 0.0, 1e-6);
    for (int i = 7; i <= 9; ++i) EXPECT_NEAR(c.num(k, i), 0.0, 1e-9);
    EXPECT_NEAR(c.num(k, 10), 0.0, 1e-6);
  }
  EXPECT_GT(c.num(50, 1), 280.0);
}

// Linear joint at the head's centre (1e5 N/m in r, s, t; 50 N m/rad about r, s, t; global
// reference axes), T1 held; the head is lifted u = 0.2 t and flexed phi = 4 t. The neck pulls the
// head back with -k u along global z; in the flexed skull's axes that is
// (k u sin phi, 0, -k u cos phi): occ_fx = k u sin phi, occ_fz = k u cos phi (tension positive);
// the restoring moment on the skull is -kr phi about y: occ_my = kr phi (flexion positive). The
// head on node 1 or node 2 of the joint gives the same loads.
TEST(NeckKinematics, OccipitalCondyleLoadsInSkullAxesWithJ211Signs) {
  for (const char* deck : {"occ_joint_head_node2.k", "occ_joint_head_node1.k"}) {
    const fs::path out = run(kDecks / deck, fs::path(deck).stem().string());
    const Csv c = read_csv(out / "kinematics.csv");
    ASSERT_EQ(c.rows.size(), 51u) << deck;
    for (size_t k = 0; k < c.rows.size(); ++k) {
      const double t = 1e-3 * static_cast<double>(k);
      const double u = 0.2 * t, phi = 4.0 * t;
      EXPECT_NEAR(c.num(k, 3), phi * kDeg, 1e-6) << deck << " t " << t;
      EXPECT_NEAR(c.num(k, 6), 1e3 * u, 1e-6) << deck << " t " << t;
      EXPECT_NEAR(c.num(k, 11), 1e5 * u * std::sin(phi), 1e-3) << deck << " t " << t;
      EXPECT_NEAR(c.num(k, 12), 1e5 * u * std::cos(phi), 1e-3) << deck << " t " << t;
      EXPECT_NEAR(c.num(k, 13), 50.0 * phi, 1e-6) << deck << " t " << t;
    }
    EXPECT_GT(c.num(50, 12), 900.0) << "tension is positive";
    EXPECT_GT(c.num(50, 13), 9.0) << "flexion is positive";
    // run.json carries the neck injury criteria of the run (docs/injury.md): tension + flexion,
    // largest at the end, Nij = Fz/6806 N + My/310 N m with Fz = 1e5 u cos(phi), My = 50 phi at
    // 50 ms (the CFC 600 filter leaves these slow ramps within 1 %).
    std::ifstream js(out / "run.json");
    const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
    const auto j = nlohmann::json::parse(text);
    ASSERT_TRUE(j.contains("injury")) << deck;
    EXPECT_EQ(j["injury"]["nij"]["mode"], "NTF") << deck;
    const double nij = 1e5 * 0.01 * std::cos(0.2) / 6806.0 + 50.0 * 0.2 / 310.0;
    EXPECT_NEAR(j["injury"]["nij"]["max"].get<double>(), nij, 0.01 * nij) << deck;
  }
}

// Six elements stretched uniaxially (x, y held) by 20 (end plate), 2, 4, 6, 8 and 30 % (end
// plate): max principal logarithmic strain ln(1.3); the 95th percentile of the four elements off
// the end plates ln 1.06 + 0.85 (ln 1.08 - ln 1.06) (position 0.95 * 3 = 2.85 in the sorted
// maxima); volume 6 x 1e-6 m^3; the stretch is held from 10 to 15 ms. Energy: compressible
// neo-Hookean of *MAT_ELASTIC (docs/theory.md), W = G/2 (J^-2/3 I1 - 3) + K/2 (J - 1)^2 with
// F = diag(1, 1, 1.3).
TEST(NeckMuscles, PeakStrainPercentileOffTheEndPlatesVolumeAndEnergy) {
  const fs::path out = run(kDecks / "muscles.k", "muscles");
  EXPECT_FALSE(fs::exists(out / "kinematics.csv"));
  const Csv c = read_csv(out / "muscles.csv");
  EXPECT_EQ(c.header,
            "muscle,side,volume_m3,max_strain,max_strain_p95,t_max_strain_ms,max_energy_density,t_max_energy_ms");
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0][0], "sternocleidomastoid");
  EXPECT_EQ(c.rows[0][1], "L");
  EXPECT_NEAR(c.num(0, 2), 6e-6, 1e-15);
  EXPECT_NEAR(c.num(0, 3), std::log(1.3), 1e-9);
  const double p95 = std::log(1.06) + 0.85 * (std::log(1.08) - std::log(1.06));
  EXPECT_NEAR(c.num(0, 4), p95, 1e-9);
  EXPECT_GE(c.num(0, 5), 10.0 - 1e-9);
  EXPECT_LE(c.num(0, 5), 10.5);
  const double E = 1e5, nu = 0.3, G = E / (2 * (1 + nu)), K = E / (3 * (1 - 2 * nu)), l = 1.3;
  const double W = 0.5 * G * (std::pow(l, -2.0 / 3.0) * (2 + l * l) - 3) + 0.5 * K * (l - 1) * (l - 1);
  EXPECT_NEAR(c.num(0, 6), W, 0.01 * W);
  EXPECT_GE(c.num(0, 7), 10.0 - 1e-9);
  EXPECT_LE(c.num(0, 7), 15.0 + 1e-9);
  // The unloaded splenius: one free element, off any plate.
  EXPECT_EQ(c.rows[1][0], "splenius");
  EXPECT_EQ(c.rows[1][1], "R");
  EXPECT_NEAR(c.num(1, 2), 1e-6, 1e-15);
  EXPECT_NEAR(c.num(1, 3), 0.0, 1e-12);
  EXPECT_NEAR(c.num(1, 4), 0.0, 1e-12);
  EXPECT_NEAR(c.num(1, 6), 0.0, 1e-9);
}

// Without directives neither file is written.
TEST(NeckOutputs, DeckWithoutDirectivesWritesNeitherFile) {
  for (const char* name : {"kinematics_prescribed.k", "muscles.k"}) {
    std::ifstream in(kDecks / name);
    const fs::path copy = fs::temp_directory_path() / (std::string("neckdyn_nodirective_") + name);
    std::ofstream o(copy);
    std::string line;
    int dropped = 0;
    while (std::getline(in, line)) {
      if (line.rfind("$NECKDYN", 0) == 0 || line.rfind("$neckdyn", 0) == 0) {
        ++dropped;
        continue;
      }
      o << line << "\n";
    }
    o.close();
    EXPECT_GE(dropped, 3);
    const fs::path out = run(copy, std::string("nodirective_") + name);
    EXPECT_TRUE(fs::exists(out / "glstat.csv"));
    EXPECT_FALSE(fs::exists(out / "kinematics.csv"));
    EXPECT_FALSE(fs::exists(out / "muscles.csv"));
  }
}

// A run that fails numerically keeps its outputs: muscles.k with the top plate (now the "head",
// the bottom plate "T1") driven down by 12 mm per 10 ms instead of up; the end element inverts
// when the plate meets layer 5 (0.06 - 1.2 t = 0.05 + 0.4 t, t = 6.25 ms); the run stops just
// before, when the crushed element's step falls below DTMIN (exit code 3).
// kinematics.csv holds the rows up to then (head_z_rel = -1.2 mm per ms), muscles.csv is written.
TEST(NeckOutputs, FailedRunKeepsKinematicsRowsAndWritesMuscles) {
  std::ifstream in(kDecks / "muscles.k");
  const fs::path copy = fs::temp_directory_path() / "neckdyn_neck_crush.k";
  std::ofstream o(copy);
  o << "$NECKDYN HEAD 2\n$NECKDYN T1 1\n";
  std::string line;
  bool replaced = false;
  while (std::getline(in, line)) {
    if (line == "2,3,2,50,0.007") {
      line = "2,3,2,50,-0.012";
      replaced = true;
    }
    if (line == "0.02") line = "0.02,0,0.1";  // DTMIN: stop when the step falls below 10 % of the first
    o << line << "\n";
  }
  o.close();
  ASSERT_TRUE(replaced);
  const fs::path out = fs::temp_directory_path() / "neckdyn_neck_crush";
  fs::remove_all(out);
  neckdyn::RunConfig cfg;
  cfg.deck = copy.string();
  cfg.out_dir = out.string();
  cfg.threads = 1;
  cfg.quiet = true;
  EXPECT_EQ(neckdyn::run_deck_command(cfg), 3);
  const Csv k = read_csv(out / "kinematics.csv");
  ASSERT_GE(k.rows.size(), 6u);
  EXPECT_LE(k.rows.size(), 7u);
  for (size_t r = 0; r < k.rows.size(); ++r) {
    EXPECT_NEAR(k.num(r, 0), static_cast<double>(r), 1e-9);
    EXPECT_NEAR(k.num(r, 6), -1.2 * static_cast<double>(r), 1e-6) << "row " << r;
  }
  const Csv m = read_csv(out / "muscles.csv");
  ASSERT_EQ(m.rows.size(), 2u);
  EXPECT_LE(m.num(0, 5), 6.3);
}
