// LS-DYNA ASCII time-history files of `neckdyn run` (docs/outputs.md, "LS-DYNA ASCII files"):
// glstat, nodout, rbdout, deforc, matsum. An independent fixed-column reader, written here from
// the documented layout, is checked first on hand-written samples (tests/data/lsdyna_ascii/),
// then reads the files of small runs, whose values must equal the CSVs of the same run at the
// same times to the printed precision.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "run_folder.hpp"
#include "neckdyn/run/run.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(NECKDYN_TEST_DIR) / "data" / "lsdyna_ascii";
const fs::path kDeck = fs::path(NECKDYN_TEST_DIR) / "decks" / "good" / "lsdyna_ascii" / "rigid_spring.k";

// ---- the reader: fixed columns only -------------------------------------------------------
std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  std::string l;
  while (std::getline(in, l)) v.push_back(l);
  return v;
}
double num(const std::string& l, size_t col, size_t width) {
  if (l.size() < col + width) throw std::runtime_error("short line: '" + l + "'");
  return std::stod(l.substr(col, width));
}
long long inum(const std::string& l, size_t col, size_t width) { return std::stoll(l.substr(col, width)); }
bool starts(const std::string& l, const std::string& p) { return l.compare(0, p.size(), p) == 0; }

struct Header {
  std::string title, version_line;
};
Header header(const std::vector<std::string>& L) {
  Header h;
  h.title = L.at(0).substr(1, 72);
  h.version_line = L.at(1);
  return h;
}

struct NodState {
  long long cycle = 0;
  double time = 0;
  std::map<long long, std::vector<double>> nodes;  // id -> dx dy dz vx vy vz ax ay az x y z
};
std::vector<NodState> read_nodout(const fs::path& p) {
  const auto L = lines_of(p);
  std::vector<NodState> s;
  for (size_t i = 0; i < L.size(); ++i) {
    const std::string& l = L[i];
    const size_t at = l.find("s t e p");
    if (!starts(l, " n o d a l   p r i n t   o u t") || at == std::string::npos) continue;
    NodState st;
    st.cycle = inum(l, at + 7, 8);
    st.time = num(l, l.find("( at time") + 9, 12);
    i += 2;  // blank, column header
    EXPECT_TRUE(starts(L.at(i), " nodal point  x-disp"));
    for (++i; i < L.size() && !L[i].empty(); ++i) {
      std::vector<double> v{num(L[i], 9, 13)};
      for (int k = 1; k < 12; ++k) v.push_back(num(L[i], 22 + 12 * (k - 1), 12));
      st.nodes[inum(L[i], 0, 9)] = v;
    }
    s.push_back(st);
  }
  return s;
}

// glstat: per state, "label" (dots removed) -> value (columns 32..45).
struct GlState {
  std::string dt_line;
  std::map<std::string, double> v;
};
std::string label(const std::string& l, size_t n) {
  std::string s = l.substr(1, n - 1);
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  return s;
}
std::vector<GlState> read_glstat(const fs::path& p) {
  std::vector<GlState> s;
  for (const std::string& l : lines_of(p)) {
    if (starts(l, " dt of cycle")) {
      s.push_back({l, {}});
    } else if (!s.empty() && l.size() >= 46 && l[31] == '.') {
      s.back().v[label(l, 32)] = num(l, 32, 14);
    }
  }
  return s;
}

struct MatState {
  double time = 0;
  // part id -> inten kinen xmom ymom zmom xrbv yrbv zrbv hgeng mass
  std::map<long long, std::vector<double>> parts;
};
std::vector<MatState> read_matsum(const fs::path& p) {
  const auto L = lines_of(p);
  std::vector<MatState> s;
  for (size_t i = 0; i < L.size(); ++i) {
    if (starts(L[i], " time =")) {
      s.push_back({num(L[i], 7, 13), {}});
    } else if (starts(L[i], " mat.#=")) {
      std::vector<double> v;
      EXPECT_EQ(L[i].substr(25, 6), "inten=");
      v = {num(L[i], 31, 13), num(L[i], 55, 13)};
      for (int r = 1; r <= 3; ++r)
        for (size_t c : {7, 31, 55})
          if (r < 3 || c != 7) v.push_back(num(L.at(i + r), c, 13));
      s.back().parts[inum(L[i], 7, 8)] = v;
      i += 3;
    }
  }
  return s;
}

