// Hexahedral meshing inside a closed surface (grid + projected boundary layer), with its quality
// measures. CGAL (AABB tree: ray, segment and distance queries) is used in this file only.
// docs/geometry.md.
#include "neckdyn/geometry/mesher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <fmt/format.h>

namespace neckdyn::geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using TriIt = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriIt>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point P(const Vec3& v) { return Point(v[0], v[1], v[2]); }
Vec3 V(const Point& p) { return {p.x(), p.y(), p.z()}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 mul(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

struct TreeOf {
  std::vector<Triangle> tris;
  Tree tree;
  explicit TreeOf(const TriMesh& m) {
    tris.reserve(m.f.size());
    for (const Tri& t : m.f) tris.emplace_back(P(m.v[t[0]]), P(m.v[t[1]]), P(m.v[t[2]]));
    tree.insert(tris.cbegin(), tris.cend());
    tree.build();
    tree.accelerate_distance_queries();
  }
};

// Corner neighbours of a hexahedron in LS-DYNA order, right-handed for a positive element.
constexpr int kCorner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

// 2x2x2 block connectivity: is the set of cells in `mask` face-connected inside the block?
bool block_connected(unsigned mask) {
  if (mask == 0) return true;
  unsigned seen = 0, todo = mask & (~mask + 1);
  while (todo) {
    const unsigned bit = todo & (~todo + 1);
    todo &= ~bit;
    seen |= bit;
    const int c = __builtin_ctz(bit);
    for (int axis = 0; axis < 3; ++axis) {
      const unsigned nb = 1u << (c ^ (1 << axis));
      if ((mask & nb) && !(seen & nb)) todo |= nb;
    }
  }
  return seen == mask;
}

struct Grid {
  Vec3 origin{};
  Vec3 hs{0, 0, 0};      // spacing per axis
  int n[3] = {0, 0, 0};  // nodes per axis
  int64_t node(int i, int j, int k) const { return (static_cast<int64_t>(k) * n[1] + j) * n[0] + i; }
  int64_t cell(int i, int j, int k) const { return (static_cast<int64_t>(k) * (n[1] - 1) + j) * (n[0] - 1) + i; }
  Vec3 at(int i, int j, int k) const { return {origin[0] + i * hs[0], origin[1] + j * hs[1], origin[2] + k * hs[2]}; }
};

// Inside test of every grid node: parity of the crossings of the vertical line through each
// column of nodes (exact 2-D orientation tests; a column grazing an edge or vertex is moved by
// a tiny deterministic offset and tried again).
std::vector<char> inside_nodes(const Grid& g, const TreeOf& t, const Vec3& lo, const Vec3& hi) {
  std::vector<char> in(static_cast<size_t>(g.n[0]) * g.n[1] * g.n[2], 0);
  std::vector<Primitive::Id> hits;
  std::vector<double> zs;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const Vec3 p0 = g.at(i, j, 0);
      if (p0[0] < lo[0] || p0[0] > hi[0] || p0[1] < lo[1] || p0[1] > hi[1]) continue;
      bool ok = false;
      for (int attempt = 0; attempt < 8 && !ok; ++attempt) {
        const double x = p0[0] + attempt * 1.3e-7 * g.hs[0], y = p0[1] + attempt * 0.7e-7 * g.hs[1];
        const K::Point_2 q(x, y);
        hits.clear();
        zs.clear();
        t.tree.all_intersected_primitives(K::Segment_3(Point(x, y, lo[2] - g.hs[2]), Point(x, y, hi[2] + g.hs[2])),
                                          std::back_inserter(hits));
        ok = true;
        for (const auto& id : hits) {
          const Triangle& tr = *id;
          const K::Point_2 a(tr[0].x(), tr[0].y()), b(tr[1].x(), tr[1].y()), c(tr[2].x(), tr[2].y());
          const auto o1 = CGAL::orientation(a, b, q), o2 = CGAL::orientation(b, c, q), o3 = CGAL::orientation(c, a, q);
          if (CGAL::orientation(a, b, c) == CGAL::COLLINEAR) {
            if (o1 == CGAL::COLLINEAR && o2 == CGAL::COLLINEAR && o3 == CGAL::COLLINEAR) {
              ok = false;  // the line lies in a vertical triangle
              break;
            }
            continue;  // a vertical triangle beside the line
          }
          if (o1 == CGAL::COLLINEAR || o2 == CGAL::COLLINEAR || o3 == CGAL::COLLINEAR) {
            const bool inside_closed = (o1 != CGAL::opposite(o2) || o1 == CGAL::COLLINEAR || o2 == CGAL::COLLINEAR) &&
                                       (o2 != CGAL::opposite(o3) || o2 == CGAL::COLLINEAR || o3 == CGAL::COLLINEAR) &&
                                       (o1 != CGAL::opposite(o3) || o1 == CGAL::COLLINEAR || o3 == CGAL::COLLINEAR);
            if (inside_closed) {
              ok = false;  // through an edge or a vertex
              break;
            }
            continue;
          }
          if (o1 != o2 || o2 != o3) continue;
          // Barycentric weights from the sub-areas: z on the triangle at (x, y).
          auto area2 = [](const K::Point_2& u, const K::Point_2& v, const K::Point_2& w) {
            return (v.x() - u.x()) * (w.y() - u.y()) - (v.y() - u.y()) * (w.x() - u.x());
          };
          const double wa = area2(b, c, q), wb = area2(c, a, q), wc = area2(a, b, q);
          zs.push_back((wa * tr[0].z() + wb * tr[1].z() + wc * tr[2].z()) / (wa + wb + wc));
        }
        if (ok && zs.size() % 2 != 0) ok = false;
      }
      if (!ok) continue;  // left outside (not seen on the closed BodyParts3D surfaces)
      std::sort(zs.begin(), zs.end());
      size_t below = 0;
      for (int k = 0; k < g.n[2]; ++k) {
        const double z = g.origin[2] + k * g.hs[2];
        while (below < zs.size() && zs[below] < z) ++below;
        in[g.node(i, j, k)] = below % 2 == 1;
      }
    }
  return in;
}

MeshResult mesh_once(const TriMesh& s, const TreeOf& t, double h, const MeshOptions& opt) {
  MeshResult res;
  Vec3 lo = s.v[0], hi = s.v[0];
  for (const Vec3& p : s.v)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  Grid g;
  for (int k = 0; k < 3; ++k) {
    // At least cells_across cells across each extent (thin muscles get a finer spacing across).
    g.hs[k] = std::min(h, (hi[k] - lo[k]) / opt.cells_across);
    // Grid centred on the box so the result does not depend on where the box starts.
    const int cells = static_cast<int>(std::ceil((hi[k] - lo[k]) / g.hs[k])) + 2;
    g.n[k] = cells + 1;
    g.origin[k] = 0.5 * (lo[k] + hi[k]) - 0.5 * cells * g.hs[k];
  }
  const std::vector<char> in = inside_nodes(g, t, lo, hi);
  // Distance of the inside nodes to the surface; -1 outside.
  std::vector<double> sd(in.size(), -1.0);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const int64_t id = g.node(i, j, k);
        if (in[id]) sd[id] = std::sqrt(t.tree.squared_distance(P(g.at(i, j, k))));
      }
  const int nc[3] = {g.n[0] - 1, g.n[1] - 1, g.n[2] - 1};
  const double margin = opt.margin * std::min({g.hs[0], g.hs[1], g.hs[2]});
  std::vector<char> keep(static_cast<size_t>(nc[0]) * nc[1] * nc[2], 0);
  std::vector<double> score(keep.size(), 0);
  auto corners = [&](int i, int j, int k, int64_t out[8]) {
    out[0] = g.node(i, j, k), out[1] = g.node(i + 1, j, k), out[2] = g.node(i + 1, j + 1, k), out[3] = g.node(i, j + 1, k);
    out[4] = g.node(i, j, k + 1), out[5] = g.node(i + 1, j, k + 1), out[6] = g.node(i + 1, j + 1, k + 1),
    out[7] = g.node(i, j + 1, k + 1);
  };
  for (int k = 0; k < nc[2]; ++k)
    for (int j = 0; j < nc[1]; ++j)
      for (int i = 0; i < nc[0]; ++i) {
        int64_t c[8];
        corners(i, j, k, c);
        double m = 1e300;
        for (int q = 0; q < 8; ++q) m = std::min(m, sd[c[q]]);
        score[g.cell(i, j, k)] = m;
        keep[g.cell(i, j, k)] = m >= margin;
      }
  if (opt.snap) {
    // Cells with at least min_fill of their 8 sub-cell centres (a grid of half the spacing)
    // inside; their boundary nodes are moved onto the surface below.
    Grid gc = g;
    for (int k = 0; k < 3; ++k)
      gc.hs[k] = 0.5 * g.hs[k], gc.n[k] = 2 * (g.n[k] - 1), gc.origin[k] = g.origin[k] + 0.25 * g.hs[k];
    const std::vector<char> cin = inside_nodes(gc, t, lo, hi);
    for (int k = 0; k < nc[2]; ++k)
      for (int j = 0; j < nc[1]; ++j)
        for (int i = 0; i < nc[0]; ++i) {
          const int64_t c = g.cell(i, j, k);
          int n = 0;
          for (int b = 0; b < 8; ++b) n += cin[gc.node(2 * i + (b & 1), 2 * j + ((b >> 1) & 1), 2 * k + ((b >> 2) & 1))];
          keep[c] = n >= opt.min_fill;
          const Vec3 ctr = add(g.at(i, j, k), mul(g.hs, 0.5));
          score[c] = n + (keep[c] ? std::sqrt(t.tree.squared_distance(P(ctr))) / h : 0.0);
        }
  }
  // Manifold repair: around every grid node, the kept cells and the empty cells of its 2x2x2
  // block must each be face-connected (else the boundary touches itself along an edge or at a
  // vertex and the layer cannot be built); drop the kept cell nearest the surface until so.
  for (bool changed = true; changed;) {
    changed = false;
    for (int k = 1; k < g.n[2] - 1; ++k)
      for (int j = 1; j < g.n[1] - 1; ++j)
        for (int i = 1; i < g.n[0] - 1; ++i) {
          unsigned mask = 0;
          int64_t cells[8];
          for (int b = 0; b < 8; ++b) {
            cells[b] = g.cell(i - 1 + (b & 1), j - 1 + ((b >> 1) & 1), k - 1 + ((b >> 2) & 1));
            if (keep[cells[b]]) mask |= 1u << b;
          }
          if (mask == 0 || mask == 255) continue;
          if (block_connected(mask) && block_connected(~mask & 255u)) continue;
          int worst = -1;
          for (int b = 0; b < 8; ++b)
            if ((mask >> b & 1) && (worst < 0 || score[cells[b]] < score[cells[worst]])) worst = b;
          keep[cells[worst]] = 0;
          changed = true;
        }
  }
  // Grid hexahedra.
  std::vector<int32_t> nid(in.size(), -1);
  HexMesh& hm = res.mesh;
  std::vector<char> node_in;  // grid node inside the surface, per mesh node
  auto use = [&](int64_t gn, int i, int j, int k) {
    if (nid[gn] < 0) {
      nid[gn] = static_cast<int32_t>(hm.nodes.size());
      hm.nodes.push_back(g.at(i, j, k));
      node_in.push_back(in[gn]);
    }
    return nid[gn];
  };
  static constexpr int kOff[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int k = 0; k < nc[2]; ++k)
    for (int j = 0; j < nc[1]; ++j)
      for (int i = 0; i < nc[0]; ++i) {
        if (!keep[g.cell(i, j, k)]) continue;
        std::array<int32_t, 8> e;
        for (int q = 0; q < 8; ++q) {
          const int a = i + kOff[q][0], b = j + kOff[q][1], c = k + kOff[q][2];
          e[q] = use(g.node(a, b, c), a, b, c);
        }
        hm.hexes.push_back(e);
      }
  res.quality.grid_elements = hm.hexes.size();
  if (hm.hexes.empty()) return res;
  // Boundary faces (kept cell beside an empty one), their corners ordered so that the right-hand
  // normal points out of the grid part.
  struct Face {
    std::array<int32_t, 4> q;
    Vec3 normal;
  };
  std::vector<Face> faces;
  static constexpr int kFace[6][4] = {{0, 3, 7, 4}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}};
  static constexpr int kDir[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  size_t e = 0;
  for (int k = 0; k < nc[2]; ++k)
    for (int j = 0; j < nc[1]; ++j)
      for (int i = 0; i < nc[0]; ++i) {
        if (!keep[g.cell(i, j, k)]) continue;
        const auto& hx = hm.hexes[e++];
        for (int f = 0; f < 6; ++f) {
          const int a = i + kDir[f][0], b = j + kDir[f][1], c = k + kDir[f][2];
          const bool out = a < 0 || b < 0 || c < 0 || a >= nc[0] || b >= nc[1] || c >= nc[2] || !keep[g.cell(a, b, c)];
          if (!out) continue;
          Face fc;
          for (int q = 0; q < 4; ++q) fc.q[q] = hx[kFace[f][q]];
          const Vec3 nrm = {double(kDir[f][0]), double(kDir[f][1]), double(kDir[f][2])};
          const Vec3 cr = cross(sub(hm.nodes[fc.q[1]], hm.nodes[fc.q[0]]), sub(hm.nodes[fc.q[3]], hm.nodes[fc.q[0]]));
          if (dot(cr, nrm) < 0) std::swap(fc.q[1], fc.q[3]);
          fc.normal = nrm;
          faces.push_back(fc);
        }
      }
  // One projected node per boundary node: along the mean outward normal of its faces to the
  // surface (first hit within 3 h), else the closest surface point.
  std::vector<int32_t> outer(hm.nodes.size(), -1);
  std::vector<Vec3> nsum(hm.nodes.size(), Vec3{0, 0, 0});
  std::vector<int32_t> bnodes;
  for (const Face& f : faces)
    for (int q = 0; q < 4; ++q) {
      if (outer[f.q[q]] < 0) {
        outer[f.q[q]] = 0;
        bnodes.push_back(f.q[q]);
      }
      nsum[f.q[q]] = add(nsum[f.q[q]], f.normal);
    }
  std::sort(bnodes.begin(), bnodes.end());
  std::vector<Vec3> grid_pos;
  std::vector<double> depth;  // snap: depth of each relocated boundary node below the surface
  std::vector<Vec3> snapped;  // snap: its surface point
  std::vector<double> thickness_at;
  if (opt.snap) {
    // Each boundary node goes to the surface along its staircase normal d (outward from an
    // inside node, back inward from an outside one), then below it by
    // depth = min(margin h, 0.3 x the thickness there along -d).
    grid_pos = hm.nodes;
    depth.assign(hm.nodes.size(), 0.0);
    snapped.assign(hm.nodes.size(), Vec3{0, 0, 0});
    thickness_at.assign(hm.nodes.size(), 1e300);
    const double hmin = std::min({g.hs[0], g.hs[1], g.hs[2]});
    auto first_hit = [&](const Vec3& from, const Vec3& dir, double maxd, Vec3& at) {
      const K::Ray_3 ray(P(from), K::Vector_3(dir[0], dir[1], dir[2]));
      const auto hit = t.tree.first_intersection(ray);
      if (!hit) return false;
      const Point* p = boost::get<Point>(&hit->first);
      if (!p) return false;
      at = V(*p);
      return norm(sub(at, from)) <= maxd;
    };
    for (int32_t b : bnodes) {
      const Vec3 x = hm.nodes[b];
      const Vec3 d = mul(nsum[b], 1.0 / norm(nsum[b]));
      Vec3 c;
      if (!first_hit(x, node_in[b] ? d : mul(d, -1.0), 3 * h, c)) c = V(t.tree.closest_point(P(x)));
      Vec3 far;
      double thick = 1e300;
      if (first_hit(sub(c, mul(d, 1e-7 * hmin)), mul(d, -1.0), 1e300, far)) thick = norm(sub(far, c));
      depth[b] = std::min(opt.margin * hmin, 0.3 * thick);
      thickness_at[b] = thick;
      snapped[b] = c;
      // Inside nodes deep enough stay on the grid; the others go below the surface point.
      if (!node_in[b] || norm(sub(c, x)) < depth[b]) hm.nodes[b] = sub(c, mul(d, depth[b]));
      else depth[b] = norm(sub(c, x));
      nsum[b] = d;
    }
    // Relax the grid part's interior nodes toward the mean of their neighbours (the moved
    // boundary held), so the cells next to it share the displacement.
    std::vector<char> is_b(hm.nodes.size(), 0);
    for (int32_t b : bnodes) is_b[b] = 1;
    std::vector<std::vector<int32_t>> nb(hm.nodes.size());
    for (const auto& e : hm.hexes)
      for (int c = 0; c < 8; ++c)
        for (int k = 0; k < 3; ++k) nb[e[c]].push_back(e[kCorner[c][k]]);
    for (auto& v : nb) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    }
    std::vector<Vec3> nx(hm.nodes.size());
    for (int it = 0; it < 5; ++it) {
      for (size_t n = 0; n < hm.nodes.size(); ++n) {
        if (is_b[n]) continue;
        Vec3 m{0, 0, 0};
        for (int32_t c : nb[n]) m = add(m, hm.nodes[c]);
        nx[n] = mul(m, 1.0 / static_cast<double>(nb[n].size()));
      }
      for (size_t n = 0; n < hm.nodes.size(); ++n)
        if (!is_b[n]) hm.nodes[n] = nx[n];
    }
  }
  // Smooth the grid part's staircase boundary over its own edges (a few Laplacian sweeps; its
  // corners would otherwise fold the layer), then take node normals from the smoothed faces.
  if (!opt.snap) {
    std::vector<std::vector<int32_t>> bn(hm.nodes.size());
    for (const Face& f : faces)
      for (int q = 0; q < 4; ++q) {
        bn[f.q[q]].push_back(f.q[(q + 1) % 4]);
        bn[f.q[(q + 1) % 4]].push_back(f.q[q]);
      }
    constexpr int sweeps = 3;
    grid_pos = hm.nodes;
    std::vector<Vec3> nx(hm.nodes.size());
    for (int it = 0; it < sweeps; ++it) {
      for (int32_t b : bnodes) {
        auto& v = bn[b];
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        Vec3 m{0, 0, 0};
        for (int32_t c : v) m = add(m, hm.nodes[c]);
        m = mul(m, 1.0 / static_cast<double>(v.size()));
        nx[b] = add(hm.nodes[b], mul(sub(m, hm.nodes[b]), 0.5));
      }
      for (int32_t b : bnodes) hm.nodes[b] = nx[b];
    }
    for (int32_t b : bnodes) nsum[b] = {0, 0, 0};
    for (const Face& f : faces) {
      const Vec3 n = cross(sub(hm.nodes[f.q[2]], hm.nodes[f.q[0]]), sub(hm.nodes[f.q[3]], hm.nodes[f.q[1]]));
      for (int q = 0; q < 4; ++q) nsum[f.q[q]] = add(nsum[f.q[q]], n);
    }
  }
  const size_t inner_count = hm.nodes.size();
  for (int32_t b : bnodes) {
    const Vec3 x = hm.nodes[b];
    Vec3 d = nsum[b];
    const double ln = norm(d);
    Vec3 target = V(t.tree.closest_point(P(x)));
    if (ln > 0) {
      d = mul(d, 1.0 / ln);
      const K::Ray_3 ray(P(x), K::Vector_3(d[0], d[1], d[2]));
      const auto hit = t.tree.first_intersection(ray);
      if (hit) {
        if (const Point* p = boost::get<Point>(&hit->first)) {
          const Vec3 y = V(*p);
          if (norm(sub(y, x)) < 3 * h) target = y;
        }
      }
    }
    if (opt.snap) target = snapped[b];
    outer[b] = static_cast<int32_t>(hm.nodes.size());
    hm.nodes.push_back(target);
  }
  // Laplacian smoothing of the projected nodes over the faces' edges, back onto the surface.
  std::vector<std::vector<int32_t>> nbr(hm.nodes.size() - inner_count);
  for (const Face& f : faces)
    for (int q = 0; q < 4; ++q) {
      const int32_t a = outer[f.q[q]] - static_cast<int32_t>(inner_count);
      const int32_t b = outer[f.q[(q + 1) % 4]] - static_cast<int32_t>(inner_count);
      nbr[a].push_back(b);
      nbr[b].push_back(a);
    }
  for (auto& v : nbr) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  std::vector<Vec3> tmp(nbr.size());
  for (int it = 0; it < opt.smoothing; ++it) {
    for (size_t a = 0; a < nbr.size(); ++a) {
      Vec3 m{0, 0, 0};
      for (int32_t b : nbr[a]) m = add(m, hm.nodes[inner_count + b]);
      m = mul(m, 1.0 / static_cast<double>(nbr[a].size()));
      // Half a step (keeps the layer from sliding off ridges), then back onto the surface.
      const Vec3 x = hm.nodes[inner_count + a];
      tmp[a] = V(t.tree.closest_point(P(mul(add(x, m), 0.5))));
    }
    for (size_t a = 0; a < nbr.size(); ++a) hm.nodes[inner_count + a] = tmp[a];
  }
  const size_t first_layer = hm.hexes.size();
  for (const Face& f : faces)
    hm.hexes.push_back({f.q[0], f.q[1], f.q[2], f.q[3], outer[f.q[0]], outer[f.q[1]], outer[f.q[2]], outer[f.q[3]]});
  res.quality.layer_elements = faces.size();
  // Quality guard: where a layer element is poor (scaled Jacobian < 0.3: the projections of
  // neighbouring nodes crossed, thin parts, sharp ridges), its projected nodes are moved back in
  // steps toward the offset of their grid node along its normal by the margin, which always gives
  // a valid layer; a node that reaches it stays off the surface (by less than one size).
  std::vector<Vec3> proj(nbr.size()), offset(nbr.size());
  std::vector<int32_t> inner_of(nbr.size());
  for (int32_t b : bnodes) inner_of[outer[b] - inner_count] = b;
  for (size_t a = 0; a < nbr.size(); ++a) {
    proj[a] = hm.nodes[inner_count + a];
    const int32_t b = inner_of[a];
    offset[a] = opt.snap ? add(hm.nodes[b], mul(nsum[b], 0.5 * depth[b]))
                         : add(hm.nodes[b], mul(nsum[b], margin / norm(nsum[b])));
  }
  // First, where a layer element is poor, its projected nodes move back in steps toward the offset.
  {
    std::vector<int> step(nbr.size(), 0);
    constexpr int kSteps = 4;
    for (int pass = 0; pass <= kSteps; ++pass) {
      bool any = false;
      for (size_t i = first_layer; i < hm.hexes.size(); ++i) {
        std::array<Vec3, 8> x;
        for (int q = 0; q < 8; ++q) x[q] = hm.nodes[hm.hexes[i][q]];
        if (scaled_jacobian(x) >= 0.3) continue;
        for (int q = 4; q < 8; ++q) {
          const size_t a = hm.hexes[i][q] - inner_count;
          if (step[a] < kSteps) ++step[a], any = true;
        }
      }
      if (!any) break;
      for (size_t a = 0; a < nbr.size(); ++a) {
        const double tt = 1.0 - static_cast<double>(step[a]) / kSteps;
        hm.nodes[inner_count + a] = add(offset[a], mul(sub(proj[a], offset[a]), tt));
      }
    }
  }
  // Hexahedron-edge neighbours of every node (smart Laplacian candidates below).
  std::vector<std::vector<int32_t>> enb(hm.nodes.size());
  for (const auto& e : hm.hexes)
    for (int c = 0; c < 8; ++c)
      for (int k = 0; k < 3; ++k) enb[e[c]].push_back(e[kCorner[c][k]]);
  for (auto& v : enb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  // Node -> elements, for the local quality of a node's candidate positions.
  std::vector<std::vector<int32_t>> elems(hm.nodes.size());
  for (size_t i = 0; i < hm.hexes.size(); ++i)
    for (int32_t n : hm.hexes[i]) elems[n].push_back(static_cast<int32_t>(i));
  auto sj_of = [&](int32_t e) {
    std::array<Vec3, 8> x;
    for (int q = 0; q < 8; ++q) x[q] = hm.nodes[hm.hexes[e][q]];
    return scaled_jacobian(x);
  };
  auto local_min = [&](int32_t n) {
    double m = 1e300;
    for (int32_t e : elems[n]) m = std::min(m, sj_of(e));
    return m;
  };
  // Then each node of a poor element (scaled Jacobian < 0.3) takes, of a few candidate positions, the
  // one that maximises the worst scaled Jacobian of its elements: projected nodes between their
  // surface point and the offset of their grid node along its normal by the margin (always a
  // valid layer; a node there stays off the surface by less than one size), grid-part boundary
  // nodes between their smoothed and grid positions. Greedy sweeps, in node order.
  for (int sweep = 0; sweep < (opt.snap ? 12 : 6); ++sweep) {
    std::vector<int32_t> todo;
    for (size_t i = opt.snap ? 0 : first_layer; i < hm.hexes.size(); ++i)
      if (sj_of(static_cast<int32_t>(i)) < 0.3)
        for (int32_t n : hm.hexes[i]) todo.push_back(n);
    if (todo.empty()) break;
    std::sort(todo.begin(), todo.end());
    todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
    for (int32_t n : todo) {
      std::vector<Vec3> cand;
      if (static_cast<size_t>(n) >= inner_count) {
        const size_t a = n - inner_count;
        for (double t : {1.0, 0.75, 0.5, 0.25, 0.0}) cand.push_back(add(offset[a], mul(sub(proj[a], offset[a]), t)));
        Vec3 m{0, 0, 0};
        for (int32_t b : nbr[a]) m = add(m, hm.nodes[inner_count + b]);
        cand.push_back(V(t.tree.closest_point(P(mul(m, 1.0 / static_cast<double>(nbr[a].size()))))));
      } else {
        cand.push_back(hm.nodes[n]);
        if (opt.snap && static_cast<size_t>(n) < depth.size() && depth[n] > 0) {
          const Vec3 d = nsum[n];
          for (double tt : {2 * depth[n], 0.25 * h, 0.5 * h})
            if (tt < 0.5 * thickness_at[n]) cand.push_back(sub(snapped[n], mul(d, tt)));
        }
        if (opt.snap) {
          Vec3 m{0, 0, 0};
          for (int32_t c : enb[n]) m = add(m, hm.nodes[c]);
          m = mul(m, 1.0 / static_cast<double>(enb[n].size()));
          cand.push_back(m);
          cand.push_back(mul(add(m, hm.nodes[n]), 0.5));
        }
        if (!grid_pos.empty() && node_in[n]) {
          cand.push_back(grid_pos[n]);
          cand.push_back(mul(add(hm.nodes[n], grid_pos[n]), 0.5));
        }
      }
      const Vec3 keep_pos = hm.nodes[n];
      double best = local_min(n);
      Vec3 best_pos = keep_pos;
      for (const Vec3& c : cand) {
        hm.nodes[n] = c;
        const double q = local_min(n);
        if (q > best + 1e-12) best = q, best_pos = c;
      }
      hm.nodes[n] = best_pos;
    }
  }
  // Layer elements that no candidate made acceptable (scaled Jacobian <= 0.1) are removed (the
  // grid face under them becomes boundary); unused nodes go too. Counted in the report.
  {
    std::vector<std::array<int32_t, 8>> kept;
    kept.reserve(hm.hexes.size());
    for (size_t i = 0; i < hm.hexes.size(); ++i) {
      if ((opt.snap || i >= first_layer) && sj_of(static_cast<int32_t>(i)) <= 0.1) {
        if (i < first_layer) {
          ++res.quality.grid_dropped;
          continue;
        }
        ++res.quality.layer_dropped;
        continue;
      }
      kept.push_back(hm.hexes[i]);
    }
    res.quality.grid_elements = first_layer - res.quality.grid_dropped;
    res.quality.layer_elements = kept.size() - res.quality.grid_elements;
    std::vector<int32_t> renum(hm.nodes.size(), -1);
    std::vector<Vec3> nodes;
    for (auto& e : kept)
      for (int32_t& n : e) {
        if (renum[n] < 0) {
          renum[n] = static_cast<int32_t>(nodes.size());
          nodes.push_back(hm.nodes[n]);
        }
        n = renum[n];
      }
    hm.hexes = std::move(kept);
    hm.nodes = std::move(nodes);
  }
  return res;
}

