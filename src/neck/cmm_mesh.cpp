// CMM muscle solids: each fascicle a cross-section swept along its path (docs/model/cmm.md).
//
// Section: an m x m grid of quads blended towards a disc (the core), then nr rings of quads out
// to a polygon of 4m nodes on a circle (nr = 0: the core alone). All quads, so the solid is made
// of 8-node hexa only: a one-point hexa costs a quarter of a (selective) wedge per cycle
// (docs/performance.md). The template is chosen per fascicle from the section area so that the
// in-plane edges are closest to kTargetEdge; stations are spaced about one mean in-plane edge
// along the path, with a station exactly at every locked intermediate point. Sections are
// oriented by a rotation-minimising frame (double reflection) so they do not twist, and scaled
// (one scale per fascicle) until the exact element volumes sum to share * target_mass / rho.
#include "cmm_mesh.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

namespace neckdyn::neck {

namespace cmm {
namespace {

using V3 = Eigen::Vector3d;
using Hex = std::array<std::array<double, 3>, 8>;

// Natural coordinates of the LS-DYNA hexa nodes.
constexpr int kXi[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

Eigen::Matrix3d jacobian(const Hex& x, double r, double s, double t, double dN[8][3]) {
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 8; ++a) {
    const double xa = kXi[a][0], ya = kXi[a][1], za = kXi[a][2];
    dN[a][0] = 0.125 * xa * (1 + ya * s) * (1 + za * t);
    dN[a][1] = 0.125 * ya * (1 + xa * r) * (1 + za * t);
    dN[a][2] = 0.125 * za * (1 + xa * r) * (1 + ya * s);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J(i, j) += x[a][i] * dN[a][j];
  }
  return J;
}

std::string side_letter(const Muscle& m) { return m.side == 0 ? "L" : "R"; }

std::string token(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == ' ' || c == '\t') c = '_';
  return t.empty() ? "muscle" : t;
}

V3 v3(const Vec3& a) { return {a[0], a[1], a[2]}; }

}  // namespace

double shear_modulus() { return 0.5 * (kMu[0] * kAlpha[0] + kMu[1] * kAlpha[1]); }
double bulk_modulus(double pr) { return 2.0 * shear_modulus() * (1.0 + pr) / (3.0 * (1.0 - 2.0 * pr)); }
double wave_speed(double pr) { return std::sqrt((bulk_modulus(pr) + 4.0 / 3.0 * shear_modulus()) / kRho); }

double hexa_volume(const Hex& x) {
  const double g = 1.0 / std::sqrt(3.0);
  double dN[8][3];
  double v = 0;
  for (int q = 0; q < 8; ++q) v += jacobian(x, g * kXi[q][0], g * kXi[q][1], g * kXi[q][2], dN).determinant();
  return v;
}

double hexa_min_corner_jacobian(const Hex& x) {
  double dN[8][3];
  double mn = jacobian(x, 0, 0, 0, dN).determinant();
  for (int a = 0; a < 8; ++a) mn = std::min(mn, jacobian(x, kXi[a][0], kXi[a][1], kXi[a][2], dN).determinant());
  return mn;
}

// The solver's characteristic length at rest (docs/theory.md, "Stable time step"):
// l = 1 / sqrt(2 sum_a |Bbar0_a|^2), Bbar0 the volume-mean gradient (2x2x2 Gauss, exact).
double hexa_lchar(const Hex& x) {
  const double g = 1.0 / std::sqrt(3.0);
  double dN[8][3];
  Eigen::Matrix<double, 8, 3> B = Eigen::Matrix<double, 8, 3>::Zero();
  double V = 0;
  for (int q = 0; q < 8; ++q) {
    const Eigen::Matrix3d J = jacobian(x, g * kXi[q][0], g * kXi[q][1], g * kXi[q][2], dN);
    const double w = J.determinant();
    const Eigen::Matrix3d Jit = J.inverse().transpose();
    for (int a = 0; a < 8; ++a) B.row(a) += w * (Jit * V3(dN[a][0], dN[a][1], dN[a][2])).transpose();
    V += w;
  }
  B /= V;
  return 1.0 / std::sqrt(2.0 * B.squaredNorm());
}

SectionTemplate make_section(int m, int nr) {
  SectionTemplate t;
  t.m = m;
  t.nr = nr;
  const double a = nr == 0 ? 1.0 : 1.0 / (2.0 * nr / m + 1.1);  // core half-size
  const double beta = m >= 2 ? 0.5 : 0.0;                       // blend square -> disc
  auto core = [&](int i, int j) { return i + (m + 1) * j; };
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) {
      const double x = -1.0 + 2.0 * i / m, y = -1.0 + 2.0 * j / m;
      const double ex = x * std::sqrt(1.0 - 0.5 * y * y), ey = y * std::sqrt(1.0 - 0.5 * x * x);
      t.uv.push_back({a * ((1 - beta) * x + beta * ex), a * ((1 - beta) * y + beta * ey)});
    }
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) t.quads.push_back({core(i, j), core(i + 1, j), core(i + 1, j + 1), core(i, j + 1)});
  // Core boundary, counter-clockwise from (-1,-1).
  std::vector<int> loop;
  for (int i = 0; i < m; ++i) loop.push_back(core(i, 0));
  for (int j = 0; j < m; ++j) loop.push_back(core(m, j));
  for (int i = m; i > 0; --i) loop.push_back(core(i, m));
  for (int j = m; j > 0; --j) loop.push_back(core(0, j));
  const int nb = static_cast<int>(loop.size());
  std::vector<int> prev = loop;
  for (int r = 1; r <= nr; ++r) {
    std::vector<int> layer;
    const double f = static_cast<double>(r) / nr;
    for (int k = 0; k < nb; ++k) {
      const auto& b = t.uv[loop[k]];
      const double th = std::atan2(b[1], b[0]);
      layer.push_back(static_cast<int>(t.uv.size()));
      t.uv.push_back({b[0] + f * (std::cos(th) - b[0]), b[1] + f * (std::sin(th) - b[1])});
    }
    for (int k = 0; k < nb; ++k) {
      const int k1 = (k + 1) % nb;
      t.quads.push_back({prev[k], layer[k], layer[k1], prev[k1]});
    }
    prev = layer;
  }
  t.edge_min = std::numeric_limits<double>::max();
  double esum = 0;
  int ecount = 0;
  for (const auto& q : t.quads) {
    double A = 0;
    for (int c = 0; c < 4; ++c) {
      const auto& p = t.uv[q[c]];
      const auto& n = t.uv[q[(c + 1) % 4]];
      A += 0.5 * (p[0] * n[1] - n[0] * p[1]);
      const double e = std::hypot(n[0] - p[0], n[1] - p[1]);
      t.edge_min = std::min(t.edge_min, e);
      t.edge_max = std::max(t.edge_max, e);
      esum += e;
      ++ecount;
    }
    if (!(A > 0)) throw BuildError(fmt::format("CMM section template m={} nr={}: quad with area {} <= 0", m, nr, A));
    t.area += A;
  }
  t.edge_mean = esum / ecount;
  return t;
}