struct DefState {
  double time = 0;
  std::map<long long, std::vector<double>> el;  // id -> fx fy fz resultant change-in-length
};
std::vector<DefState> read_deforc(const fs::path& p) {
  const auto L = lines_of(p);
  std::vector<DefState> s;
  for (size_t i = 2; i < L.size(); ++i) {
    if (starts(L[i], " time.....")) {
      s.push_back({num(L[i], 30, 14), {}});
    } else if (starts(L[i], " spring/damper number")) {
      std::vector<double> v;
      for (int r = 1; r <= 5; ++r) v.push_back(num(L.at(i + r), 30, 14));
      s.back().el[inum(L[i], 30, 10)] = v;
      i += 5;
    }
  }
  return s;
}

struct RbBody {
  bool nodal = false;
  double x[3], gd[6], gv[6], ga[6], D[9], ld[6], lv[6], la[6];
};
struct RbState {
  long long cycle = 0;
  double time = 0;
  std::map<long long, RbBody> b;
};
void six(const std::string& l, const char* lab, double* out, int n = 6) {
  EXPECT_TRUE(starts(l, lab)) << l;
  for (int k = 0; k < n; ++k) out[k] = num(l, 17 + 12 * k, 12);
}
std::vector<RbState> read_rbdout(const fs::path& p) {
  const auto L = lines_of(p);
  std::vector<RbState> s;
  for (size_t i = 0; i < L.size(); ++i) {
    const std::string& l = L[i];
    if (starts(l, "  r i g i d   b o d y   m o t i o n")) {
      EXPECT_EQ(L.at(i - 2), "1");
      RbState st;
      st.cycle = inum(l, l.find("cycle=") + 6, 8);
      st.time = num(l, l.find("time=") + 5, 15);
      s.push_back(st);
    } else if (starts(l, " rigid body") || starts(l, " nodal rigid body")) {
      RbBody b;
      b.nodal = starts(l, " nodal");
      const long long id = inum(l, b.nodal ? 17 : 11, 8);
      six(L.at(i + 2), "   coordinates:  ", b.x, 3);
      six(L.at(i + 3), " displacements:  ", b.gd);
      six(L.at(i + 4), "    velocities:  ", b.gv);
      six(L.at(i + 5), " accelerations:  ", b.ga);
      for (int r = 0; r < 3; ++r) {
        EXPECT_TRUE(starts(L.at(i + 9 + r), "     row " + std::to_string(r + 1)));
        for (int c = 0; c < 3; ++c) b.D[3 * r + c] = num(L.at(i + 9 + r), 10 + 15 * c, 15);
      }
      six(L.at(i + 15), " displacements:  ", b.ld);
      six(L.at(i + 16), "    velocities:  ", b.lv);
      six(L.at(i + 17), " accelerations:  ", b.la);
      s.back().b[id] = b;
      i += 17;
    }
  }
  return s;
}

// ---- CSVs -------------------------------------------------------------------------------
struct Csv {
  std::vector<std::vector<double>> rows;
};
Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    c.rows.push_back(r);
  }
  return c;
}
// Rows of one output time, in file order (times grouped by their first column).
std::vector<std::vector<std::vector<double>>> by_time(const Csv& c) {
  std::vector<std::vector<std::vector<double>>> g;
  for (const auto& r : c.rows) {
    if (g.empty() || g.back().front()[0] != r[0]) g.emplace_back();
    g.back().push_back(r);
  }
  return g;
}

// Equal to the printed precision: `digits` significant digits after rounding (E format with
// digits-1 decimals), plus a tiny slack for the CSV's own 9 digits.
#define EXPECT_PRINTED(ascii, exact, digits)                                                   \
  EXPECT_LE(std::fabs((ascii) - (exact)), 0.5001 * std::pow(10.0, 1 - (digits)) * std::fabs(exact) + 1e-300) \
      << #ascii " = " << (ascii) << " vs " << (exact)

fs::path run(const fs::path& deck, const std::string& name) { return ver::run_into_temp(deck, "neckdyn_lsdyna_ascii_" + name); }

}  // namespace