std::array<Vec3, 8> corners_of(const HexMesh& m, const std::array<int32_t, 8>& e) {
  std::array<Vec3, 8> x;
  for (int q = 0; q < 8; ++q) x[q] = m.nodes[e[q]];
  return x;
}

void measure(const TriMesh& s, const TreeOf& t, double surface_volume, MeshResult& r) {
  MeshQuality& q = r.quality;
  const HexMesh& m = r.mesh;
  q.nodes = m.nodes.size();
  q.elements = m.hexes.size();
  q.surface_volume = surface_volume;
  q.mesh_volume = 0;
  q.inverted = 0;
  q.sj_min = 1e300;
  q.min_edge = 1e300;
  size_t good = 0;
  for (const auto& e : m.hexes) {
    const auto x = corners_of(m, e);
    const double sj = scaled_jacobian(x);
    q.sj_min = std::min(q.sj_min, sj);
    if (sj >= 0.3) ++good;
    if (sj <= 0) ++q.inverted;
    q.mesh_volume += hex_volume(x);
    for (int c = 0; c < 8; ++c)
      for (int k = 0; k < 3; ++k) {
        const int nb = kCorner[c][k];
        if (nb > c) q.min_edge = std::min(q.min_edge, norm(sub(x[nb], x[c])));
      }
  }
  q.sj_fraction_03 = m.hexes.empty() ? 0 : static_cast<double>(good) / m.hexes.size();
  // Connected pieces (elements sharing a node), beside the surface's own pieces.
  {
    std::vector<int32_t> p(m.nodes.size());
    std::iota(p.begin(), p.end(), 0);
    auto find = [&](int32_t x) {
      while (p[x] != x) x = p[x] = p[p[x]];
      return x;
    };
    for (const auto& e : m.hexes)
      for (int k = 1; k < 8; ++k) {
        const int32_t a = find(e[0]), b = find(e[k]);
        if (a != b) p[std::max(a, b)] = std::min(a, b);
      }
    q.pieces = 0;
    for (size_t i = 0; i < p.size(); ++i) q.pieces += find(static_cast<int32_t>(i)) == static_cast<int32_t>(i);
    q.surface_pieces = components(s).size();
  }
  q.volume_error = surface_volume != 0 ? (q.mesh_volume - surface_volume) / surface_volume : 0;
  // Boundary: the outer faces of the layer (nodes 4..7 of the layer hexahedra).
  TriMesh bd;
  bd.v = m.nodes;
  for (size_t i = q.grid_elements; i < m.hexes.size(); ++i) {
    const auto& e = m.hexes[i];
    bd.f.push_back({e[4], e[5], e[6]});
    bd.f.push_back({e[4], e[6], e[7]});
  }
  q.hausdorff_mesh_to_surface = 0;
  for (size_t i = q.grid_elements; i < m.hexes.size(); ++i) {
    const auto& e = m.hexes[i];
    Vec3 c{0, 0, 0};
    for (int k = 4; k < 8; ++k) {
      c = add(c, m.nodes[e[k]]);
      q.hausdorff_mesh_to_surface = std::max(q.hausdorff_mesh_to_surface, std::sqrt(t.tree.squared_distance(P(m.nodes[e[k]]))));
    }
    c = mul(c, 0.25);  // the bilinear face's centre
    q.hausdorff_mesh_to_surface = std::max(q.hausdorff_mesh_to_surface, std::sqrt(t.tree.squared_distance(P(c))));
  }
  q.hausdorff_surface_to_mesh = 0;
  if (!bd.f.empty()) {
    const TreeOf bt(bd);
    for (const Vec3& p : s.v)
      q.hausdorff_surface_to_mesh = std::max(q.hausdorff_surface_to_mesh, std::sqrt(bt.tree.squared_distance(P(p))));
  }
}

}  // namespace

