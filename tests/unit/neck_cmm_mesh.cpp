// CMM muscle solids (src/neck/cmm_mesh.cpp, docs/model/cmm.md): synthetic fascicles and the real
// muscle table, each mesh read back through the deck reader and checked with geometry computed
// here from the node coordinates (independently of the mesher):
//  - volume by the divergence theorem over the bilinear faces, V = 1/3 sum_f int x.n dA (2x2
//    Gauss, exact for bilinear faces), compared with the requested volume (1e-8: the deck's
//    9-digit coordinates; in memory the scale solve and, for the straight sweep, the section
//    polygon's shoelace area x length hold it to 1e-12),
//  - the Jacobian at every corner from the corner's three edges (LS-DYNA-positive numbering),
//  - edge lengths against the 2-5 mm rule, the ties (*CONSTRAINED_EXTRA_NODES_SET) at the ends
//    and at the locked stations, no node on two bodies,
//  - the five-term Prony fit against the box relaxation spectrum it stands for (docs/model/cmm.md),
//  - the real muscles: every CMM muscle's mass within 10 % of its KTH target (materials/muscles.csv,
//    typed in below) and its length (sum of fascicle path lengths) within 10 %.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

#include "cmm_mesh.hpp"
#include "muscle_model.hpp"
#include "neckdyn/deck/reader.hpp"

