// Muscle mesher (analytic solids, determinism, the include), rigid shells (decimation, the
// include parsed back), run export (read back with assimp), and the command-line verbs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "neckdyn/geometry/commands.hpp"
#include "neckdyn/geometry/export.hpp"
#include "neckdyn/geometry/mesher.hpp"
#include "neckdyn/geometry/shells.hpp"
#include "neckdyn/geometry/surface.hpp"
#include "shapes.hpp"
#include "tmp_folder.hpp"

namespace fs = std::filesystem;
using namespace neckdyn::geometry;

namespace {

[[maybe_unused]] ::testing::Environment* const remove_tmp =
    ::testing::AddGlobalTestEnvironment(new geometry_tests::RemoveTmp);

using geometry_tests::tmpdir;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& args, std::string* out = nullptr) {
  const fs::path log = tmpdir() / "cli.log";
  const int rc = std::system((std::string(NECKDYN_CLI) + " " + args + " > " + log.string() + " 2>&1").c_str());
  if (out) *out = slurp(log);
  return WEXITSTATUS(rc);
}

// Cards of one keyword of an LS-DYNA include (comment lines skipped).
std::vector<std::string> cards(const std::string& text, const std::string& keyword) {
  std::vector<std::string> out;
  std::istringstream in(text);
  bool on = false;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l[0] == '*') {
      on = l == keyword;
      continue;
    }
    if (on && !l.empty() && l[0] != '$') out.push_back(l);
  }
  return out;
}

long field(const std::string& card, int start, int width) { return std::stol(card.substr(start, width)); }

std::array<Vec3, 8> parallelepiped(const Vec3& a, const Vec3& b, const Vec3& c) {
  std::array<Vec3, 8> x;
  static constexpr int o[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int n = 0; n < 8; ++n)
    for (int k = 0; k < 3; ++k) x[n][k] = o[n][0] * a[k] + o[n][1] * b[k] + o[n][2] * c[k];
  return x;
}

void expect_targets(const MeshQuality& q, double h) {
  EXPECT_LE(std::fabs(q.volume_error), 0.03);
  EXPECT_EQ(q.inverted, 0u);
  EXPECT_GT(q.sj_min, 0.1);
  EXPECT_GE(q.sj_fraction_03, 0.99);
  EXPECT_LE(q.hausdorff_mesh_to_surface, h);
  EXPECT_LE(q.hausdorff_surface_to_mesh, h);
}

}  // namespace

