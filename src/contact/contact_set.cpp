// Penalty contact: search (bucket sort of the master segments, candidates per slave node) and
// forces (node-to-segment projection, normal penalty, VDC damping, Coulomb friction); the
// equations are in docs/theory.md, "Contact".
#include "neckdyn/contact/contact_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <time.h>

#include <fmt/format.h>

#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

namespace {

using Vec3 = std::array<double, 3>;
// CPU time of the calling thread (the contact runs on one thread): the cost without the time
// the thread waits for a core on a loaded machine.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 at(const double* x, int32_t n) { return {x[3 * n], x[3 * n + 1], x[3 * n + 2]}; }

// LS-DYNA's SLSFAC default: the scale of the SOFT = 0 penalty.
constexpr double kSlsfac = 0.1;

// The closest point of a segment to p: shape-function weights w (4, a triangle's w[3] = 0), the
// point, the unit normal there (right-hand rule of the node order) and whether p projects inside.
struct Projection {
  std::array<double, 4> w{};
  Vec3 point{}, normal{};
  double d = 0.0;  // signed distance along the normal
  bool inside = false;
};

Projection project(const double* x, const std::array<int32_t, 4>& n, const Vec3& p) {
  Projection r;
  const Vec3 a = at(x, n[0]), b = at(x, n[1]), c = at(x, n[2]);
  if (n[3] == n[2]) {  // triangle: barycentric coordinates of the projection
    const Vec3 e1 = sub(b, a), e2 = sub(c, a), q = sub(p, a);
    const Vec3 nn = cross(e1, e2);
    const double n2 = dot(nn, nn);
    const double l = std::sqrt(n2);
    r.normal = {nn[0] / l, nn[1] / l, nn[2] / l};
    const double u = dot(cross(q, e2), nn) / n2, v = dot(cross(e1, q), nn) / n2;
    r.w = {1.0 - u - v, u, v, 0.0};
    constexpr double tol = -1e-6;
    r.inside = r.w[0] >= tol && u >= tol && v >= tol;
  } else {  // bilinear quadrilateral: Gauss-Newton on the natural coordinates from the centre
    const Vec3 d = at(x, n[3]);
    double xi = 0.0, eta = 0.0;
    Vec3 xs{}, xe{};
    for (int it = 0; it < 6; ++it) {
      const double w0 = 0.25 * (1 - xi) * (1 - eta), w1 = 0.25 * (1 + xi) * (1 - eta), w2 = 0.25 * (1 + xi) * (1 + eta),
                   w3 = 0.25 * (1 - xi) * (1 + eta);
      Vec3 X{};
      for (int k = 0; k < 3; ++k) {
        X[k] = w0 * a[k] + w1 * b[k] + w2 * c[k] + w3 * d[k];
        xs[k] = 0.25 * ((1 - eta) * (b[k] - a[k]) + (1 + eta) * (c[k] - d[k]));
        xe[k] = 0.25 * ((1 - xi) * (d[k] - a[k]) + (1 + xi) * (c[k] - b[k]));
      }
      const Vec3 res = sub(p, X);
      const double A = dot(xs, xs), B = dot(xs, xe), C = dot(xe, xe);
      const double r1 = dot(xs, res), r2 = dot(xe, res);
      const double det = A * C - B * B;
      if (!(det > 0.0)) break;
      const double dxi = (C * r1 - B * r2) / det, deta = (A * r2 - B * r1) / det;
      xi += dxi;
      eta += deta;
      xi = std::clamp(xi, -2.0, 2.0);
      eta = std::clamp(eta, -2.0, 2.0);
      if (std::fabs(dxi) + std::fabs(deta) < 1e-12) break;
    }
    for (int k = 0; k < 3; ++k) {
      xs[k] = 0.25 * ((1 - eta) * (b[k] - a[k]) + (1 + eta) * (c[k] - d[k]));
      xe[k] = 0.25 * ((1 - xi) * (d[k] - a[k]) + (1 + xi) * (c[k] - b[k]));
    }
    const Vec3 nn = cross(xs, xe);
    const double l = norm(nn);
    r.normal = {nn[0] / l, nn[1] / l, nn[2] / l};
    r.w = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
           0.25 * (1 - xi) * (1 + eta)};
    constexpr double tol = 1.0 + 1e-6;
    r.inside = std::fabs(xi) <= tol && std::fabs(eta) <= tol;
  }
  for (int k = 0; k < 3; ++k) r.point[k] = r.w[0] * a[k] + r.w[1] * b[k] + r.w[2] * c[k] + (n[3] == n[2] ? 0.0 : r.w[3] * at(x, n[3])[k]);
  r.d = dot(sub(p, r.point), r.normal);
  return r;
}