struct SurfaceDistance::Impl {
  TreeOf t;
  explicit Impl(const TriMesh& m) : t(m) {}
};
SurfaceDistance::SurfaceDistance(const TriMesh& m) : impl_(new Impl(m)) {}
SurfaceDistance::~SurfaceDistance() { delete impl_; }
double SurfaceDistance::distance(const Vec3& p) const { return std::sqrt(impl_->t.tree.squared_distance(P(p))); }
Vec3 SurfaceDistance::closest(const Vec3& p) const { return V(impl_->t.tree.closest_point(P(p))); }

double scaled_jacobian(const std::array<Vec3, 8>& x) {
  double m = 1e300;
  for (int c = 0; c < 8; ++c) {
    Vec3 e[3];
    for (int k = 0; k < 3; ++k) e[k] = sub(x[kCorner[c][k]], x[c]);
    const double l = norm(e[0]) * norm(e[1]) * norm(e[2]);
    m = std::min(m, l > 0 ? dot(cross(e[0], e[1]), e[2]) / l : 0.0);
  }
  // Principal axes at the centre.
  const Vec3 a1 = add(add(sub(x[1], x[0]), sub(x[2], x[3])), add(sub(x[5], x[4]), sub(x[6], x[7])));
  const Vec3 a2 = add(add(sub(x[3], x[0]), sub(x[2], x[1])), add(sub(x[7], x[4]), sub(x[6], x[5])));
  const Vec3 a3 = add(add(sub(x[4], x[0]), sub(x[5], x[1])), add(sub(x[6], x[2]), sub(x[7], x[3])));
  const double l = norm(a1) * norm(a2) * norm(a3);
  m = std::min(m, l > 0 ? dot(cross(a1, a2), a3) / l : 0.0);
  return m;
}