SectionTemplate choose_section(double area, double edge) {
  SectionTemplate best;
  double best_score = std::numeric_limits<double>::max();
  for (int nr = 0; nr <= 5; ++nr)
    for (int m = 1; m <= 12; ++m) {
      if (nr == 0 && m > 3) continue;
      SectionTemplate t = make_section(m, nr);
      const double s = std::sqrt(area / t.area);
      // Templates inside the 2-5 mm rule first (a penalty of 10 for leaving it), then the edges
      // closest to `edge` in the log measure, then the fewest quads.
      const bool inside = s * t.edge_min >= kMinEdge && s * t.edge_max <= kMaxEdge;
      const double score = std::max(std::log(edge / (s * t.edge_min)), std::log(s * t.edge_max / edge)) +
                           (inside ? 0.0 : 10.0);
      if (score < best_score - 1e-9 ||
          (score < best_score + 1e-9 && t.quads.size() < best.quads.size())) {
        best_score = score;
        best = std::move(t);
      }
    }
  return best;
}

namespace {

struct Station {
  V3 x;
  int bone = -1;  // tied to this bone, -1 free
};

V3 polyline_at(const std::vector<V3>& P, const std::vector<double>& s, double at) {
  size_t i = 0;
  while (i + 2 < P.size() && s[i + 1] < at) ++i;
  const double f = (at - s[i]) / (s[i + 1] - s[i]);
  return P[i] + f * (P[i + 1] - P[i]);
}

}  // namespace