// ---- the reader on hand-written samples -------------------------------------------------
TEST(LsdynaAsciiReader, ReadsHandWrittenNodout) {
  const auto L = lines_of(kData / "nodout");
  EXPECT_EQ(header(L).title.substr(0, 19), "hand-written sample");
  EXPECT_NE(header(L).version_line.find("ls-dyna (version R11.1     )     date 01/02/2023"), std::string::npos);
  const auto s = read_nodout(kData / "nodout");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].cycle, 120);
  EXPECT_DOUBLE_EQ(s[1].time, 1.0e-3);
  ASSERT_EQ(s[1].nodes.size(), 2u);
  const auto& n = s[1].nodes.at(17);
  const double want[12] = {1.25e-4, -2.0e-5, 3.0e-6, 0.5, -0.25, 15.0, -1000.0, 200.0, 3.0e-7, 1.0001, -2.5, 3.253e-3};
  for (int k = 0; k < 12; ++k) EXPECT_DOUBLE_EQ(n[k], want[k]) << k;
  EXPECT_DOUBLE_EQ(s[1].nodes.at(123456)[7], -12.5);
  EXPECT_DOUBLE_EQ(s[0].nodes.at(123456)[3], -4.5);
}

TEST(LsdynaAsciiReader, ReadsHandWrittenGlstat) {
  const auto s = read_glstat(kData / "glstat");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].dt_line, " dt of cycle     111 is controlled by solid      element      42");
  EXPECT_DOUBLE_EQ(s[1].v.at("time"), 1.0e-3);
  EXPECT_DOUBLE_EQ(s[1].v.at("time step"), 9.0e-6);
  EXPECT_DOUBLE_EQ(s[1].v.at("kinetic energy"), 1.75);
  EXPECT_DOUBLE_EQ(s[1].v.at("internal energy"), 0.7);
  EXPECT_DOUBLE_EQ(s[1].v.at("hourglass energy"), 1.0e-3);
  EXPECT_DOUBLE_EQ(s[1].v.at("spring and damper energy"), 0.05);
  EXPECT_DOUBLE_EQ(s[1].v.at("external work"), -0.04);
  EXPECT_DOUBLE_EQ(s[1].v.at("total energy"), 2.451);
  EXPECT_DOUBLE_EQ(s[1].v.at("total energy / initial energy"), 0.995937);
  EXPECT_DOUBLE_EQ(s[1].v.at("global y velocity"), -0.125);
  EXPECT_DOUBLE_EQ(s[1].v.at("time per zone cycle.(nanosec)"), 123);
  EXPECT_DOUBLE_EQ(s[1].v.at("added mass"), 1.5e-3);
  EXPECT_DOUBLE_EQ(s[1].v.at("percentage increase"), 2.5);
}

TEST(LsdynaAsciiReader, ReadsHandWrittenMatsumDeforcRbdout) {
  const auto m = read_matsum(kData / "matsum");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].time, 1.0e-3);
  const std::vector<double> p2{0.125, 3.5, 1.0, -2.0, 0.5, 0.25, -0.5, 0.125, 1e-4, 4.0};
  EXPECT_EQ(m[0].parts.at(2), p2);
  EXPECT_DOUBLE_EQ(m[0].parts.at(100001)[0], 7.5e-3);  // the %8d id form
  EXPECT_DOUBLE_EQ(m[0].parts.at(100001)[9], 1.5e-2);

  const auto d = read_deforc(kData / "deforc");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[1].time, 2.0e-3);
  const std::vector<double> e101{3.0, -4.0, 0.0, 5.0, 2.5e-3};
  EXPECT_EQ(d[1].el.at(101), e101);
  EXPECT_DOUBLE_EQ(d[1].el.at(1234567890)[4], -1.0e-4);

  const auto r = read_rbdout(kData / "rbdout");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].cycle, 222);
  EXPECT_DOUBLE_EQ(r[0].time, 2.0e-3);
  ASSERT_EQ(r[0].b.size(), 2u);
  EXPECT_FALSE(r[0].b.at(2).nodal);
  EXPECT_TRUE(r[0].b.at(50).nodal);
  const RbBody& b = r[0].b.at(2);
  EXPECT_DOUBLE_EQ(b.x[2], 0.1002);
  EXPECT_DOUBLE_EQ(b.gd[4], 6e-3);
  EXPECT_DOUBLE_EQ(b.gv[4], 3.0);
  EXPECT_DOUBLE_EQ(b.ga[0], -1.5);
  EXPECT_DOUBLE_EQ(b.D[0], 0.99998);
  EXPECT_DOUBLE_EQ(b.D[2], -6.0e-3);
  EXPECT_DOUBLE_EQ(b.D[6], 6.0e-3);
  EXPECT_DOUBLE_EQ(b.lv[0], 0.4988);
  EXPECT_DOUBLE_EQ(b.la[2], 0.26);
}