double hex_volume(const std::array<Vec3, 8>& x) {
  // 2x2x2 Gauss points integrate the trilinear map's Jacobian exactly.
  static constexpr double s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                     {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const double gp = 1.0 / std::sqrt(3.0);
  double v = 0;
  for (int a = 0; a < 8; ++a) {
    const double xi[3] = {s[a][0] * gp, s[a][1] * gp, s[a][2] * gp};
    Vec3 d[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int n = 0; n < 8; ++n)
      for (int k = 0; k < 3; ++k) {
        double dn = s[n][k] / 8.0;
        for (int l = 0; l < 3; ++l)
          if (l != k) dn *= 1 + s[n][l] * xi[l];
        d[k] = add(d[k], mul(x[n], dn));
      }
    v += dot(cross(d[0], d[1]), d[2]);
  }
  return v;
}

bool MeshQuality::meets_targets() const {
  // The mesher's quality targets: volume within 3 %, nothing inverted, scaled Jacobian > 0.1 everywhere and
  // >= 0.3 for 99 %, boundary within one size of the surface (the distance back is reported).
  return elements > 0 && std::fabs(volume_error) <= 0.03 && inverted == 0 && sj_min > 0.1 && sj_fraction_03 >= 0.99 &&
         hausdorff_mesh_to_surface <= size;
}

MeshResult mesh_volume(const TriMesh& surface, const MeshOptions& opt) {
  if (surface.f.empty()) throw GeometryError("mesh: empty surface");
  if (!(opt.size > 0)) throw GeometryError("mesh: the element size must be positive");
  const auto t0 = std::chrono::steady_clock::now();
  // The grid is laid in the surface's principal axes of inertia (about its centroid): aligned
  // with a muscle's length and thickness, so fewer cells straddle its boundary.
  MassProperties mp = mass_properties(surface);
  const double vol = mp.volume;
  {  // a rotation, not a reflection (a reflected grid would turn every element inside out)
    const Vec3 a0{mp.axes[0], mp.axes[3], mp.axes[6]}, a1{mp.axes[1], mp.axes[4], mp.axes[7]},
        a2{mp.axes[2], mp.axes[5], mp.axes[8]};
    if (dot(cross(a0, a1), a2) < 0)
      for (int j = 0; j < 3; ++j) mp.axes[3 * j + 2] = -mp.axes[3 * j + 2];
  }
  TriMesh local = surface;
  auto to_local = [&](const Vec3& x) {
    const Vec3 d = sub(x, mp.centroid);
    Vec3 y;
    for (int k = 0; k < 3; ++k) y[k] = mp.axes[0 + k] * d[0] + mp.axes[3 + k] * d[1] + mp.axes[6 + k] * d[2];
    return y;
  };
  for (Vec3& x : local.v) x = to_local(x);
  const TreeOf t(local);
  MeshResult best;
  double h = opt.size;
  for (int attempt = 0; attempt <= opt.refinements; ++attempt, h *= 0.8) {
    MeshResult r = mesh_once(local, t, h, opt);
    r.quality.size = h;
    r.quality.attempts = attempt + 1;
    if (!r.mesh.hexes.empty()) measure(local, t, vol, r);
    const bool ok = r.mesh.hexes.size() > 0 && std::fabs(r.quality.volume_error) <= opt.max_volume_error &&
                    r.quality.inverted == 0 && r.quality.sj_min > opt.min_scaled_jacobian;
    best = std::move(r);
    if (ok) break;
  }
  if (best.mesh.hexes.empty())
    throw GeometryError(fmt::format("mesh: no element fits inside the surface at size {:.3g} (too thin)", h / 0.8));
  for (Vec3& x : best.mesh.nodes) {  // back to the surface's frame: x = c + A y
    const Vec3 y = x;
    for (int k = 0; k < 3; ++k)
      x[k] = mp.centroid[k] + mp.axes[3 * k] * y[0] + mp.axes[3 * k + 1] * y[1] + mp.axes[3 * k + 2] * y[2];
  }
  best.quality.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

std::vector<std::string> quality_lines(const MeshQuality& q) {
  return {
      fmt::format("size {:.4g} ({} attempt{}), {} nodes, {} hexahedra ({} grid, {} boundary layer)", q.size,
                  q.attempts, q.attempts > 1 ? "s" : "", q.nodes, q.elements, q.grid_elements, q.layer_elements),
      fmt::format("volume {:.6g} (surface {:.6g}): error {:+.2f} %", q.mesh_volume, q.surface_volume, 100 * q.volume_error),
      fmt::format("scaled Jacobian: min {:.3f}, {:.2f} % >= 0.3; inverted elements {}", q.sj_min, 100 * q.sj_fraction_03,
                  q.inverted),
      fmt::format("Hausdorff distance: mesh->surface {:.3g}, surface->mesh {:.3g} ({:.2f} element sizes)",
                  q.hausdorff_mesh_to_surface, q.hausdorff_surface_to_mesh,
                  std::max(q.hausdorff_mesh_to_surface, q.hausdorff_surface_to_mesh) / q.size),
      fmt::format("shortest edge {:.3g}; {} layer and {} grid elements removed (scaled Jacobian <= 0.1); {} "
                  "connected pieces (surface: {}); targets {}",
                  q.min_edge, q.layer_dropped, q.grid_dropped, q.pieces, q.surface_pieces, q.meets_targets() ? "met" : "NOT met"),
  };
}

std::string solid_include(const MeshResult& r, const MeshOptions& opt, const std::vector<std::string>& comments) {
  std::string s;
  for (const std::string& c : comments) s += "$ " + c + "\n";
  s += "*KEYWORD\n*NODE\n$#   nid               x               y               z\n";
  for (size_t i = 0; i < r.mesh.nodes.size(); ++i) {
    const Vec3& p = r.mesh.nodes[i];
    s += fmt::format("{:8d}{:16.8g}{:16.8g}{:16.8g}\n", opt.first_node + static_cast<int64_t>(i), p[0], p[1], p[2]);
  }
  s += "*ELEMENT_SOLID\n$#   eid     pid      n1      n2      n3      n4      n5      n6      n7      n8\n";
  for (size_t i = 0; i < r.mesh.hexes.size(); ++i) {
    s += fmt::format("{:8d}{:8d}", opt.first_element + static_cast<int64_t>(i), opt.pid);
    for (int32_t n : r.mesh.hexes[i]) s += fmt::format("{:8d}", opt.first_node + n);
    s += "\n";
  }
  if (opt.set_id > 0) {
    s += fmt::format("*SET_SOLID\n{:10d}\n", opt.set_id);
    const size_t n = r.mesh.hexes.size();
    for (size_t i = 0; i < n; i += 8) {
      for (size_t k = i; k < std::min(n, i + 8); ++k) s += fmt::format("{:10d}", opt.first_element + static_cast<int64_t>(k));
      s += "\n";
    }
  }
  s += "*END\n";
  return s;
}

}  // namespace neckdyn::geometry