MuscleDetail emit_muscle_detail(const Muscle& m, DeckWriter& mesh) {
  const int key = m.key();
  const int64_t pid = ids::muscle_solid_pid(key);
  const int64_t base = ids::muscle_node_base(key);
  const std::string who = fmt::format("CMM muscle {} ({}, key {})", m.name, side_letter(m), key);
  auto fail = [&](const std::string& msg) -> void { throw BuildError(who + ": " + msg); };

  if (m.fascicles.empty()) fail("no fascicles");
  if (!(m.target_mass_g > 0)) fail(fmt::format("target mass {} g is not positive", m.target_mass_g));
  double share_sum = 0;
  for (const auto& f : m.fascicles) {
    if (!(f.share > 0)) fail(fmt::format("fascicle {}: volume share {} is not positive", f.name, f.share));
    share_sum += f.share;
  }
  const double V_total = m.target_mass_g * 1e-3 / kRho;

  MuscleDetail det;
  std::vector<Vec3> nodes;                      // by local index (id = base + 1 + index)
  std::vector<std::array<int64_t, 8>> elems;    // local node indices
  std::map<int, std::vector<int64_t>> tied;     // bone -> node ids
  det.min_lchar = std::numeric_limits<double>::max();
  det.stats.min_edge_m = std::numeric_limits<double>::max();

  for (const auto& fas : m.fascicles) {
    const std::string fw = fmt::format("fascicle {}", fas.name);
    if (fas.points.size() < 2) fail(fw + ": fewer than 2 path points");
    if (fas.bone.size() != fas.points.size())
      fail(fmt::format("{}: {} bone entries for {} points", fw, fas.bone.size(), fas.points.size()));
    const size_t np = fas.points.size();
    for (size_t i = 0; i < np; ++i) {
      const int b = fas.bone[i];
      const bool end = i == 0 || i + 1 == np;
      if ((end && (b < 0 || b >= ids::kBones)) || (!end && (b < -1 || b >= ids::kBones)))
        fail(fmt::format("{}: point {} has bone index {} (expected {})", fw, i, b, end ? "0..8" : "-1..8"));
    }
    std::vector<V3> P;
    std::vector<double> s{0.0};
    for (const auto& p : fas.points) P.push_back(v3(p));
    for (size_t i = 1; i < np; ++i) {
      const double d = (P[i] - P[i - 1]).norm();
      if (!(d > 1e-6)) fail(fmt::format("{}: path points {} and {} coincide ({} m apart)", fw, i - 1, i, d));
      s.push_back(s.back() + d);
    }
    const double L = s.back();
    const double Vf = V_total * fas.share / share_sum;
    const SectionTemplate sec = choose_section(Vf / L, kTargetEdge);
    const double scale0 = std::sqrt(Vf / L / sec.area);
    const double spacing = std::clamp(scale0 * sec.edge_mean, kMinStation, kMaxStation);

    FascicleInfo info;
    info.name = fas.name;
    info.m = sec.m;
    info.nr = sec.nr;
    info.quads = static_cast<int>(sec.quads.size());
    info.length = L;

    // Break points: the ends and the kept locked intermediate points (exact polyline vertices).
    struct Brk { double s; V3 x; int bone; };
    std::vector<Brk> brk{{0.0, P[0], fas.bone[0]}};
    for (size_t i = 1; i + 1 < np; ++i) {
      if (fas.bone[i] < 0) continue;
      if (s[i] - brk.back().s < 0.5 * spacing || L - s[i] < 0.5 * spacing) {
        info.dropped_locks.push_back(static_cast<int>(i));
        continue;
      }
      brk.push_back({s[i], P[i], fas.bone[i]});
    }
    brk.push_back({L, P[np - 1], fas.bone[np - 1]});
    // Turning angle of the path inside each span: the outer fibres of a bent section are longer
    // than the axis by about r_outer * angle, so the span is divided by its outer length.
    double r_outer = 0;
    for (const auto& p : sec.uv) r_outer = std::max(r_outer, scale0 * std::hypot(p[0], p[1]));
    auto turning = [&](double s0, double s1) {
      double a = 0;
      for (size_t i = 1; i + 1 < np; ++i) {
        if (s[i] <= s0 + 1e-12 || s[i] >= s1 - 1e-12) continue;
        const V3 d0 = (P[i] - P[i - 1]).normalized(), d1 = (P[i + 1] - P[i]).normalized();
        a += std::acos(std::clamp(d0.dot(d1), -1.0, 1.0));
      }
      return a;
    };
    std::vector<Station> st{{brk[0].x, brk[0].bone}};
    for (size_t b = 0; b + 1 < brk.size(); ++b) {
      const double len = brk[b + 1].s - brk[b].s;
      const double len_outer = len + r_outer * turning(brk[b].s, brk[b + 1].s);
      const int nseg = std::max({1, static_cast<int>(std::lround(len_outer / spacing)),
                                 static_cast<int>(std::ceil(len_outer / kMaxEdge - 1e-9))});
      for (int q = 1; q < nseg; ++q) st.push_back({polyline_at(P, s, brk[b].s + len * q / nseg), -1});
      st.push_back({brk[b + 1].x, brk[b + 1].bone});
    }
    const int ns = static_cast<int>(st.size());
    info.stations = ns;

    // Tangents (chords through the neighbouring stations) and rotation-minimising frames.
    std::vector<V3> T(ns), R(ns);
    for (int k = 0; k < ns; ++k) {
      const V3 d = st[std::min(k + 1, ns - 1)].x - st[std::max(k - 1, 0)].x;
      T[k] = d.normalized();
    }
    {
      // Initial normal: the global axis least aligned with the tangent (x before y before z).
      int ax = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(T[0](i)) < std::abs(T[0](ax)) - 1e-12) ax = i;
      V3 e = V3::Zero();
      e(ax) = 1.0;
      R[0] = (e - e.dot(T[0]) * T[0]).normalized();
    }
    for (int k = 0; k + 1 < ns; ++k) {  // double reflection (Wang et al. 2008)
      const V3 v1 = st[k + 1].x - st[k].x;
      const double c1 = v1.dot(v1);
      const V3 rL = R[k] - (2.0 / c1) * v1.dot(R[k]) * v1;
      const V3 tL = T[k] - (2.0 / c1) * v1.dot(T[k]) * v1;
      const V3 v2 = T[k + 1] - tL;
      const double c2 = v2.dot(v2);
      V3 r = c2 > 1e-30 ? V3(rL - (2.0 / c2) * v2.dot(rL) * v2) : rL;
      R[k + 1] = (r - r.dot(T[k + 1]) * T[k + 1]).normalized();
    }
    const int nq = static_cast<int>(sec.uv.size());
    auto position = [&](int k, int n, double sc) -> V3 {
      const V3 e2 = T[k].cross(R[k]);
      return st[k].x + sc * (sec.uv[n][0] * R[k] + sec.uv[n][1] * e2);
    };
    auto hex_of = [&](int k, const std::array<int, 4>& q, double sc) {
      Hex h;
      for (int c = 0; c < 4; ++c) {
        const V3 a = position(k, q[c], sc), b = position(k + 1, q[c], sc);
        h[c] = {a(0), a(1), a(2)};
        h[c + 4] = {b(0), b(1), b(2)};
      }
      return h;
    };
    auto volume = [&](double sc) {
      double v = 0;
      for (int k = 0; k + 1 < ns; ++k)
        for (const auto& q : sec.quads) v += hexa_volume(hex_of(k, q, sc));
      return v;
    };
    // V(sc) = a2 sc^2 + a3 sc^3 exactly; a few fixed-point steps reach round-off.
    double sc = scale0;
    for (int it = 0; it < 60; ++it) {
      const double v = volume(sc);
      if (!(v > 0)) fail(fmt::format("{}: swept volume {} m^3 is not positive", fw, v));
      const double f = std::sqrt(Vf / v);
      sc *= f;
      if (std::abs(f - 1.0) < 1e-15) break;
    }
    info.scale = sc;

    // Nodes and elements.
    const int64_t n0 = static_cast<int64_t>(nodes.size());
    for (int k = 0; k < ns; ++k) {
      for (int n = 0; n < nq; ++n) {
        const V3 x = position(k, n, sc);
        nodes.push_back({x(0), x(1), x(2)});
        if (st[k].bone >= 0) tied[st[k].bone].push_back(base + 1 + static_cast<int64_t>(nodes.size()) - 1);
      }
      if (st[k].bone >= 0) {
        info.tied_stations.push_back(k);
        info.tied_bones.push_back(st[k].bone);
      }
    }
    for (int k = 0; k + 1 < ns; ++k)
      for (const auto& q : sec.quads) {
        const Hex h = hex_of(k, q, sc);
        const int64_t eid = base + 1 + static_cast<int64_t>(elems.size());
        const double jmin = hexa_min_corner_jacobian(h);
        const double v = hexa_volume(h);
        if (!(jmin > 0) || !(v > 0))
          fail(fmt::format("{}: element {} (between stations {} and {}) has a non-positive Jacobian "
                           "(min corner det J {:.3e}, volume {:.3e} m^3): the path bends too sharply "
                           "for the section (radius {:.4g} m)",
                           fw, eid, k, k + 1, jmin, v, sc));
        info.volume += v;
        std::array<int64_t, 8> e{};
        for (int c = 0; c < 4; ++c) {
          e[c] = n0 + k * nq + q[c];
          e[c + 4] = n0 + (k + 1) * nq + q[c];
        }
        elems.push_back(e);
        const double lc = hexa_lchar(h);
        if (lc < det.min_lchar) {
          det.min_lchar = lc;
          det.min_lchar_eid = eid;
        }
        static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                              {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
        for (const auto& ed : kEdges) {
          const double l = std::hypot(h[ed[0]][0] - h[ed[1]][0], h[ed[0]][1] - h[ed[1]][1], h[ed[0]][2] - h[ed[1]][2]);
          det.stats.min_edge_m = std::min(det.stats.min_edge_m, l);
          det.stats.max_edge_m = std::max(det.stats.max_edge_m, l);
        }
      }
    det.stats.volume_m3 += info.volume;
    det.fascicles.push_back(std::move(info));
  }
  if (nodes.size() >= static_cast<size_t>(kSpringNodeOffset))
    fail(fmt::format("{} nodes exceed the CMM id range of {} per muscle", nodes.size(), kSpringNodeOffset));
  if (elems.size() >= 100000) fail(fmt::format("{} elements exceed the id range of 99999 per muscle", elems.size()));
  det.stats.hexa = static_cast<int>(elems.size());
  det.stats.wedges = 0;
  det.stats.nodes = static_cast<int>(nodes.size());
  det.dt_estimate = kTssfac * det.min_lchar / wave_speed();

  // ---- deck text
  const std::string nm = token(m.name);
  mesh.comment(fmt::format("CMM solid of {} ({}), part {}: {} fascicle(s), {} hexa, {} nodes, volume {:.6g} cm^3 "
                           "= {:.6g} g (target {:.6g} g)",
                           m.name, side_letter(m), pid, m.fascicles.size(), det.stats.hexa, det.stats.nodes,
                           det.stats.volume_m3 * 1e6, det.stats.volume_m3 * kRho * 1e3, m.target_mass_g));
  for (const auto& f : det.fascicles) {
    std::string ties;
    for (size_t i = 0; i < f.tied_stations.size(); ++i)
      ties += fmt::format(" {}@{}", ids::bone_name(f.tied_bones[i]), f.tied_stations[i]);
    mesh.comment(fmt::format("  fascicle {}: length {:.4g} mm, section m={} nr={} ({} quads, scale {:.4g} mm), "
                             "{} stations, volume {:.5g} cm^3, ties (bone@station):{}",
                             f.name, f.length * 1e3, f.m, f.nr, f.quads, f.scale * 1e3, f.stations,
                             f.volume * 1e6, ties));
    for (int i : f.dropped_locks)
      mesh.comment(fmt::format("  fascicle {}: lock of path point {} ({}) not tied: closer than half a station "
                               "spacing to the previous tie or the end",
                               f.name, i, ids::bone_name(m.fascicles[&f - det.fascicles.data()].bone[i])));
  }
  mesh.directive(fmt::format("MUSCLE {} {} {}", pid, nm, side_letter(m)));
  mesh.keyword("PART");
  mesh.line(fmt::format("cmm {} {}", nm, side_letter(m)));
  mesh.card({pid, ids::kMuscleSection, pid, int64_t{0}, kHourglassId});
  mesh.keyword("NODE");
  for (size_t i = 0; i < nodes.size(); ++i) mesh.node(base + 1 + static_cast<int64_t>(i), nodes[i]);
  mesh.keyword("ELEMENT_SOLID");
  for (size_t e = 0; e < elems.size(); ++e) {
    std::array<int64_t, 8> n{};
    for (int c = 0; c < 8; ++c) n[c] = base + 1 + elems[e][c];
    mesh.hexa(base + 1 + static_cast<int64_t>(e), pid, n);
  }
  // End plates and locked sections: one node set per bone (a node is in one set only).
  for (const auto& [bone, ns] : tied) {
    const int64_t sid = ids::muscle_set(key, bone);
    mesh.node_set(sid, ns, fmt::format("cmm {} {} tied to {}", nm, side_letter(m), ids::bone_name(bone)));
  }
  if (!tied.empty()) {
    mesh.keyword("CONSTRAINED_EXTRA_NODES_SET");
    for (const auto& [bone, ns] : tied) mesh.card({ids::bone_pid(bone), ids::muscle_set(key, bone), int64_t{1}});
  }
  return det;
}