double seg_area(const double* x, const std::array<int32_t, 4>& n) {
  const Vec3 c = cross(sub(at(x, n[2]), at(x, n[0])), sub(at(x, n[3]), at(x, n[1])));
  return 0.5 * norm(c);
}

double seg_size(const double* x, const std::array<int32_t, 4>& n) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) s = std::max(s, norm(sub(at(x, n[i]), at(x, n[j]))));
  return s;
}

std::vector<int32_t> unique_sorted(std::vector<int32_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// Nodes on rigid bodies, from the model (the rigid set is built later in the set-up).
std::vector<uint8_t> rigid_nodes(const Model& m) {
  std::vector<uint8_t> r(m.node_x.size(), 0);
  auto rigid_part = [&](int p) { return p >= 0 && std::holds_alternative<MatRigid>(m.materials[m.parts[p].material].data); };
  for (const SolidElement& e : m.solids)
    if (rigid_part(e.part))
      for (int32_t n : e.nodes)
        if (n >= 0) r[n] = 1;
  for (const ShellElement& e : m.shells)
    if (rigid_part(e.part))
      for (int32_t n : e.nodes) r[n] = 1;
  for (const ExtraNodes& en : m.extra_nodes)
    for (int32_t n : en.nodes) r[n] = 1;
  for (const NodalRigidBody& b : m.nodal_rigid_bodies)
    for (int32_t n : b.nodes) r[n] = 1;
  return r;
}

}  // namespace

// One node-to-segment pass: the slave nodes of the pass against the master segments.
struct ContactSet::Pass {
  std::vector<int32_t> nodes;     // slave nodes (model indices)
  std::vector<int32_t> node_row;  // their rows
  std::vector<double> node_t;     // their contact thickness
  std::vector<double> node_k;     // SOFT = 0 factor of their own segments (mean), 0 for bare nodes
  bool reverse = false;           // the master side's nodes against the slave side's segments
  const std::vector<ContactSegment>* segs = nullptr;
  std::vector<std::array<int32_t, 4>> seg_row;  // rows of each segment's nodes
  std::vector<double> seg_t;      // contact thickness of each segment
  std::vector<double> seg_area;   // reference area
  // Candidates of each slave node from the last search (CSR, segment indices ascending).
  std::vector<int32_t> cand_ptr, cand;
  double reach = 0.0;  // how far from a segment a node is a candidate (search distance)
  // Per slave node: friction force (3), side of a two-sided segment (+1, -1, 0: not known),
  // initial penetration kept (IGNORE 1, 2).
  std::vector<double> ft;
  std::vector<int8_t> side;
  std::vector<double> p0;
};

struct ContactSet::Iface {
  ContactInterface def;
  std::vector<ContactSegment> sseg, mseg;
  std::vector<int32_t> snodes, mnodes;  // nodes of each side
  int64_t srow0 = 0, mrow0 = 0;         // first row of each side
  std::vector<Pass> passes;
  std::vector<int64_t> rows;          // all rows of the interface
  std::vector<double> x_search;       // positions of its rows' nodes at the last search
  double margin = 0.0;                // motion allowed between searches
  int64_t since_search = 0;
  bool searched = false;
  double e_slave = 0, e_master = 0, e_fric = 0;
  std::array<double, 3> fs{}, fm{};
  int64_t in_contact = 0;
};

ContactSet::~ContactSet() = default;
ContactSet::ContactSet(ContactSet&&) noexcept = default;