// ---- the files of runs -------------------------------------------------------------------
TEST(LsdynaAsciiRun, RigidSpringDeckMatchesTheCsvs) {
  const fs::path out = run(kDeck, "rigid");
  for (const char* f : {"glstat", "matsum", "nodout", "rbdout", "deforc"}) {
    ASSERT_TRUE(fs::exists(out / f)) << f;
    const auto L = lines_of(out / f);
    EXPECT_EQ(header(L).title.substr(0, 45), "lsdyna ascii: rigid bodies, spring and damper") << f;
    EXPECT_EQ(header(L).version_line.substr(0, 42), "                         ls-dyna (version ") << f;
  }

  // glstat
  const auto gl = read_glstat(out / "glstat");
  const auto glc = read_csv(out / "glstat.csv");
  ASSERT_GE(gl.size(), 20u);  // t = 0 and every 1 ms to (about) 20 ms
  ASSERT_GE(glc.rows.size(), gl.size());
  // rbdout.csv (for the global velocity): masses of the deck, base 10 (held), block 4.5, nodal body 0.3
  const auto rbc = by_time(read_csv(out / "rbdout.csv"));
  ASSERT_EQ(rbc.size(), gl.size());
  const double e0 = glc.rows[0][6];
  for (size_t k = 0; k < gl.size(); ++k) {
    const auto& c = glc.rows[k];  // time,kinetic,internal,hourglass,damping,external_work,total,energy_error,added_mass,dt
    const auto& v = gl[k].v;
    EXPECT_PRINTED(v.at("time"), c[0], 6);
    EXPECT_PRINTED(v.at("kinetic energy"), c[1], 6);
    EXPECT_PRINTED(v.at("internal energy"), c[2], 6);
    EXPECT_PRINTED(v.at("hourglass energy"), c[3], 6);
    EXPECT_PRINTED(v.at("system damping energy"), c[4], 6);
    EXPECT_PRINTED(v.at("external work"), c[5], 6);
    EXPECT_PRINTED(v.at("total energy"), c[6], 6);
    EXPECT_PRINTED(v.at("time step"), c[9], 6);
    EXPECT_EQ(v.at("sliding interface energy"), 0.0);
    const double den = e0 + c[5];
    EXPECT_PRINTED(v.at("total energy / initial energy"), den != 0 ? c[6] / den : 1.0, 6);
    double p[3] = {0, 0, 0};
    for (const auto& r : rbc[k]) {
      const double mass = r[1] == 1 ? 10.0 : r[1] == 2 ? 4.5 : 0.3;
      for (int j = 0; j < 3; ++j) p[j] += mass * r[5 + j];
    }
    EXPECT_PRINTED(v.at("global x velocity"), p[0] / 14.8, 6);
    EXPECT_PRINTED(v.at("global z velocity"), p[2] / 14.8, 6);
    EXPECT_EQ(gl[k].dt_line.substr(0, 12), " dt of cycle");
    EXPECT_EQ(v.count("added mass"), 0u);  // no mass scaling in this deck
  }

  // matsum: parts 1 (base), 2 (block), 11 (springs), 12 (damper)
  const auto ms = read_matsum(out / "matsum");
  const auto msc = by_time(read_csv(out / "matsum.csv"));
  ASSERT_EQ(ms.size(), gl.size());
  ASSERT_EQ(msc.size(), ms.size());
  for (size_t k = 0; k < ms.size(); ++k) {
    EXPECT_PRINTED(ms[k].time, msc[k][0][0], 5);
    ASSERT_EQ(ms[k].parts.size(), msc[k].size());
    for (const auto& r : msc[k]) {  // time,part,internal,kinetic,hourglass,mass
      const auto& a = ms[k].parts.at(static_cast<long long>(r[1]));
      EXPECT_PRINTED(a[0], r[2], 5);
      EXPECT_PRINTED(a[1], r[3], 5);
      EXPECT_PRINTED(a[8], r[4], 5);
      EXPECT_PRINTED(a[9], r[5], 5);
    }
    // the block's rigid-body velocity and momentum, from rbdout.csv
    for (const auto& r : rbc[k])
      if (r[1] == 2)
        for (int j = 0; j < 3; ++j) {
          EXPECT_PRINTED(ms[k].parts.at(2)[5 + j], r[5 + j], 5);
          EXPECT_PRINTED(ms[k].parts.at(2)[2 + j], ms[k].parts.at(2)[9] * r[5 + j], 4);
        }
  }

  // rbdout
  const auto rb = read_rbdout(out / "rbdout");
  ASSERT_EQ(rb.size(), gl.size());
  for (size_t k = 0; k < rb.size(); ++k) {
    EXPECT_PRINTED(rb[k].time, rbc[k][0][0], 7);
    ASSERT_EQ(rb[k].b.size(), 3u);
    EXPECT_TRUE(rb[k].b.at(50).nodal);
    EXPECT_FALSE(rb[k].b.at(2).nodal);
    for (const auto& r : rbc[k]) {  // time,part,x,y,z,vx,vy,vz,ax,ay,az,wx,wy,wz,alphax,...,r11..r33
      const RbBody& b = rb[k].b.at(static_cast<long long>(r[1]));
      const double* R = &r[17];
      double trace = R[0] + R[4] + R[8];
      double angle = std::acos(std::max(-1.0, std::min(1.0, 0.5 * (trace - 1.0))));
      double rot = std::sqrt(b.gd[3] * b.gd[3] + b.gd[4] * b.gd[4] + b.gd[5] * b.gd[5]);
      EXPECT_NEAR(rot, angle, 1e-4 * angle + 1e-9);
      for (int j = 0; j < 3; ++j) {
        EXPECT_PRINTED(b.x[j], r[2 + j], 5);
        EXPECT_PRINTED(b.gd[j], r[2 + j] - rbc[0][&r - &rbc[k][0]][2 + j], 4);
        EXPECT_PRINTED(b.gv[j], r[5 + j], 5);
        EXPECT_PRINTED(b.gv[3 + j], r[11 + j], 5);
        EXPECT_PRINTED(b.ga[j], r[8 + j], 5);
        EXPECT_PRINTED(b.ga[3 + j], r[14 + j], 5);
        // direction cosines: row i = column i of R; local = R^T global
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.D[3 * j + c], R[3 * c + j], 5.001e-5 * std::fabs(R[3 * c + j]) + 1e-12);
        const double lv = R[j] * r[5] + R[3 + j] * r[6] + R[6 + j] * r[7];
        const double lw = R[j] * r[11] + R[3 + j] * r[12] + R[6 + j] * r[13];
        EXPECT_NEAR(b.lv[j], lv, 5.001e-5 * std::fabs(lv) + 1e-9 * (std::fabs(r[5]) + std::fabs(r[6]) + std::fabs(r[7])));
        EXPECT_NEAR(b.lv[3 + j], lw, 5.001e-5 * std::fabs(lw) + 1e-9 * (std::fabs(r[11]) + std::fabs(r[12]) + std::fabs(r[13])));
      }
    }
  }
  // The block spins about y at 3 rad/s (and x at 1): it has turned by the end.
  EXPECT_GT(std::fabs(rb.back().b.at(2).gd[4]), 0.01);

  // deforc
  const auto df = read_deforc(out / "deforc");
  const auto dfc = by_time(read_csv(out / "deforc.csv"));
  ASSERT_EQ(df.size(), gl.size());
  ASSERT_EQ(dfc.size(), df.size());
  for (size_t k = 0; k < df.size(); ++k) {
    EXPECT_PRINTED(df[k].time, dfc[k][0][0], 6);
    ASSERT_EQ(df[k].el.size(), 3u);
    for (size_t e = 0; e < dfc[k].size(); ++e) {  // time,element,length,velocity,force,activation
      const auto& r = dfc[k][e];
      const auto& a = df[k].el.at(static_cast<long long>(r[1]));
      EXPECT_PRINTED(a[3], r[4], 6);
      EXPECT_NEAR(a[4], r[2] - dfc[0][e][2], 5e-6 * std::fabs(r[2] - dfc[0][e][2]) + 1e-8 * r[2]);
      const double fn = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      EXPECT_NEAR(fn, std::fabs(r[4]), 2e-5 * std::fabs(r[4]) + 1e-300);
    }
  }
  EXPECT_GT(std::fabs(df.back().el.at(101)[3]), 0.0);

  // nodout: node 17 on the block, 31 on the nodal rigid body
  const auto nd = read_nodout(out / "nodout");
  const auto ndc = by_time(read_csv(out / "nodout.csv"));
  ASSERT_EQ(nd.size(), gl.size());
  ASSERT_EQ(ndc.size(), nd.size());
  for (size_t k = 0; k < nd.size(); ++k) {
    EXPECT_PRINTED(nd[k].time, ndc[k][0][0], 6);
    EXPECT_EQ(nd[k].cycle, gl[k].dt_line.size() > 20 ? std::stoll(gl[k].dt_line.substr(12, 8)) : -1);
    for (const auto& r : ndc[k]) {  // time,node,x,y,z,dx,dy,dz,vx,vy,vz,ax,ay,az
      const auto& a = nd[k].nodes.at(static_cast<long long>(r[1]));
      for (int j = 0; j < 3; ++j) {
        EXPECT_PRINTED(a[j], r[5 + j], 5);
        EXPECT_PRINTED(a[3 + j], r[8 + j], 5);
        EXPECT_PRINTED(a[6 + j], r[11 + j], 5);
        EXPECT_PRINTED(a[9 + j], r[2 + j], 5);
      }
    }
  }
}