std::vector<std::string> report(const std::vector<Muscle>& muscles, const std::vector<MuscleDetail>& details) {
  std::vector<std::string> out;
  out.push_back(fmt::format("CMM solids (rho {} kg/m^3, PR {}, c {:.1f} m/s, TSSFAC {}):", kRho, kPoisson,
                            wave_speed(), kTssfac));
  out.push_back(fmt::format("  {:<28} {:>1} {:>3} {:>6} {:>6} {:>9} {:>8} {:>8} {:>8} {:>8} {:>6} {:>6} {:>6} {:>7}",
                            "muscle", "s", "fas", "hexa", "nodes", "vol cm3", "mass g", "target", "len mm",
                            "target", "emin", "emax", "lchar", "dt us"));
  int hexa = 0, nodes = 0;
  double lmin = std::numeric_limits<double>::max();
  std::string lmin_who;
  for (size_t i = 0; i < muscles.size() && i < details.size(); ++i) {
    const auto& m = muscles[i];
    const auto& d = details[i];
    hexa += d.stats.hexa;
    nodes += d.stats.nodes;
    if (d.min_lchar < lmin) {
      lmin = d.min_lchar;
      lmin_who = fmt::format("{} ({})", m.name, side_letter(m));
    }
    double len = 0;
    for (const auto& f : d.fascicles) len += f.length;
    out.push_back(fmt::format("  {:<28} {:>1} {:>3} {:>6} {:>6} {:>9.4f} {:>8.3f} {:>8.3f} {:>8.1f} {:>8.1f} {:>6.2f} "
                              "{:>6.2f} {:>6.2f} {:>7.2f}",
                              m.name, side_letter(m), d.fascicles.size(), d.stats.hexa, d.stats.nodes,
                              d.stats.volume_m3 * 1e6, d.stats.volume_m3 * kRho * 1e3, m.target_mass_g, len * 1e3,
                              m.target_length_mm, d.stats.min_edge_m * 1e3, d.stats.max_edge_m * 1e3,
                              d.min_lchar * 1e3, d.dt_estimate * 1e6));
  }
  if (!details.empty())
    out.push_back(fmt::format("  total: {} hexa, 0 wedges, {} nodes; smallest characteristic length {:.3f} mm ({}); "
                              "estimated stable step {:.3f} us",
                              hexa, nodes, lmin * 1e3, lmin_who, kTssfac * lmin / wave_speed() * 1e6));
  return out;
}

}  // namespace cmm