// Scaled Jacobian and volume of parallelepipeds: 1 and abc for a box, sin 60° for edges at 60°
// (det of unit vectors = sin θ), -1 for a mirrored cube; volume = |a · (b x c)|.
TEST(MeshQualityMeasures, Parallelepipeds) {
  EXPECT_NEAR(scaled_jacobian(parallelepiped({2, 0, 0}, {0, 3, 0}, {0, 0, 4})), 1.0, 1e-14);
  EXPECT_NEAR(hex_volume(parallelepiped({2, 0, 0}, {0, 3, 0}, {0, 0, 4})), 24.0, 1e-12);
  const auto sheared = parallelepiped({1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}, {0, 0, 1});
  EXPECT_NEAR(scaled_jacobian(sheared), std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(hex_volume(sheared), std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(scaled_jacobian(parallelepiped({1, 0, 0}, {0, 1, 0}, {0, 0, -1})), -1.0, 1e-14);
}

void expect_valid(const MeshResult& r, const TriMesh& s, double h) {
  // Every element positive, and the volume is the sum (independent of the quality pass).
  double v = 0;
  for (const auto& e : r.mesh.hexes) {
    std::array<Vec3, 8> x;
    for (int k = 0; k < 8; ++k) x[k] = r.mesh.nodes[e[k]];
    ASSERT_GT(hex_volume(x), 0);
    v += hex_volume(x);
  }
  EXPECT_NEAR(v, r.quality.mesh_volume, 1e-9 * v);
  EXPECT_DOUBLE_EQ(r.quality.size, h);
  // Hand estimate: the grid part fills the volume (V / h³), the layer has one element per
  // staircase face, whose area is 3/2 of a sphere's (the mean of |n_x| + |n_y| + |n_z|): 1.5 A / h².
  const MassProperties mp = mass_properties(s);
  const double n_est = mp.volume / (h * h * h) + 1.5 * mp.area / (h * h);
  EXPECT_GT(static_cast<double>(r.quality.elements), 0.8 * n_est);
  EXPECT_LT(static_cast<double>(r.quality.elements), 1.25 * n_est);
}

// Sphere r = 10 at size 2 (10 elements across) and an ellipsoid 20 x 12 x 8 at size 2 (8 across
// its thinnest axis): every quality target (MeshQuality::meets_targets), one piece, and the element count of the hand
// estimate.
// The sphere is moved off the grid's symmetry: centred where the grid is, whole rings of cells
// sit exactly at the fill threshold (4 of 8 samples inside), and rounding decides them (the
// volume error is then -1.5 % or -3.4 % depending on the build's floating-point contraction).
TEST(MuscleMesher, SphereAndEllipsoidMeetTargets) {
  TriMesh sphere = shapes::ellipsoid(10, 10, 10, 48);
  for (Vec3& v : sphere.v) v = {v[0] + 0.137, v[1] + 0.0836, v[2] + 0.0507};
  for (const auto& [m, h] : {std::pair<TriMesh, double>{sphere, 2.0},
                             {shapes::ellipsoid(20, 12, 8, 64), 2.0}}) {
    const TriMesh s = clean_surface(m, "shape").mesh;
    MeshOptions o;
    o.size = h;
    const MeshResult r = mesh_volume(s, o);
    std::string report;
    for (const auto& l : quality_lines(r.quality)) report += l + "\n";
    SCOPED_TRACE(report);
    expect_targets(r.quality, h);
    expect_valid(r, s, h);
    EXPECT_EQ(r.quality.pieces, 1u);
  }
}

// The grid-and-layer variant without snapping (MeshOptions::snap = false) on the sphere: valid,
// volume within 3 %, Hausdorff within the size.
TEST(MuscleMesher, UnsnappedVariantOnSphere) {
  const TriMesh s = clean_surface(shapes::ellipsoid(10, 10, 10, 48), "sphere").mesh;
  MeshOptions o;
  o.size = 2.0;
  o.snap = false;
  const MeshResult r = mesh_volume(s, o);
  expect_targets(r.quality, o.size);
}

// The include: ids from the caller, every element's nodes defined, same bytes on a rerun.
TEST(MuscleMesher, IncludeIsDeterministicAndConsistent) {
  const TriMesh s = clean_surface(shapes::ellipsoid(9, 6, 5, 40), "e").mesh;
  MeshOptions o;
  o.size = 2;
  o.pid = 77;
  o.first_node = 500001;
  o.first_element = 700001;
  o.set_id = 5;
  const MeshResult a = mesh_volume(s, o), b = mesh_volume(s, o);
  const std::string ka = solid_include(a, o, {"test"}), kb = solid_include(b, o, {"test"});
  EXPECT_EQ(ka, kb);
  const auto nodes = cards(ka, "*NODE"), elems = cards(ka, "*ELEMENT_SOLID");
  ASSERT_EQ(nodes.size(), a.mesh.nodes.size());
  ASSERT_EQ(elems.size(), a.mesh.hexes.size());
  std::map<long, Vec3> xyz;
  for (const auto& c : nodes)
    xyz[field(c, 0, 8)] = {std::stod(c.substr(8, 16)), std::stod(c.substr(24, 16)), std::stod(c.substr(40, 16))};
  EXPECT_EQ(xyz.begin()->first, 500001);
  double v = 0;
  for (const auto& c : elems) {
    EXPECT_EQ(field(c, 8, 8), 77);
    std::array<Vec3, 8> x;
    for (int k = 0; k < 8; ++k) {
      const long n = field(c, 16 + 8 * k, 8);
      ASSERT_TRUE(xyz.count(n)) << c;
      x[k] = xyz[n];
    }
    v += hex_volume(x);
  }
  EXPECT_EQ(field(elems.front(), 0, 8), 700001);
  EXPECT_NEAR(v, a.quality.mesh_volume, 1e-5 * v);  // 8 significant digits in the file
  EXPECT_EQ(std::stol(cards(ka, "*SET_SOLID").at(0)), 5);
}

// Two BodyParts3D neck muscles (obliquus capitis inferior, 2V/A = 3.6 mm) at 3 mm: every element
// valid (none inverted, scaled Jacobian > 0.1 for all), boundary nodes within one size of the
// surface, one piece. Their volume (-7 %), surface-to-mesh distance and 99 %-above-0.3 targets
// are NOT met at this size (docs/geometry.md reports every muscle), so they are not asserted.
TEST(MuscleMesher, BodyParts3DMusclesAreValid) {
  const fs::path dir = fs::path(NECKDYN_SOURCE_DIR) / "meshes/anatomy/bp3d";
  for (const char* f : {"FJ1584.obj", "FJ1563.obj"}) {
    SCOPED_TRACE(f);
    const Surface s = load_closed_surface((dir / f).string());
    MeshOptions o;
    o.size = 3.0;
    const MeshResult r = mesh_volume(s.mesh, o);
    std::string report;
    for (const auto& l : quality_lines(r.quality)) report += l + "\n";
    SCOPED_TRACE(report);
    EXPECT_GT(r.quality.elements, 500u);
    EXPECT_EQ(r.quality.inverted, 0u);
    EXPECT_GT(r.quality.sj_min, 0.1);
    EXPECT_LE(r.quality.hausdorff_mesh_to_surface, o.size);
    EXPECT_EQ(r.quality.pieces, 1u);
  }
}

// The mesher's quality targets on two BodyParts3D neck muscles at 1.5 mm: left rectus capitis
// posterior major (FJ1567) and right sternocleidomastoid (FJ1595): volume within 3 % of the
// enclosed volume, none inverted, scaled Jacobian > 0.1 all and >= 0.3 for 99 %, boundary within
// one size. (At 3 mm they miss the volume target; docs/geometry.md has every muscle.)
TEST(MuscleMesher, BodyParts3DMusclesMeetTargetsAt1p5mm) {
  const fs::path dir = fs::path(NECKDYN_SOURCE_DIR) / "meshes/anatomy/bp3d";
  for (const char* f : {"FJ1567.obj", "FJ1595.obj"}) {
    SCOPED_TRACE(f);
    const Surface s = load_closed_surface((dir / f).string());
    MeshOptions o;
    o.size = 1.5;
    const MeshResult r = mesh_volume(s.mesh, o);
    std::string report;
    for (const auto& l : quality_lines(r.quality)) report += l + "\n";
    SCOPED_TRACE(report);
    const MeshQuality& q = r.quality;
    EXPECT_LE(std::fabs(q.volume_error), 0.03);
    EXPECT_EQ(q.inverted, 0u);
    EXPECT_GT(q.sj_min, 0.1);
    EXPECT_GE(q.sj_fraction_03, 0.99);
    EXPECT_LE(q.hausdorff_mesh_to_surface, o.size);
    EXPECT_TRUE(q.meets_targets());
  }
}

// Rigid shells: a sphere (r = 10) decimated to 600 triangles stays closed, its volume within 3 %
// (an even 600-triangle inscribed polyhedron loses about 1.2 %: mean depth of a flat triangle
// of circumradius 1.27 below the sphere 0.04, times the area, over the volume; a decimation's
// uneven triangles up to 2.5 times that) and its Hausdorff distance below 0.5; the include holds one *PART/*SECTION_SHELL/*MAT_RIGID and
// triangles with N4 = N3 on defined nodes.
TEST(RigidShells, DecimatedSphereInclude) {
  const TriMesh s = clean_surface(shapes::ellipsoid(10, 10, 10, 64), "sphere").mesh;
  const ShellResult r = decimate(s, 600);
  EXPECT_LE(r.mesh.f.size(), 600u);
  EXPECT_GE(r.mesh.f.size(), 500u);
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.volume_after, r.volume_before, 0.03 * r.volume_before);
  EXPECT_LT(r.hausdorff, 0.5);
  ShellOptions o;
  o.pid = 9001;
  o.first_node = 90001;
  o.first_element = 90001;
  o.thickness = 0.5;
  o.density = 2.0e-6;
  const std::string k = shell_include(r, o, {"test"});
  EXPECT_EQ(k, shell_include(decimate(s, 600), o, {"test"}));
  const auto part = cards(k, "*PART");
  ASSERT_EQ(part.size(), 2u);
  EXPECT_EQ(field(part[1], 0, 10), 9001);
  EXPECT_EQ(field(part[1], 10, 10), 9001);
  EXPECT_EQ(field(part[1], 20, 10), 9001);
  const auto sec = cards(k, "*SECTION_SHELL");
  ASSERT_EQ(sec.size(), 2u);
  EXPECT_DOUBLE_EQ(std::stod(sec[1].substr(0, 10)), 0.5);
  const auto mat = cards(k, "*MAT_RIGID");
  ASSERT_EQ(mat.size(), 2u);
  EXPECT_DOUBLE_EQ(std::stod(mat[0].substr(10, 10)), 2.0e-6);
  const auto nodes = cards(k, "*NODE"), el = cards(k, "*ELEMENT_SHELL");
  EXPECT_EQ(nodes.size(), r.mesh.v.size());
  ASSERT_EQ(el.size(), r.mesh.f.size());
  for (const auto& c : el) {
    EXPECT_EQ(field(c, 8, 8), 9001);
    EXPECT_EQ(field(c, 32, 8), field(c, 40, 8));
    for (int q = 0; q < 3; ++q) {
      const long n = field(c, 16 + 8 * q, 8);
      EXPECT_GE(n, 90001);
      EXPECT_LT(n, 90001 + static_cast<long>(nodes.size()));
    }
  }
}

// A BodyParts3D vertebra (C2) to 1500 triangles: closed, volume within 3 %.
TEST(RigidShells, VertebraC2) {
  const Surface s = load_closed_surface(NECKDYN_SOURCE_DIR "/meshes/anatomy/bp3d/FJ3177.obj");
  const ShellResult r = decimate(s.mesh, 1500);
  EXPECT_LE(r.mesh.f.size(), 1500u);
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.volume_after, r.volume_before, 0.03 * r.volume_before);
}

