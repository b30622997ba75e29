// Contact segments of a contact side: segment sets, shells, the exterior faces of solid parts,
// each with its orientation and its SOFT = 0 penalty factor.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "neckdyn/contact/contact_set.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Area vector of a quadrilateral (triangle: n[3] == n[2]): half the cross product of the
// diagonals, along the right-hand normal of the node order.
Vec3 area_vector(const Model& m, const std::array<int32_t, 4>& n) {
  const Vec3 c = cross(sub(m.node_x[n[2]], m.node_x[n[0]]), sub(m.node_x[n[3]], m.node_x[n[1]]));
  return {0.5 * c[0], 0.5 * c[1], 0.5 * c[2]};
}

Vec3 centroid(const Model& m, const int32_t* n, int count) {
  Vec3 c{0, 0, 0};
  for (int k = 0; k < count; ++k)
    for (int d = 0; d < 3; ++d) c[d] += m.node_x[n[k]][d] / count;
  return c;
}

double max_diagonal(const Model& m, const std::array<int32_t, 4>& n) {
  double d = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) d = std::max(d, norm(sub(m.node_x[n[i]], m.node_x[n[j]])));
  return d;
}

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return std::fabs(dot(sub(b, a), cross(sub(c, a), sub(d, a)))) / 6.0;
}

double solid_volume(const Model& m, const SolidElement& e) {
  auto X = [&](int k) { return m.node_x[e.nodes[k]]; };
  if (e.shape == SolidShape::Wedge6)
    return tet_volume(X(0), X(1), X(2), X(3)) + tet_volume(X(1), X(2), X(3), X(4)) +
           tet_volume(X(2), X(3), X(4), X(5));
  static constexpr int kTets[6][3] = {{1, 2, 6}, {2, 3, 6}, {3, 7, 6}, {7, 4, 6}, {4, 5, 6}, {5, 1, 6}};
  double v = 0.0;
  for (const auto& t : kTets) v += tet_volume(X(0), X(t[0]), X(t[1]), X(t[2]));
  return v;
}

// Bulk modulus of a part's material for the contact stiffness; 0 when it has none.
double bulk_modulus(const Model& m, int part) {
  const Material& mat = m.materials[m.parts[part].material];
  if (const auto* e = std::get_if<MatElastic>(&mat.data)) return e->E / (3.0 * (1.0 - 2.0 * e->pr));
  if (const auto* o = std::get_if<MatOgden>(&mat.data)) return o->bulk_modulus();
  if (const auto* r = std::get_if<MatRigid>(&mat.data)) return r->E / (3.0 * (1.0 - 2.0 * r->pr));
  if (const auto* n = std::get_if<MatNull>(&mat.data)) return n->ym > 0.0 ? n->ym / (3.0 * (1.0 - 2.0 * n->pr)) : 0.0;
  return 0.0;
}