// Three rigid unit cubes merged by (lead 1, constrained 2) and then (lead 3, constrained 2): one
// body (part 3 heads it, since the second merge puts the group of 1 and 2 under 3), launched at
// vx = 2 m/s with no load. Every one of the three parts moves with that body, so matsum gives
// each x-rbv = 2 at every state; the body's mass, 3 x 1000 kg (rho 1000 in a 1 m cube), is
// booked on its head part 3 (x-mom 6000), the others carry none.
TEST(LsdynaAsciiRun, MatsumGivesEveryMergedPartItsBodysVelocity) {
  std::string deck =
      "*KEYWORD\n*CONTROL_TERMINATION\n1.0e-3\n*CONTROL_TIMESTEP\n1.0e-4\n*DATABASE_MATSUM\n2.5e-4\n"
      "*SECTION_SOLID\n1,1\n*MAT_RIGID\n1,1000.0,1.0e9,0.3\n0,0,0\n*NODE\n";
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 8; ++k) {
      const int x = 2 * c + ((k == 1 || k == 2 || k == 5 || k == 6) ? 1 : 0);
      const int y = (k == 2 || k == 3 || k == 6 || k == 7) ? 1 : 0;
      deck += std::to_string(10 * c + k + 1) + "," + std::to_string(x) + "," + std::to_string(y) + "," +
              std::to_string(k >= 4 ? 1 : 0) + "\n";
    }
  for (int c = 0; c < 3; ++c) {
    const std::string pid = std::to_string(c + 1);
    deck += "*PART\ncube " + pid + "\n" + pid + ",1,1\n*ELEMENT_SOLID\n" + pid + "," + pid + "\n";
    for (int k = 0; k < 8; ++k) deck += std::to_string(10 * c + k + 1) + (k < 7 ? "," : "\n");
  }
  deck += "*CONSTRAINED_RIGID_BODIES\n1,2\n3,2\n*INITIAL_VELOCITY_RIGID_BODY\n3,2.0,0,0,0,0,0\n*END\n";
  const fs::path path = fs::temp_directory_path() / "neckdyn_lsdyna_ascii_merged.k";
  { std::ofstream(path) << deck; }
  const fs::path out = run(path, "merged");
  const auto ms = read_matsum(out / "matsum");
  ASSERT_GE(ms.size(), 4u);  // t = 0, 0.25, 0.5, 0.75, 1 ms
  for (const MatState& st : ms) {
    ASSERT_EQ(st.parts.size(), 3u);
    for (long long pid : {1, 2, 3}) {
      const auto& a = st.parts.at(pid);  // inten kinen xmom ymom zmom xrbv yrbv zrbv hgeng mass
      const double mass = pid == 3 ? 3000.0 : 0.0;
      EXPECT_DOUBLE_EQ(a[5], 2.0) << "part " << pid << " at t = " << st.time;
      EXPECT_DOUBLE_EQ(a[6], 0.0);
      EXPECT_DOUBLE_EQ(a[9], mass) << "part " << pid;
      EXPECT_DOUBLE_EQ(a[2], 2.0 * mass) << "part " << pid;
    }
  }
}