namespace {

// A run folder with one frame of two unit hexahedra along x (12 points) and a cell field
// max_principal_strain = 0 and 0.2.
fs::path fake_run() {
  const fs::path d = tmpdir() / "run";
  fs::create_directories(d / "vtu");
  std::ofstream(d / "results.pvd") << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                                       "<Collection>\n  <DataSet timestep=\"0.01\" part=\"0\" file=\"vtu/state_0000.vtu\"/>\n"
                                       "</Collection>\n</VTKFile>\n";
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"12\" NumberOfCells=\"2\">\n<Points>\n"
                  "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) s += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(k) + "\n";
  s += "</DataArray>\n</Points>\n<CellData Scalars=\"max_principal_strain\">\n"
       "<DataArray type=\"Float64\" Name=\"max_principal_strain\" format=\"ascii\">\n0\n0.2\n</DataArray>\n"
       "</CellData>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n"
       "0 1 4 3 6 7 10 9\n1 2 5 4 7 8 11 10\n</DataArray>\n"
       "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n8\n16\n</DataArray>\n"
       "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n12\n12\n</DataArray>\n"
       "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  std::ofstream(d / "vtu/state_0000.vtu") << s;
  return d;
}

}  // namespace

// Export read back with assimp: 12 vertices, 10 outer quads = 20 triangles; the x = 0 corners
// carry the field's minimum (viridis(0) = (0.267004, 0.004874, 0.329415)), the x = 2 corners its
// maximum (viridis(1) = (0.993248, 0.906157, 0.143936)); both formats (PLY holds 8-bit colours:
// within 1/255).
TEST(RunExport, GlbAndPlyReadBack) {
  const fs::path run = fake_run();
  for (const std::string fmt : {"glb", "ply"}) {
    SCOPED_TRACE(fmt);
    const ExportResult r = export_run(run.string(), fmt, "", (tmpdir() / ("export_" + fmt)).string());
    EXPECT_EQ(r.field, "max_principal_strain");
    ASSERT_EQ(r.files.size(), 1u);
    Assimp::Importer imp;
    const aiScene* sc = imp.ReadFile(r.files[0], 0);
    ASSERT_TRUE(sc) << imp.GetErrorString();
    ASSERT_EQ(sc->mNumMeshes, 1u);
    const aiMesh* m = sc->mMeshes[0];
    EXPECT_EQ(m->mNumVertices, 12u);
    EXPECT_EQ(m->mNumFaces, 20u);
    ASSERT_TRUE(m->HasVertexColors(0));
    int low = 0, high = 0;
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiColor4D c = m->mColors[0][v];
      if (m->mVertices[v].x == 0) {
        ++low;
        EXPECT_NEAR(c.r, 0.267004, 4e-3);
        EXPECT_NEAR(c.g, 0.004874, 4e-3);
        EXPECT_NEAR(c.b, 0.329415, 4e-3);
      } else if (m->mVertices[v].x == 2) {
        ++high;
        EXPECT_NEAR(c.r, 0.993248, 4e-3);
        EXPECT_NEAR(c.g, 0.906157, 4e-3);
        EXPECT_NEAR(c.b, 0.143936, 4e-3);
      }
    }
    EXPECT_EQ(low, 4);
    EXPECT_EQ(high, 4);
  }
}