// The faces of a solid, each ordered so that its right-hand normal points out of the element
// when the element has positive volume (LS-DYNA hexahedron order; the wedge's faces are
// oriented by the element's centroid in faces_of()).
int element_faces(const SolidElement& e, std::array<std::array<int32_t, 4>, 6>& out) {
  const auto& n = e.nodes;
  if (e.shape == SolidShape::Hex8) {
    static constexpr int kF[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    for (int f = 0; f < 6; ++f) out[f] = {n[kF[f][0]], n[kF[f][1]], n[kF[f][2]], n[kF[f][3]]};
    return 6;
  }
  out[0] = {n[0], n[1], n[2], n[2]};
  out[1] = {n[3], n[4], n[5], n[5]};
  out[2] = {n[0], n[1], n[4], n[3]};
  out[3] = {n[1], n[2], n[5], n[4]};
  out[4] = {n[2], n[0], n[3], n[5]};
  return 5;
}

std::array<int32_t, 4> face_key(const std::array<int32_t, 4>& f) {
  std::array<int32_t, 4> k = f;
  std::sort(k.begin(), k.end());
  return k;
}

struct FaceOwner {
  int32_t solid = -1;  // Model::solids index
  int count = 0;
  std::array<int32_t, 4> oriented{};
};

// Orients a face outward from the solid (by its centroid) and fills the segment's data.
ContactSegment solid_segment(const Model& m, int32_t solid, std::array<int32_t, 4> f) {
  const SolidElement& e = m.solids[solid];
  const int npe = e.shape == SolidShape::Hex8 ? 8 : 6;
  const Vec3 ce = centroid(m, e.nodes.data(), npe);
  const bool tri = f[3] == f[2];
  const Vec3 cf = centroid(m, f.data(), tri ? 3 : 4);
  Vec3 a = area_vector(m, f);
  if (dot(a, sub(cf, ce)) < 0.0) {
    if (tri) f = {f[0], f[2], f[1], f[1]};
    else f = {f[0], f[3], f[2], f[1]};
    a = area_vector(m, f);
  }
  ContactSegment s;
  s.n = f;
  s.part = e.part;
  const double area = norm(a);
  const double vol = solid_volume(m, e);
  s.stiffness = bulk_modulus(m, e.part) * area * area / vol;
  s.depth = vol / area;
  return s;
}

ContactSegment shell_segment(const Model& m, const ShellElement& e) {
  ContactSegment s;
  s.n = e.nodes;
  s.shell = true;
  s.part = e.part;
  const int nn = e.triangle() ? 3 : 4;
  double t = 0.0;
  for (int k = 0; k < nn; ++k) t += e.thickness[k] / nn;
  s.thickness = t;
  s.stiffness = bulk_modulus(m, e.part) * norm(area_vector(m, e.nodes)) / max_diagonal(m, e.nodes);
  s.depth = t;
  return s;
}

std::string where(const SourceLoc& l) { return fmt::format("{}:{}", l.file, l.line); }

void part_segments(const Model& m, int part, std::vector<ContactSegment>& out) {
  std::map<std::array<int32_t, 4>, FaceOwner> faces;
  std::vector<std::array<int32_t, 4>> order;  // first appearance, for a deterministic order
  std::array<std::array<int32_t, 4>, 6> fs{};
  for (size_t s = 0; s < m.solids.size(); ++s) {
    if (m.solids[s].part != part) continue;
    const int nf = element_faces(m.solids[s], fs);
    for (int f = 0; f < nf; ++f) {
      const auto key = face_key(fs[f]);
      FaceOwner& o = faces[key];
      if (o.count++ == 0) {
        o.solid = static_cast<int32_t>(s);
        o.oriented = fs[f];
        order.push_back(key);
      }
    }
  }
  for (const auto& key : order) {
    const FaceOwner& o = faces[key];
    if (o.count == 1) out.push_back(solid_segment(m, o.solid, o.oriented));
  }
  for (const ShellElement& e : m.shells)
    if (e.part == part) out.push_back(shell_segment(m, e));
}

}  // namespace

std::vector<ContactSegment> contact_segments(const Model& m, const ContactSide& side) {
  std::vector<ContactSegment> out;
  switch (side.kind) {
    case ContactSide::Kind::Part: part_segments(m, side.index, out); break;
    case ContactSide::Kind::PartSet:
      for (int32_t p : m.part_sets[side.index].parts) part_segments(m, p, out);
      break;
    case ContactSide::Kind::SegmentSet: {
      // Each segment must lie on an element face: a solid's face gives orientation and stiffness,
      // a shell gives its thickness.
      const SegmentSet& set = m.segment_sets[side.index];
      std::map<std::array<int32_t, 4>, int32_t> solid_face, shell_face;
      std::array<std::array<int32_t, 4>, 6> fs{};
      for (size_t s = 0; s < m.solids.size(); ++s) {
        const int nf = element_faces(m.solids[s], fs);
        for (int f = 0; f < nf; ++f) solid_face.emplace(face_key(fs[f]), static_cast<int32_t>(s));
      }
      for (size_t s = 0; s < m.shells.size(); ++s) shell_face.emplace(face_key(m.shells[s].nodes), static_cast<int32_t>(s));
      for (const auto& seg : set.segments) {
        const auto key = face_key(seg);
        if (const auto it = shell_face.find(key); it != shell_face.end()) {
          ContactSegment cs = shell_segment(m, m.shells[it->second]);
          cs.n = seg;
          out.push_back(cs);
        } else if (const auto jt = solid_face.find(key); jt != solid_face.end()) {
          out.push_back(solid_segment(m, jt->second, seg));
        } else {
          throw SetupError(fmt::format("{}: *SET_SEGMENT {}: the segment {} {} {} {} is not a face of any solid or "
                                       "shell element; a contact segment takes its stiffness from the element "
                                       "under it",
                                       where(set.loc), set.id, m.node_ids[seg[0]], m.node_ids[seg[1]],
                                       m.node_ids[seg[2]], m.node_ids[seg[3]]));
        }
      }
      break;
    }
    default: break;
  }
  return out;
}

}  // namespace neckdyn