ContactSet::ContactSet(const Model& model, std::vector<double>& X, const std::vector<uint8_t>& rigid_given) {
  const std::vector<uint8_t> rigid = rigid_given.empty() ? rigid_nodes(model) : rigid_given;
  // Shell thickness at each node (the thickest shell there), for slave nodes on shells.
  std::vector<double> node_shell_t(model.node_x.size(), 0.0);
  for (const ShellElement& e : model.shells)
    for (int k = 0; k < 4; ++k) node_shell_t[e.nodes[k]] = std::max(node_shell_t[e.nodes[k]], e.thickness[k]);

  using T = ContactInterface::Type;
  for (const ContactInterface& def : model.contacts) {
    Iface c;
    c.def = def;
    const std::string name = fmt::format("{}:{}: {}", def.loc.file, def.loc.line, def.keyword);
    if (def.slave.kind == ContactSide::Kind::NodeSet) {
      c.snodes = unique_sorted(model.node_sets[def.slave.index].nodes);
    } else {
      c.sseg = contact_segments(model, def.slave);
      std::vector<int32_t> ns;
      for (const ContactSegment& s : c.sseg)
        for (int32_t n : s.n) ns.push_back(n);
      c.snodes = unique_sorted(ns);
    }
    if (def.type == T::SingleSurface) {
      c.mseg = c.sseg;
    } else {
      c.mseg = contact_segments(model, def.master);
      std::vector<int32_t> ns;
      for (const ContactSegment& s : c.mseg)
        for (int32_t n : s.n) ns.push_back(n);
      c.mnodes = unique_sorted(ns);
    }
    if (c.snodes.empty() || (def.type != T::SingleSurface && c.mseg.empty()) ||
        (def.type == T::SingleSurface && c.sseg.empty()))
      throw SetupError(fmt::format("{}: the {} side has no {}", name, c.snodes.empty() ? "slave" : "master",
                                   c.snodes.empty() ? "nodes" : "segments"));
    const bool soft0 = def.soft == 0;
    for (const auto* segs : {&c.sseg, &c.mseg})
      for (const ContactSegment& s : *segs)
        if (soft0 && !(s.stiffness > 0.0))
          throw SetupError(fmt::format("{}: part {} has no stiffness for the contact penalty (SOFT = 0 takes it "
                                       "from the material's bulk modulus; *MAT_NULL needs YM)",
                                       name, model.parts[s.part].id));
    ifaces_.push_back(std::move(c));
  }

  // Rows: each interface's slave-side nodes, then its master-side nodes.
  for (Iface& c : ifaces_) {
    c.srow0 = static_cast<int64_t>(row_node_.size());
    for (int32_t n : c.snodes) row_node_.push_back(n);
    c.mrow0 = static_cast<int64_t>(row_node_.size());
    for (int32_t n : c.mnodes) row_node_.push_back(n);
    for (int64_t r = c.srow0; r < static_cast<int64_t>(row_node_.size()); ++r) c.rows.push_back(r);
  }
  f_.assign(3 * row_node_.size(), 0.0);
  f_prev_ = f_;
  x_prev_ = f_;

  // Passes.
  for (Iface& c : ifaces_) {
    const ContactInterface& def = c.def;
    auto row_of = [&](const std::vector<int32_t>& nodes, int64_t row0, int32_t n) {
      return static_cast<int32_t>(row0 + (std::lower_bound(nodes.begin(), nodes.end(), n) - nodes.begin()));
    };
    auto make_pass = [&](bool reverse) {
      Pass p;
      p.reverse = reverse;
      const std::vector<int32_t>& nodes = reverse ? c.mnodes : c.snodes;
      const int64_t nrow0 = reverse ? c.mrow0 : c.srow0;
      p.segs = reverse ? &c.sseg : &c.mseg;
      const bool single = def.type == T::SingleSurface;
      const std::vector<int32_t>& seg_nodes = (reverse || single) ? c.snodes : c.mnodes;
      const int64_t srow0 = (reverse || single) ? c.srow0 : c.mrow0;
      const double node_sft = reverse ? def.sfmt : def.sfst, node_st = reverse ? def.mst : def.sst;
      const double seg_sft = reverse ? def.sfst : def.sfmt, seg_st = reverse ? def.sst : def.mst;
      p.nodes = nodes;
      for (int32_t n : nodes) {
        p.node_row.push_back(row_of(nodes, nrow0, n));
        p.node_t.push_back(node_sft * (node_st > 0.0 ? node_st : node_shell_t[n]));
      }
      // The slave nodes' own stiffness: the mean SOFT = 0 factor of the segments around them.
      const std::vector<ContactSegment>& own = reverse ? c.mseg : c.sseg;
      std::vector<double> ksum(nodes.size(), 0.0), kcount(nodes.size(), 0.0);
      for (const ContactSegment& s : own)
        for (int k = 0; k < (s.n[3] == s.n[2] ? 3 : 4); ++k) {
          const auto it = std::lower_bound(nodes.begin(), nodes.end(), s.n[k]);
          if (it == nodes.end() || *it != s.n[k]) continue;
          ksum[it - nodes.begin()] += s.stiffness;
          kcount[it - nodes.begin()] += 1.0;
        }
      const double own_sf = reverse ? def.sfm : def.sfs;
      for (size_t i = 0; i < nodes.size(); ++i) p.node_k.push_back(kcount[i] > 0 ? own_sf * ksum[i] / kcount[i] : 0.0);
      double size_sum = 0.0;
      for (const ContactSegment& s : *p.segs) {
        std::array<int32_t, 4> rr{};
        for (int k = 0; k < 4; ++k) rr[k] = row_of(seg_nodes, srow0, s.n[k]);
        p.seg_row.push_back(rr);
        p.seg_t.push_back(seg_sft * (seg_st > 0.0 ? seg_st : s.thickness));
        p.seg_area.push_back(seg_area(X.data(), s.n));
        size_sum += seg_size(X.data(), s.n);
      }
      // Reach: how far from a segment (along its normal, either side) a node can be in contact
      // (the largest offset o plus the largest release depth beyond it, evaluate()), plus the
      // motion allowed between searches.
      double tn = 0.0, release = 0.0;
      for (double t : p.node_t) tn = std::max(tn, t);
      double omax = 0.0;
      for (size_t s = 0; s < p.segs->size(); ++s) omax = std::max(omax, 0.5 * (tn + p.seg_t[s]));
      for (size_t s = 0; s < p.segs->size(); ++s) {
        const ContactSegment& sg = (*p.segs)[s];
        const double o = 0.5 * (tn + p.seg_t[s]);
        const double r = def.penmax > 0.0 ? def.penmax
                         : sg.shell      ? (o > 0.0 ? 0.5 * o : 0.25 * std::sqrt(p.seg_area[s]))
                                         : 0.5 * sg.depth;
        release = std::max(release, r);
      }
      const double mean = size_sum / std::max<size_t>(1, p.segs->size());
      c.margin = std::max(c.margin, 0.25 * mean);
      p.reach = omax + release + 0.25 * mean;
      p.ft.assign(3 * nodes.size(), 0.0);
      p.side.assign(nodes.size(), 0);
      p.p0.assign(nodes.size(), 0.0);
      c.passes.push_back(std::move(p));
    };
    make_pass(false);
    if (def.type == T::SurfaceToSurface) make_pass(true);
  }
  initial_penetrations(model, X, rigid);
}