// The muscle-block example: a deformable model (nodout of solid nodes, matsum of a solid part).
TEST(LsdynaAsciiRun, ExampleBlockMatchesTheCsvs) {
  const fs::path out = run(fs::path(NECKDYN_SOURCE_DIR) / "cases" / "example_block.k", "block");
  EXPECT_FALSE(fs::exists(out / "rbdout"));  // no rigid bodies, no *DATABASE_RBDOUT
  EXPECT_FALSE(fs::exists(out / "deforc"));
  const auto nd = read_nodout(out / "nodout");
  const auto ndc = by_time(read_csv(out / "nodout.csv"));
  ASSERT_GT(nd.size(), 10u);
  ASSERT_EQ(ndc.size(), nd.size());
  for (size_t k = 0; k < nd.size(); ++k) {
    EXPECT_PRINTED(nd[k].time, ndc[k][0][0], 6);
    ASSERT_EQ(nd[k].nodes.size(), ndc[k].size());
    for (const auto& r : ndc[k]) {
      const auto& a = nd[k].nodes.at(static_cast<long long>(r[1]));
      for (int j = 0; j < 3; ++j) {
        EXPECT_PRINTED(a[j], r[5 + j], 5);
        EXPECT_PRINTED(a[3 + j], r[8 + j], 5);
        EXPECT_PRINTED(a[6 + j], r[11 + j], 5);
        EXPECT_PRINTED(a[9 + j], r[2 + j], 5);
      }
    }
  }
  const auto ms = read_matsum(out / "matsum");
  const auto msc = by_time(read_csv(out / "matsum.csv"));
  ASSERT_EQ(ms.size(), msc.size());
  for (size_t k = 0; k < ms.size(); ++k)
    for (const auto& r : msc[k]) {
      const auto& a = ms[k].parts.at(static_cast<long long>(r[1]));
      EXPECT_PRINTED(a[0], r[2], 5);
      EXPECT_PRINTED(a[1], r[3], 5);
      EXPECT_PRINTED(a[9], r[5], 5);
    }
  const auto gl = read_glstat(out / "glstat");
  const auto glc = read_csv(out / "glstat.csv");
  ASSERT_GT(gl.size(), 10u);
  for (size_t k = 0; k < gl.size(); ++k) {
    EXPECT_PRINTED(gl[k].v.at("internal energy"), glc.rows[k][2], 6);
    EXPECT_PRINTED(gl[k].v.at("external work"), glc.rows[k][5], 6);
  }
  EXPECT_GT(gl.back().v.at("internal energy"), 0.0);
}

// Without *DATABASE_ cards no LS-DYNA file is written (the CSVs still are).
TEST(LsdynaAsciiRun, NoCardsNoFiles) {
  const fs::path out = run(fs::path(NECKDYN_TEST_DIR) / "decks" / "good" / "neck" / "free_rotation.k", "nocards");
  EXPECT_TRUE(fs::exists(out / "glstat.csv"));
  for (const char* f : {"glstat", "matsum", "nodout", "rbdout", "deforc"}) EXPECT_FALSE(fs::exists(out / f)) << f;
}