namespace {

namespace fs = std::filesystem;
using namespace neckdyn;
using namespace neckdyn::neck;
using Eigen::Vector3d;

constexpr double kRho = 1060.0;
// The deck writes coordinates with 9 significant digits (E16): a coordinate of 0.05 m is exact to
// 5e-11 m, an edge of 4 mm to ~1e-8 relative; element volumes read back are exact to ~1e-8.
constexpr double kDeckVolumeTol = 1e-8;
constexpr double kDeckCoordTol = 1e-10;
// Edge-size rule of the model specification: "about 2-5 mm", read as 2 mm .. 5 mm + 10 %.
constexpr double kMinEdgeRule = 2.0e-3, kMaxEdgeRule = 5.5e-3;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("neckdyn_cmm_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// A wrapper deck: the CMM material and mesh decks and stand-in rigid bones (the skeleton decks'
// parts 1..9, here *PART_INERTIA bodies without elements).
Model read_wrapped(const std::string& mesh, const std::string& materials, const std::string& name) {
  const fs::path d = temp_dir();
  write(d / (name + "_mesh.k"), "*KEYWORD\n" + mesh + "*END\n");
  write(d / (name + "_mat.k"), "*KEYWORD\n" + materials + "*END\n");
  std::string w = "*KEYWORD\n*TITLE\n" + name + "\n*INCLUDE\n" + name + "_mat.k\n*INCLUDE\n" + name + "_mesh.k\n";
  w += "*SECTION_SOLID\n1, 1\n";
  for (int b = 0; b < ids::kBones; ++b) {
    const std::string pid = std::to_string(ids::bone_pid(b));
    w += "*MAT_RIGID\n" + pid + ", 1000.0, 1.0e9, 0.3\n1, 7, 7\n";
    w += "*PART_INERTIA\nbone " + pid + "\n" + pid + ", 1, " + pid + "\n";
    w += "0.0, 0.0, " + std::to_string(0.02 * b) + ", 0.1, 0, 0\n1.0e-4, 0.0, 0.0, 1.0e-4, 0.0, 1.0e-4\n0, 0, 0, 0, 0, 0\n";
  }
  w += "*CONTROL_TERMINATION\n0.001\n*END\n";
  write(d / (name + ".k"), w);
  return read_deck((d / (name + ".k")).string());
}

Vector3d X(const Model& m, int32_t i) { return {m.node_x[i][0], m.node_x[i][1], m.node_x[i][2]}; }

// Volume of a hexa (LS-DYNA order) by the divergence theorem over its six bilinear faces.
double volume_divergence(const std::array<Vector3d, 8>& x) {
  static const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  double v = 0;
  for (const auto& f : faces) {
    const Vector3d &q0 = x[f[0]], &q1 = x[f[1]], &q2 = x[f[2]], &q3 = x[f[3]];
    for (double u : g)
      for (double w : g) {
        const Vector3d p = (1 - u) * (1 - w) * q0 + u * (1 - w) * q1 + u * w * q2 + (1 - u) * w * q3;
        const Vector3d pu = (1 - w) * (q1 - q0) + w * (q2 - q3);
        const Vector3d pw = (1 - u) * (q3 - q0) + u * (q2 - q1);
        v += 0.25 * p.dot(pu.cross(pw));
      }
  }
  return v / 3.0;
}

// Smallest corner Jacobian: at corner a, det of its edges along +xi, +eta, +zeta.
double min_corner_det(const std::array<Vector3d, 8>& x) {
  static const int nb[8][3] = {{1, 3, 4}, {0, 2, 5}, {3, 1, 6}, {2, 0, 7}, {5, 7, 0}, {4, 6, 1}, {7, 5, 2}, {6, 4, 3}};
  static const int sg[8][3] = {{1, 1, 1}, {-1, 1, 1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, -1}, {1, -1, -1}};
  double mn = 1e300;
  for (int a = 0; a < 8; ++a) {
    Eigen::Matrix3d J;
    for (int d = 0; d < 3; ++d) J.col(d) = sg[a][d] * (x[nb[a][d]] - x[a]);
    mn = std::min(mn, J.determinant());
  }
  return mn;
}

struct Geometry {
  double volume = 0, min_det = 1e300, min_edge = 1e300, max_edge = 0;
  int hexa = 0, wedges = 0;
};

Geometry geometry(const Model& m, int part) {
  Geometry g;
  static const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : m.solids) {
    if (e.part != part) continue;
    if (e.shape != SolidShape::Hex8) {
      ++g.wedges;
      continue;
    }
    ++g.hexa;
    std::array<Vector3d, 8> x;
    for (int a = 0; a < 8; ++a) x[a] = X(m, e.nodes[a]);
    g.volume += volume_divergence(x);
    g.min_det = std::min(g.min_det, min_corner_det(x));
    for (const auto& ed : edges) {
      const double l = (x[ed[0]] - x[ed[1]]).norm();
      g.min_edge = std::min(g.min_edge, l);
      g.max_edge = std::max(g.max_edge, l);
    }
  }
  return g;
}

// Tied nodes by rigid part id; fails if a node is tied twice.
std::map<int64_t, std::vector<int32_t>> ties(const Model& m) {
  std::map<int64_t, std::vector<int32_t>> t;
  std::set<int32_t> seen;
  for (const auto& en : m.extra_nodes) {
    const int64_t pid = m.parts[en.part].id;
    for (int32_t n : en.nodes) {
      EXPECT_TRUE(seen.insert(n).second) << "node " << m.node_ids[n] << " tied twice";
      t[pid].push_back(n);
    }
  }
  return t;
}

Muscle synthetic(const std::string& name, double mass_g, std::vector<Vec3> pts, std::vector<int> bones) {
  Muscle m;
  m.index = 3;
  m.side = 1;
  m.name = name;
  m.target_mass_g = mass_g;
  Fascicle f;
  f.name = name + "_f";
  f.points = std::move(pts);
  f.bone = std::move(bones);
  m.fascicles.push_back(f);
  return m;
}

// ---------------------------------------------------------------------------------------------
TEST(NeckCmm, StraightFascicleVolumeJacobiansEdgesTies) {
  // 50 mm along z, locked to C3 (bone 3) at z = 20 mm; origin on the skull, insertion on C2.
  const double mass = 3.0;  // g
  Muscle m = synthetic("straight", mass, {{0.01, 0.0, 0.0}, {0.01, 0.0, 0.02}, {0.01, 0.0, 0.05}}, {0, 3, 2});
  DeckWriter mesh, mat;
  const auto det = cmm::emit_muscle_detail(m, mesh);
  emit_cmm_materials({m}, mat);
  const Model model = read_wrapped(mesh.text(), mat.text(), "cmm_straight");
  const int part = model.find_part(ids::muscle_solid_pid(m.key()));
  ASSERT_GE(part, 0);
  const Geometry g = geometry(model, part);
  const double V = mass * 1e-3 / kRho;
  EXPECT_EQ(g.wedges, 0);
  EXPECT_EQ(g.hexa, det.stats.hexa);
  EXPECT_NEAR(g.volume / V, 1.0, kDeckVolumeTol);
  EXPECT_NEAR(det.stats.volume_m3 / V, 1.0, 1e-12);  // in memory, before the 9-digit text
  {
    // Prismatic sweep: volume = polygon area (shoelace of the section template) x scale^2 x L.
    const auto& fi = det.fascicles[0];
    const auto tpl = cmm::make_section(fi.m, fi.nr);
    double A = 0;
    for (const auto& q : tpl.quads)
      for (int c = 0; c < 4; ++c) {
        const auto& p = tpl.uv[q[c]];
        const auto& n = tpl.uv[q[(c + 1) % 4]];
        A += 0.5 * (p[0] * n[1] - n[0] * p[1]);
      }
    EXPECT_NEAR(A * fi.scale * fi.scale * 0.05 / V, 1.0, 1e-12);
  }
  EXPECT_GT(g.min_det, 0.0);
  EXPECT_GE(g.min_edge, kMinEdgeRule);
  EXPECT_LE(g.max_edge, kMaxEdgeRule);
  std::printf("straight: %d hexa, edges %.3f..%.3f mm, min lchar %.3f mm\n", g.hexa, g.min_edge * 1e3,
              g.max_edge * 1e3, det.min_lchar * 1e3);

  const auto t = ties(model);
  ASSERT_EQ(t.size(), 3u);
  const int per_section = static_cast<int>(det.stats.nodes / det.fascicles[0].stations);
  auto check_plane = [&](int64_t pid, double z) {
    ASSERT_TRUE(t.count(pid)) << "no tie to part " << pid;
    EXPECT_EQ(static_cast<int>(t.at(pid).size()), per_section) << "part " << pid;
    Vector3d c = Vector3d::Zero();
    for (int32_t n : t.at(pid)) {
      EXPECT_DOUBLE_EQ(X(model, n)(2), z) << "part " << pid;
      c += X(model, n);
    }
    c /= static_cast<double>(t.at(pid).size());
    EXPECT_NEAR(c(0), 0.01, kDeckCoordTol);
    EXPECT_NEAR(c(1), 0.0, kDeckCoordTol);
  };
  check_plane(ids::bone_pid(0), 0.0);
  check_plane(ids::bone_pid(3), 0.02);
  check_plane(ids::bone_pid(2), 0.05);
  // Section area from the end plate nodes: the nodes at z = 0 are one section; its boundary
  // polygon area times the length must be the volume (prismatic sweep).
  std::map<std::pair<int32_t, int32_t>, int> edge_use;
  for (const auto& e : model.solids) {
    if (e.part != part) continue;
    const int32_t q[4] = {e.nodes[0], e.nodes[1], e.nodes[2], e.nodes[3]};
    if (X(model, q[0])(2) != 0.0) continue;
    for (int c = 0; c < 4; ++c) {
      const int32_t a = q[c], b = q[(c + 1) % 4];
      edge_use[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
    }
  }
  double area = 0;
  for (const auto& e : model.solids) {
    if (e.part != part || X(model, e.nodes[0])(2) != 0.0) continue;
    for (int c = 0; c < 4; ++c) {
      const int32_t a = e.nodes[c], b = e.nodes[(c + 1) % 4];
      const int use = std::abs(edge_use[{std::min(a, b), std::max(a, b)}]);
      if (use != 1) continue;  // interior edges cancel
      const Vector3d pa = X(model, a), pb = X(model, b);
      area += 0.5 * (pa(0) * pb(1) - pb(0) * pa(1));
    }
  }
  EXPECT_NEAR(area * 0.05 / V, 1.0, kDeckVolumeTol);
}

TEST(NeckCmm, CurvedFascicleQuarterCircle) {
  // Quarter circle of radius 40 mm in the x-z plane, 31 path points, locked to C4 at 45 deg.
  const double Rc = 0.04, mass = 6.0;
  std::vector<Vec3> pts;
  std::vector<int> bones;
  for (int i = 0; i <= 30; ++i) {
    const double ph = M_PI / 2 * i / 30.0;
    pts.push_back({Rc * std::cos(ph), 0.005, Rc * std::sin(ph)});
    bones.push_back(i == 0 ? 8 : i == 30 ? 0 : i == 15 ? 4 : -1);
  }
  Muscle m = synthetic("curved", mass, pts, bones);
  DeckWriter mesh, mat;
  const auto det = cmm::emit_muscle_detail(m, mesh);
  emit_cmm_materials({m}, mat);
  const Model model = read_wrapped(mesh.text(), mat.text(), "cmm_curved");
  const int part = model.find_part(ids::muscle_solid_pid(m.key()));
  ASSERT_GE(part, 0);
  const Geometry g = geometry(model, part);
  EXPECT_EQ(g.wedges, 0);
  EXPECT_NEAR(g.volume / (mass * 1e-3 / kRho), 1.0, kDeckVolumeTol);
  EXPECT_NEAR(det.stats.volume_m3 / (mass * 1e-3 / kRho), 1.0, 1e-12);
  EXPECT_GT(g.min_det, 0.0);
  EXPECT_GE(g.min_edge, kMinEdgeRule);
  EXPECT_LE(g.max_edge, kMaxEdgeRule);
  std::printf("curved: %d hexa, edges %.3f..%.3f mm, min lchar %.3f mm\n", g.hexa, g.min_edge * 1e3,
              g.max_edge * 1e3, det.min_lchar * 1e3);
  const auto t = ties(model);
  ASSERT_EQ(t.size(), 3u);
  const size_t per_section = det.stats.nodes / det.fascicles[0].stations;
  auto centre = [&](int64_t pid) {
    Vector3d c = Vector3d::Zero();
    for (int32_t n : t.at(pid)) c += X(model, n);
    EXPECT_EQ(t.at(pid).size(), per_section);
    return Vector3d(c / static_cast<double>(t.at(pid).size()));
  };
  const auto near = [](const Vector3d& a, const Vec3& b) { return (a - Vector3d(b[0], b[1], b[2])).norm(); };
  EXPECT_LT(near(centre(ids::bone_pid(8)), pts[0]), kDeckCoordTol);
  EXPECT_LT(near(centre(ids::bone_pid(4)), pts[15]), kDeckCoordTol);
  EXPECT_LT(near(centre(ids::bone_pid(0)), pts[30]), kDeckCoordTol);
  // The locked section is planar and normal to the path there (the 45-degree direction).
  const Vector3d tan45(-std::sin(M_PI / 4), 0, std::cos(M_PI / 4));
  for (int32_t n : t.at(ids::bone_pid(4)))
    EXPECT_NEAR((X(model, n) - Vector3d(pts[15][0], pts[15][1], pts[15][2])).dot(tan45), 0.0, kDeckCoordTol);
}

TEST(NeckCmm, DeterministicText) {
  Muscle m = synthetic("det", 2.0, {{0, 0, 0}, {0.01, 0.002, 0.02}, {0.0, 0.0, 0.04}}, {1, -1, 2});
  DeckWriter a, b;
  emit_cmm_muscle(m, a);
  emit_cmm_muscle(m, b);
  EXPECT_EQ(a.text(), b.text());
}

TEST(NeckCmm, SharpBendFailsNamingTheMuscle) {
  Muscle m = synthetic("hairpin_muscle", 40.0, {{0, 0, 0}, {0.03, 0, 0}, {0.0, 0.002, 0.0}}, {1, -1, 2});
  DeckWriter d;
  try {
    emit_cmm_muscle(m, d);
    FAIL() << "no error for a hairpin path";
  } catch (const BuildError& e) {
    EXPECT_NE(std::string(e.what()).find("hairpin_muscle"), std::string::npos) << e.what();
    std::printf("%s\n", e.what());
  }
}

TEST(NeckCmm, TinyMuscleCoarseSection) {
  // Rectus capitis anterior: 0.66 g over 33 mm, the smallest muscle of the table.
  Muscle m = synthetic("rca", 0.66, {{0, 0, 0}, {0, 0, 0.033}}, {0, 1});
  DeckWriter d;
  const auto det = cmm::emit_muscle_detail(m, d);
  std::printf("rca: section m=%d nr=%d, %d hexa, edges %.3f..%.3f mm, lchar %.3f mm, dt %.2f us\n",
              det.fascicles[0].m, det.fascicles[0].nr, det.stats.hexa, det.stats.min_edge_m * 1e3,
              det.stats.max_edge_m * 1e3, det.min_lchar * 1e3, det.dt_estimate * 1e6);
  EXPECT_GE(det.min_lchar, 1.5e-3);
}

// The Prony terms against the relaxation function they were fitted to: G(t) = G0 + dG g(t),
// g the reduced relaxation of a box spectrum from 1 ms to 1 s, dG = G0 (docs/model/cmm.md).
double expint_e1(double x) {
  if (x < 1.0) {
    double s = 0, term = 1;
    for (int k = 1; k < 60; ++k) {
      term *= -x / k;
      s += term / k;
    }
    return -0.57721566490153286 - std::log(x) - s;
  }
  double b = x + 1, c = 1e300, d = 1 / b, h = d;
  for (int i = 1; i < 300; ++i) {
    const double a = -static_cast<double>(i) * i;
    b += 2;
    d = 1 / (a * d + b);
    c = b + a / c;
    const double de = c * d;
    h *= de;
    if (std::abs(de - 1) < 1e-16) break;
  }
  return h * std::exp(-x);
}

TEST(NeckCmm, PronyFitMatchesBoxSpectrum) {
  const double G0 = 0.5 * (28643.0 * 12.0 + 172000.0 * 0.5);
  const double t1 = 1e-3, t2 = 1.0;
  double worst = 0;
  for (int i = 0; i <= 100; ++i) {
    const double t = std::pow(10.0, -4.0 + 5.0 * i / 100.0);
    const double target = G0 + G0 * (expint_e1(t / t2) - expint_e1(t / t1)) / std::log(t2 / t1);
    double G = G0;
    for (int k = 0; k < 5; ++k) G += cmm::kPronyG[k] * std::exp(-cmm::kPronyBeta[k] * t);
    worst = std::max(worst, std::abs(G / target - 1.0));
  }
  std::printf("Prony fit: worst relative error of G(t), 0.1 ms .. 10 s: %.4f\n", worst);
  EXPECT_LT(worst, 0.01);
}

// ---------------------------------------------------------------------------------------------
// The real muscles (materials/muscles.csv + meshes/muscle_paths.csv).
struct Target {
  const char* what;
  double mass_g, length_mm;
};
// The KTH targets of materials/muscles.csv (one side), g / mm.
const Target kTargets[] = {
    {"rectus capitis posterior major", 4.44, 61},  {"obliquus capitis superior", 1.86, 51},
    {"obliquus capitis inferior", 3.45, 51},       {"rectus capitis posterior minor", 1.66, 33},
    {"semispinalis capitis", 57.2, 285},           {"semispinalis cervicis", 24.2, 200},
    {"longissimus capitis", 16.6, 237},            {"iliocostalis cervicis", 4.8, 150},
    {"multifidus", 55, 440},                       {"splenius capitis", 36.0, 260},
    {"splenius cervicis", 17.0, 290},              {"levator scapulae", 49, 160},
    {"trapezius", 226, 591},                       {"rectus capitis anterior", 0.66, 33},
    {"rectus capitis lateralis", 1.1, 29},         {"longus colli", 10.5, 188},
    {"longus capitis", 9.0, 115},                  {"scalenus anterior", 8.4, 115},
    {"scalenus medius", 14.7, 139},                {"scalenus posterior", 6.9, 84},
    {"sternocleidomastoid", 53.8, 229},            {"infrahyoid", 14.9, 105},
};

TEST(NeckCmm, RealMusclesMassAndLengthWithinTenPercent) {
  const fs::path root = NECKDYN_SOURCE_DIR;
  if (!fs::exists(root / "materials" / "muscles.csv") || !fs::exists(root / "meshes" / "muscle_paths.csv"))
    GTEST_SKIP() << "materials/muscles.csv or meshes/muscle_paths.csv not there yet (H2a)";
  const std::vector<Muscle> all = read_muscles(root);
  std::vector<Muscle> cmm_muscles;
  for (const auto& m : all)
    if (m.cmm_solid) cmm_muscles.push_back(m);
  EXPECT_EQ(cmm_muscles.size(), 44u) << "22 CMM muscles x 2 sides";
  DeckWriter mesh, mat;
  std::vector<cmm::MuscleDetail> details;
  for (const auto& m : cmm_muscles) details.push_back(cmm::emit_muscle_detail(m, mesh));
  emit_cmm_materials(cmm_muscles, mat);
  for (const auto& line : cmm::report(cmm_muscles, details)) std::printf("%s\n", line.c_str());
  const Model model = read_wrapped(mesh.text(), mat.text(), "cmm_real");
  int hexa = 0;
  for (const auto& m : cmm_muscles) {
    // Its target must be one of the KTH (mass, length) pairs of materials/muscles.csv.
    const Target* tg = nullptr;
    for (const auto& t : kTargets)
      if (std::abs(t.mass_g - m.target_mass_g) < 1e-9 && std::abs(t.length_mm - m.target_length_mm) < 1e-9) tg = &t;
    ASSERT_NE(tg, nullptr) << m.name << ": target " << m.target_mass_g << " g / " << m.target_length_mm
                           << " mm is not in the KTH table";
    const int part = model.find_part(ids::muscle_solid_pid(m.key()));
    ASSERT_GE(part, 0) << m.name;
    const Geometry g = geometry(model, part);
    hexa += g.hexa;
    EXPECT_GT(g.min_det, 0.0) << m.name;
    EXPECT_GE(g.min_edge, kMinEdgeRule) << m.name;
    EXPECT_LE(g.max_edge, kMaxEdgeRule + 1e-9) << m.name;
    const double mass_g = kRho * g.volume * 1e3;
    EXPECT_NEAR(mass_g / tg->mass_g, 1.0, 0.10) << m.name << " (" << tg->what << "): mass " << mass_g << " g";
    double len = 0;
    for (const auto& f : m.fascicles)
      for (size_t i = 1; i < f.points.size(); ++i) {
        const auto& a = f.points[i - 1];
        const auto& b = f.points[i];
        len += std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
      }
    EXPECT_NEAR(len * 1e3 / tg->length_mm, 1.0, 0.10) << m.name << " (" << tg->what << "): length " << len * 1e3 << " mm";
  }
  EXPECT_GE(hexa, 10000);
  EXPECT_LE(hexa, 100000);
}

}  // namespace