void ContactSet::search(Pass& p, const double* x) {
  const std::vector<ContactSegment>& segs = *p.segs;
  const int ns = static_cast<int>(segs.size());
  // Boxes of the segments, inflated by the reach.
  std::vector<double> box(6 * static_cast<size_t>(ns));
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, size_sum = 0.0;
  for (int s = 0; s < ns; ++s) {
    double* b = &box[6 * s];
    for (int d = 0; d < 3; ++d) {
      b[d] = 1e300;
      b[3 + d] = -1e300;
    }
    for (int32_t n : segs[s].n)
      for (int d = 0; d < 3; ++d) {
        b[d] = std::min(b[d], x[3 * n + d]);
        b[3 + d] = std::max(b[3 + d], x[3 * n + d]);
      }
    size_sum += std::max({b[3] - b[0], b[4] - b[1], b[5] - b[2]});
    for (int d = 0; d < 3; ++d) {
      b[d] -= p.reach;
      b[3 + d] += p.reach;
      lo[d] = std::min(lo[d], b[d]);
      hi[d] = std::max(hi[d], b[3 + d]);
    }
  }
  // Bucket grid: cells about the size of an inflated segment, at most ~8 cells per segment.
  double h = size_sum / std::max(1, ns) + 2.0 * p.reach;
  int dims[3] = {1, 1, 1};
  for (;;) {
    int64_t cells = 1;
    for (int d = 0; d < 3; ++d) {
      dims[d] = std::max(1, static_cast<int>(std::ceil((hi[d] - lo[d]) / h)));
      cells *= dims[d];
    }
    if (cells <= 8 * int64_t{ns} + 64) break;
    h *= 1.5;
  }
  auto cell = [&](int i, int j, int k) { return (static_cast<int64_t>(k) * dims[1] + j) * dims[0] + i; };
  auto index = [&](double v, int d) { return std::clamp(static_cast<int>((v - lo[d]) / h), 0, dims[d] - 1); };
  const int64_t nc = int64_t{dims[0]} * dims[1] * dims[2];
  bucket_ptr_.assign(nc + 1, 0);
  for (int round = 0; round < 2; ++round) {
    std::vector<int64_t> fill;
    if (round == 1) fill.assign(bucket_ptr_.begin(), bucket_ptr_.end() - 1);
    for (int s = 0; s < ns; ++s) {
      const double* b = &box[6 * s];
      for (int k = index(b[2], 2); k <= index(b[5], 2); ++k)
        for (int j = index(b[1], 1); j <= index(b[4], 1); ++j)
          for (int i = index(b[0], 0); i <= index(b[3], 0); ++i) {
            if (round == 0) ++bucket_ptr_[cell(i, j, k) + 1];
            else bucket_[fill[cell(i, j, k)]++] = s;
          }
    }
    if (round == 0) {
      for (int64_t c = 0; c < nc; ++c) bucket_ptr_[c + 1] += bucket_ptr_[c];
      bucket_.assign(bucket_ptr_[nc], 0);
    }
  }
  // Candidates: the segments of the node's cell whose inflated box holds the node (ascending,
  // as the cell lists are).
  p.cand_ptr.assign(p.nodes.size() + 1, 0);
  p.cand.clear();
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    const double* xn = &x[3 * p.nodes[i]];
    bool outside = false;
    for (int d = 0; d < 3; ++d) outside |= xn[d] < lo[d] || xn[d] > hi[d];
    if (!outside) {
      const int64_t c = cell(index(xn[0], 0), index(xn[1], 1), index(xn[2], 2));
      for (int64_t q = bucket_ptr_[c]; q < bucket_ptr_[c + 1]; ++q) {
        const int s = bucket_[q];
        const double* b = &box[6 * s];
        if (xn[0] < b[0] || xn[0] > b[3] || xn[1] < b[1] || xn[1] > b[4] || xn[2] < b[2] || xn[2] > b[5]) continue;
        const auto& sn = segs[s].n;
        if (sn[0] == p.nodes[i] || sn[1] == p.nodes[i] || sn[2] == p.nodes[i] || sn[3] == p.nodes[i]) continue;
        p.cand.push_back(s);
      }
    }
    p.cand_ptr[i + 1] = static_cast<int32_t>(p.cand.size());
  }
  ++searches_;
}