TEST(RunExport, BadInputsNameTheFile) {
  std::string out;
  EXPECT_EQ(run("export " + (tmpdir() / "nowhere").string(), &out), 2);
  EXPECT_NE(out.find("results.pvd: no such file"), std::string::npos) << out;
  const fs::path run_dir = fake_run();
  EXPECT_EQ(run("export " + run_dir.string() + " --field nope", &out), 2);
  EXPECT_NE(out.find("no field \"nope\" (fields: max_principal_strain)"), std::string::npos) << out;
  std::ofstream(run_dir / "vtu/state_0000.vtu") << "<VTKFile><UnstructuredGrid><Piece NumberOfPoints=\"1\" "
                                                  "NumberOfCells=\"0\"><Points><DataArray format=\"ascii\">1 2 x"
                                                  "</DataArray></Points></Piece></UnstructuredGrid></VTKFile>";
  EXPECT_EQ(run("export " + run_dir.string(), &out), 2);
  EXPECT_NE(out.find("state_0000.vtu:1: not a number"), std::string::npos) << out;
}

// CLI: `surface info` (exit 0, the volume; exit 2 naming the defect), `mesh` twice gives the
// same bytes with the BodyParts3D notice, `shells` writes a rigid part.
TEST(GeometryCli, SurfaceInfoMeshShells) {
  const std::string bp = NECKDYN_SOURCE_DIR "/meshes/anatomy/bp3d/";
  std::string out;
  EXPECT_EQ(run("surface info " + bp + "FJ1584.obj", &out), 0) << out;
  EXPECT_NE(out.find("closed: yes"), std::string::npos) << out;
  TriMesh open = shapes::box(1, 1, 1);
  open.f.pop_back();
  const fs::path o = tmpdir() / "open.stl";
  shapes::write(o.string(), shapes::stl_ascii(open));
  EXPECT_EQ(run("surface info " + o.string(), &out), 2);
  EXPECT_NE(out.find(o.string() + ": surface is not closed: 3 open edges"), std::string::npos) << out;
  EXPECT_EQ(run("mesh " + o.string() + " -o " + (tmpdir() / "x.k").string(), &out), 2);
  EXPECT_NE(out.find("3 open edges"), std::string::npos) << out;

  EXPECT_EQ(run("mesh " + (tmpdir() / "missing.obj").string() + " -o " + (tmpdir() / "x.k").string(), &out), 2);
  EXPECT_NE(out.find("missing.obj: no such file"), std::string::npos) << out;
  EXPECT_EQ(run("mesh " + bp + "FJ1584.obj --size 0 -o " + (tmpdir() / "x.k").string(), &out), 2);
  EXPECT_NE(out.find("--size 0: must be positive"), std::string::npos) << out;
  EXPECT_EQ(run("mesh " + bp + "FJ1584.obj --fill 9 -o " + (tmpdir() / "x.k").string(), &out), 2);
  EXPECT_NE(out.find("--fill 9: must be 1 to 8"), std::string::npos) << out;
  EXPECT_EQ(run("mesh " + bp + "FJ1584.obj -o /proc/neckdyn/x.k", &out), 2);
  EXPECT_NE(out.find("neckdyn mesh: error:"), std::string::npos) << out;
  EXPECT_EQ(run("export " + tmpdir().string() + " --format obj", &out), 2);

  const fs::path k1 = tmpdir() / "m1.k", k2 = tmpdir() / "m2.k";
  ASSERT_EQ(run("mesh " + bp + "FJ1584.obj --size 2.5 --pid 12 -o " + k1.string(), &out), 0) << out;
  ASSERT_EQ(run("mesh " + bp + "FJ1584.obj --size 2.5 --pid 12 -o " + k2.string(), &out), 0) << out;
  const std::string a = slurp(k1);
  EXPECT_EQ(a, slurp(k2));
  EXPECT_NE(a.find("$ structure: Right obliquus capitis inferior"), std::string::npos);
  EXPECT_NE(a.find("$ Derived from BodyParts3D, (c) The Database Center for Life Science"), std::string::npos);
  EXPECT_NE(a.find("Attribution-Share Alike 2.1 Japan"), std::string::npos);
  EXPECT_FALSE(cards(a, "*ELEMENT_SOLID").empty());
  // The deck reader takes the include: its mass is the density times the mesh's volume.
  const auto vpos = out.find("volume ");
  ASSERT_NE(vpos, std::string::npos) << out;
  const double volume = std::stod(out.substr(vpos + 7));
  const fs::path deck = tmpdir() / "with_mesh.k";
  std::ofstream(deck) << "*KEYWORD\n*CONTROL_TERMINATION\n     0.001\n*PART\nmuscle\n        12         1         1\n"
                         "*SECTION_SOLID\n         1         1\n*MAT_ELASTIC\n         1   1.0e-06       1.0      0.45\n"
                         "*INCLUDE\n" << k1.string() << "\n*END\n";
  ASSERT_EQ(run("check " + deck.string(), &out), 0) << out;
  const auto mpos = out.find("total mass: ");
  ASSERT_NE(mpos, std::string::npos) << out;
  EXPECT_NEAR(std::stod(out.substr(mpos + 12)), 1.0e-6 * volume, 1e-5 * 1.0e-6 * volume);

  const fs::path sh = tmpdir() / "c2.k";
  ASSERT_EQ(run("shells " + bp + "FJ3177.obj --triangles 800 --pid 3 -o " + sh.string(), &out), 0) << out;
  const std::string s = slurp(sh);
  EXPECT_LE(cards(s, "*ELEMENT_SHELL").size(), 800u);
  EXPECT_NE(s.find("Attribution-Share Alike 2.1 Japan"), std::string::npos);
  EXPECT_EQ(cards(s, "*MAT_RIGID").size(), 2u);
}