SolidMuscleStats emit_cmm_muscle(const Muscle& m, DeckWriter& mesh) { return cmm::emit_muscle_detail(m, mesh).stats; }

void emit_cmm_materials(const std::vector<Muscle>& muscles, DeckWriter& materials) {
  using namespace cmm;
  materials.comment(
      "CMM muscle solids: Ogden (KTH: mu 28643 / 172000 Pa, alpha 12 / 0.5) + five Prony terms, rho 1060 kg/m^3.\n"
      "Prony G_i / beta_i: fitted to a box relaxation spectrum 1 ms .. 1 s of total strength G0 = 214858 Pa\n"
      "(docs/model/cmm.md, 'Prony fit'). MUSCALE scales the Ogden mu, PRONYS the Prony G_i. MUSPR is Poisson's\n"
      "ratio: 0.49, the lowest the model takes (>= 0.49), as the bulk modulus it sets governs the time step.");
  materials.keyword("PARAMETER");
  materials.line(fmt::format("{:<10}{:>10}{:<10}{:>10}{:<10}{:>10}", "R MUSCALE", "1.0", "R PRONYS", "1.0",
                             "R MUSPR", format_field(kPoisson)));
  materials.keyword("PARAMETER_EXPRESSION");
  for (int j = 0; j < 2; ++j)
    materials.line(fmt::format("{:<10}{:.9g}*MUSCALE", fmt::format("R CMMU{}", j + 1), kMu[j]));
  for (int i = 0; i < 5; ++i)
    materials.line(fmt::format("{:<10}{:.9g}*PRONYS", fmt::format("R CMG{}", i + 1), kPronyG[i]));
  materials.keyword("SECTION_SOLID_TITLE");
  materials.line("cmm muscle solids: ELFORM 1 (one-point hexa with hourglass control)");
  materials.card({ids::kMuscleSection, int64_t{1}});
  materials.keyword("HOURGLASS_TITLE");
  materials.line("cmm muscle solids: stiffness form, QM 1 (docs/model/cmm.md)");
  materials.card({kHourglassId, int64_t{kHourglassIhq}, kHourglassQm});
  for (const auto& m : muscles) {
    if (!m.cmm_solid) continue;
    const int64_t pid = ids::muscle_solid_pid(m.key());
    materials.keyword("MAT_OGDEN_RUBBER_TITLE");
    materials.line(fmt::format("cmm {} {}", token(m.name), side_letter(m)));
    materials.card({pid, kRho, std::string("&MUSPR"), int64_t{0}});
    materials.card({std::string("&CMMU1"), std::string("&CMMU2")});
    materials.card({kAlpha[0], kAlpha[1]});
    for (int i = 0; i < 5; ++i) materials.card({fmt::format("&CMG{}", i + 1), kPronyBeta[i]});
  }
}

}  // namespace neckdyn::neck