// The contact of slave node i of pass p: the candidate segment with the smallest penetration
// among those it penetrates (within the release depth), or seg = -1. side_out: the side of a
// two-sided segment the node is on (kept while in contact, from the nearest segment otherwise).
ContactSet::Hit ContactSet::evaluate(const Iface& c, const Pass& p, size_t i, const double* x) const {
  Hit best;
  const Vec3 xs = at(x, p.nodes[i]);
  double nearest = std::numeric_limits<double>::infinity();
  best.side = p.side[i];
  int8_t hint = 0;
  for (int32_t q = p.cand_ptr[i]; q < p.cand_ptr[i + 1]; ++q) {
    const int s = p.cand[q];
    const ContactSegment& seg = (*p.segs)[s];
    // Quick rejection: the distance from the plane of the diagonals, against the reach.
    {
      const Vec3 a = at(x, seg.n[0]), b = at(x, seg.n[1]), cc = at(x, seg.n[2]), dd = at(x, seg.n[3]);
      const Vec3 nd = cross(sub(cc, a), sub(dd, b));
      const double l = norm(nd);
      const Vec3 mid{0.25 * (a[0] + b[0] + cc[0] + dd[0]), 0.25 * (a[1] + b[1] + cc[1] + dd[1]),
                     0.25 * (a[2] + b[2] + cc[2] + dd[2])};
      if (l > 0.0 && std::fabs(dot(sub(xs, mid), nd)) > p.reach * l) continue;
    }
    const Projection pr = project(x, seg.n, xs);
    if (!pr.inside) continue;
    const double off = 0.5 * (p.node_t[i] + p.seg_t[s]);
    double pen = 0.0, lim = 0.0;
    int8_t sd = 1;
    if (seg.shell) {
      sd = p.side[i] != 0 ? p.side[i] : (pr.d >= 0.0 ? 1 : -1);
      pen = off - sd * pr.d;
      const double size = std::sqrt(p.seg_area[s]);
      lim = off + (c.def.penmax > 0.0 ? c.def.penmax : (off > 0.0 ? 0.5 * off : 0.25 * size));
      if (std::fabs(pr.d) < nearest) {
        nearest = std::fabs(pr.d);
        hint = pr.d >= 0.0 ? 1 : -1;
      }
    } else {
      pen = off - pr.d;
      lim = off + (c.def.penmax > 0.0 ? c.def.penmax : 0.5 * seg.depth);
    }
    if (!(pen > 0.0) || pen > lim) continue;
    if (best.seg < 0 || pen < best.pen) {
      best.seg = s;
      best.pen = pen;
      best.w = pr.w;
      best.n = {sd * pr.normal[0], sd * pr.normal[1], sd * pr.normal[2]};
      best.side = seg.shell ? sd : 0;
    }
  }
  if (best.seg < 0) best.side = hint;
  return best;
}

void ContactSet::initial_penetrations(const Model& model, std::vector<double>& X, const std::vector<uint8_t>& rigid) {
  for (Iface& c : ifaces_) {
    for (Pass& p : c.passes) {
      search(p, X.data());
      int64_t count = 0, moved = 0;
      double worst = 0.0;
      int32_t worst_node = -1, worst_seg = -1;
      for (size_t i = 0; i < p.nodes.size(); ++i) {
        const Hit h = evaluate(c, p, i, X.data());
        p.side[i] = h.side;
        // A node on the surface to round-off (1e-9 of the segment's size) is touching, not in it.
        if (h.seg < 0 || h.pen <= 1e-9 * std::sqrt(p.seg_area[h.seg])) continue;
        ++count;
        if (h.pen > worst) {
          worst = h.pen;
          worst_node = p.nodes[i];
          worst_seg = h.seg;
        }
        const int32_t n = p.nodes[i];
        if (c.def.ignore == 0 && !rigid[n]) {
          for (int d = 0; d < 3; ++d) X[3 * n + d] += h.pen * h.n[d];
          ++moved;
        } else {
          p.p0[i] = h.pen;
        }
      }
      if (count == 0) continue;
      const auto& sn = (*p.segs)[worst_seg].n;
      std::string what;
      if (moved == count) what = "moved back onto the surface (IGNORE = 0)";
      else if (moved > 0) what = fmt::format("{} moved back onto the surface (IGNORE = 0), {} on rigid bodies kept and tracked", moved, count - moved);
      else what = fmt::format("kept and tracked (IGNORE = {})", c.def.ignore);
      notes_.push_back(fmt::format("{}:{}: {}{}{}: {} initially penetrating {} nodes, deepest {:.6g} at node {} "
                                   "(segment {} {} {} {}); {}",
                                   c.def.loc.file, c.def.loc.line, c.def.keyword,
                                   c.def.id != 0 ? fmt::format(" {}", c.def.id) : std::string(),
                                   p.reverse ? " (master nodes)" : "", count, p.reverse ? "master" : "slave", worst,
                                   model.node_ids[worst_node], model.node_ids[sn[0]], model.node_ids[sn[1]],
                                   model.node_ids[sn[2]], model.node_ids[sn[3]], what));
    }
    c.searched = false;
  }
}

void ContactSet::compute(const ForceInput& in) {
  const double t0 = thread_seconds();
  if (dt_soft_ == 0.0 && in.dt_hist > 0.0) dt_soft_ = in.dt_hist;
  std::fill(f_.begin(), f_.end(), 0.0);
  // Search where the nodes have moved far enough since the last one (or BSORT cycles passed).
  for (Iface& c : ifaces_) {
    bool due = !c.searched || (c.def.bsort > 0 && c.since_search >= c.def.bsort);
    if (!due) {
      double worst = 0.0;
      for (size_t k = 0; k < c.rows.size(); ++k) {
        const int32_t n = row_node_[c.rows[k]];
        double d2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double u = in.x[3 * n + d] - c.x_search[3 * k + d];
          d2 += u * u;
        }
        worst = std::max(worst, d2);
      }
      due = 2.0 * std::sqrt(worst) > c.margin;
    }
    if (!due) {
      ++c.since_search;
      continue;
    }
    for (Pass& p : c.passes) search(p, in.x);
    c.x_search.resize(3 * c.rows.size());
    for (size_t k = 0; k < c.rows.size(); ++k)
      for (int d = 0; d < 3; ++d) c.x_search[3 * k + d] = in.x[3 * row_node_[c.rows[k]] + d];
    c.searched = true;
    c.since_search = 1;
  }
  const double t1 = thread_seconds();
  for (Iface& c : ifaces_) {
    c.fs = {0, 0, 0};
    c.fm = {0, 0, 0};
    c.in_contact = 0;
    const bool active = in.t >= c.def.bt && in.t <= c.def.dt;
    for (Pass& p : c.passes) pass_forces(c, p, in, active);
  }
  search_s_ += t1 - t0;
  force_s_ += thread_seconds() - t1;
}

void ContactSet::pass_forces(Iface& c, Pass& p, const ForceInput& in, bool active) {
  const ContactInterface& def = c.def;
  const std::vector<double>& mass = *in.mass;
  const double sf = p.reverse ? def.sfs : def.sfm;
  const bool friction = def.fs > 0.0 || def.fd > 0.0;
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    double* ft = &p.ft[3 * i];
    const Hit h = active ? evaluate(c, p, i, in.x) : Hit{};
    p.side[i] = h.side;
    if (h.seg < 0) {
      ft[0] = ft[1] = ft[2] = 0.0;
      continue;
    }
    // IGNORE 1, 2: an initial penetration is subtracted, and forgotten as the node backs out.
    if (h.pen < p.p0[i]) p.p0[i] = h.pen;
    const double pen = h.pen - p.p0[i];
    if (!(pen > 0.0)) {
      ft[0] = ft[1] = ft[2] = 0.0;
      continue;
    }
    const int32_t ns = p.nodes[i];
    const ContactSegment& seg = (*p.segs)[h.seg];
    const int nk = seg.n[3] == seg.n[2] ? 3 : 4;
    double mm = 0.0;
    Vec3 vm{0, 0, 0};
    for (int k = 0; k < nk; ++k) {
      mm += h.w[k] * mass[seg.n[k]];
      for (int d = 0; d < 3; ++d) vm[d] += h.w[k] * in.v[3 * seg.n[k] + d];
    }
    const double ms = mass[ns];
    // SOFT = 0: the smaller of the segment's and the slave node's own stiffness (a bare node
    // has none); SOFT = 1: at least the spring that is stable with the smaller mass at the
    // first step.
    double k0 = kSlsfac * sf * seg.stiffness;
    if (p.node_k[i] > 0.0) k0 = std::min(k0, kSlsfac * p.node_k[i]);
    double k = k0;
    if (def.soft == 1 && dt_soft_ > 0.0 && std::min(ms, mm) > 0.0)
      k = std::max(k0, 0.5 * def.sofscl * std::min(ms, mm) / (dt_soft_ * dt_soft_));
    const Vec3& n = h.n;
    const Vec3 vrel{in.v[3 * ns] - vm[0], in.v[3 * ns + 1] - vm[1], in.v[3 * ns + 2] - vm[2]};
    const double vn = dot(vrel, n);
    double fn = k * pen;
    if (def.vdc > 0.0 && ms > 0.0 && mm > 0.0) {
      const double omega = std::sqrt(k * (ms + mm) / (ms * mm));
      fn -= def.vdc / 100.0 * 2.0 * std::min(ms, mm) * omega * vn;
    }
    fn = std::max(fn, 0.0);
    Vec3 F{fn * n[0], fn * n[1], fn * n[2]};
    if (friction && k > 0.0) {
      const Vec3 vt{vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
      const double speed = norm(vt);
      const double mu = def.fsf * (def.fd + (def.fs - def.fd) * std::exp(-def.dc * speed));
      // The stick spring's force, turned into the current tangent plane, plus k times the
      // tangential slip of this step; capped at mu fn (and VC times the segment's area).
      const double fo_n = ft[0] * n[0] + ft[1] * n[1] + ft[2] * n[2];
      const double dt = in.dt_hist;
      Vec3 trial{ft[0] - fo_n * n[0] - k * vt[0] * dt, ft[1] - fo_n * n[1] - k * vt[1] * dt,
                 ft[2] - fo_n * n[2] - k * vt[2] * dt};
      double flim = mu * fn;
      if (def.vc > 0.0) flim = std::min(flim, def.vc * def.vsf * p.seg_area[h.seg]);
      const double mag = norm(trial);
      if (mag > flim) {
        const double scale = mag > 0.0 ? flim / mag : 0.0;
        c.e_fric += (mag - flim) * flim / k;
        for (double& t : trial) t *= scale;
      }
      for (int d = 0; d < 3; ++d) {
        ft[d] = trial[d];
        F[d] += trial[d];
      }
    } else {
      ft[0] = ft[1] = ft[2] = 0.0;
    }
    double* fs = &f_[3 * p.node_row[i]];
    for (int d = 0; d < 3; ++d) fs[d] += F[d];
    for (int q = 0; q < nk; ++q) {
      double* fm = &f_[3 * p.seg_row[h.seg][q]];
      for (int d = 0; d < 3; ++d) fm[d] -= h.w[q] * F[d];
    }
    auto& a = p.reverse ? c.fm : c.fs;
    auto& b = p.reverse ? c.fs : c.fm;
    for (int d = 0; d < 3; ++d) {
      a[d] += F[d];
      b[d] -= F[d];
    }
    ++c.in_contact;
  }
}

StepLimit ContactSet::finish(const ForceInput& in) {
  for (size_t r = 0; r < row_node_.size(); ++r)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(f_[3 * r + d])) {
        for (const Iface& c : ifaces_)
          if (static_cast<int64_t>(r) >= c.srow0 &&
              static_cast<int64_t>(r) < c.mrow0 + static_cast<int64_t>(c.mnodes.size()))
            throw SolverError(fmt::format("{}:{}: {} {}: non-finite contact force at node {} (cycle {})",
                                          c.def.loc.file, c.def.loc.line, c.def.keyword, c.def.id,
                                          in.model->node_ids[row_node_[r]], in.cycle));
        throw SolverError("non-finite contact force");
      }
  // Work of the contact forces over the step (trapezoidal): the sliding energy of each side.
  if (have_prev_) {
    for (Iface& c : ifaces_)
      for (int64_t r : c.rows) {
        const int32_t n = row_node_[r];
        double w = 0.0;
        for (int d = 0; d < 3; ++d)
          w += 0.5 * (f_prev_[3 * r + d] + f_[3 * r + d]) * (in.x[3 * n + d] - x_prev_[3 * r + d]);
        (r < c.mrow0 ? c.e_slave : c.e_master) -= w;
      }
  }
  for (size_t r = 0; r < row_node_.size(); ++r)
    for (int d = 0; d < 3; ++d) x_prev_[3 * r + d] = in.x[3 * row_node_[r] + d];
  f_prev_ = f_;
  have_prev_ = true;
  return {};
}

int ContactSet::size() const { return static_cast<int>(ifaces_.size()); }

int64_t ContactSet::slave_node_count() const {
  int64_t n = 0;
  for (const Iface& c : ifaces_)
    for (const Pass& p : c.passes) n += static_cast<int64_t>(p.nodes.size());
  return n;
}

ContactSet::Result ContactSet::result(int i) const {
  const Iface& c = ifaces_[i];
  Result r;
  r.slave_force = c.fs;
  r.master_force = c.fm;
  r.slave_energy = c.e_slave;
  r.master_energy = c.e_master;
  r.friction_energy = c.e_fric;
  r.contacts = c.in_contact;
  return r;
}

double ContactSet::energy() const {
  double e = 0.0;
  for (const Iface& c : ifaces_) e += c.e_slave + c.e_master;
  return e;
}

double ContactSet::friction_energy() const {
  double e = 0.0;
  for (const Iface& c : ifaces_) e += c.e_fric;
  return e;
}

}  // namespace neckdyn
