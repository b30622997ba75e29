#include "neckdyn/output/neck_outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <array>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "neckdyn/materials/joint6dof.hpp"
#include "neckdyn/output/writers.hpp"

namespace neckdyn {

namespace fs = std::filesystem;

namespace {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

constexpr double kG = 9.80665;  // standard gravity, m/s^2

std::string g(double v) { return fmt::format("{:.9g}", v + 0.0); }  // + 0.0: no "-0"

Mat3 mat_of(const double* R) {
  Mat3 m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = R[3 * i + j];
  return m;
}
using joint::mul;
using joint::transpose;
Vec3 mat_vec(const Mat3& a, const Vec3& v) { return joint::mulv(a, v); }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Sagittal angle of a body: the angle of its rotated x axis about +y, flexion (x towards -z)
// positive.
double sagittal_angle(const double* R) { return std::atan2(-R[6], R[0]); }

double lerp(double a, double b, double f) { return a + f * (b - a); }

// 95th percentile with linear interpolation between order statistics (position 0.95 (n - 1)).
double percentile95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const double pos = 0.95 * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The rigid body of part p: the body of a node of its elements or extra nodes, or of a part it is
// merged with; -1 if none is found.
int body_of_part(const Model& m, const Simulation& sim, int p) {
  std::vector<int> todo{p}, seen;
  while (!todo.empty()) {
    const int q = todo.back();
    todo.pop_back();
    if (std::find(seen.begin(), seen.end(), q) != seen.end()) continue;
    seen.push_back(q);
    for (const SolidElement& el : m.solids)
      if (el.part == q && sim.rigid_body_of_node(el.nodes[0]) >= 0) return sim.rigid_body_of_node(el.nodes[0]);
    for (const ExtraNodes& x : m.extra_nodes)
      if (x.part == q)
        for (int32_t n : x.nodes)
          if (sim.rigid_body_of_node(n) >= 0) return sim.rigid_body_of_node(n);
    for (const RigidMerge& rm : m.rigid_merges) {
      if (rm.lead == q) todo.push_back(rm.constrained);
      if (rm.constrained == q) todo.push_back(rm.lead);
    }
  }
  for (int b = 0; b < sim.rigid_body_count(); ++b)
    if (sim.rigid_body_result(b).id == m.parts[p].id) return b;
  return -1;
}

}  // namespace

struct NeckOutputs::Impl {
  std::string dir;
  // --- kinematics.csv
  bool kinematics = false;
  int head = -1, t1 = -1;          // rigid body indices
  int32_t origin = -1;             // T1 origin node, -1: T1 centre of mass
  int occ = -1;                    // Model::beams index, -1: none
  bool head_is_node1 = false;      // the head is body A (node 1) of the joint
  int occ_a = -1, occ_b = -1;      // bodies of nodes 1 and 2
  Mat3 q0{};
  double triad = 0.5;
  double dt_out = 0.001;
  std::unique_ptr<CsvFile> csv;
  // --- segments.csv: per level the lower and upper rigid bodies and their reference offset
  struct Segment {
    int lower = -1, upper = -1;
  };
  std::vector<Segment> segments;
  std::vector<double> seg0;  // the first row's segment values (its translations are the zero)
  std::unique_ptr<CsvFile> seg_csv;

  struct Kin {  // positions, angles and joint loads at a cycle time
    double t = 0;
    double th_head = 0, th_t1 = 0;
    Vec3 d{};
    std::array<double, 3> occ{};
    std::vector<double> seg;  // 6 per segment: rotation vector (x, y, z) and translation (x, y, z)
  };
  struct Acc {  // accelerations at a cycle time (the time before the step that produced them)
    double t = 0;
    Vec3 a{};
    double alpha_y = 0;
    Vec3 t1a{};  // T1 centre-of-mass acceleration
  };
  struct Row {
    double t = 0;
    Kin k;
  };
  std::optional<Kin> prev;
  std::optional<Acc> acc_prev, acc_cur;
  double raw_head = 0, raw_t1 = 0;
  Vec3 d0{};
  int64_t next_row = 0;
  std::deque<Row> pending;  // rows with positions, waiting for the acceleration of their time

  // --- muscles.csv
  struct Group {
    std::string name;
    char side = 'L';
    double volume = 0;
    std::vector<int32_t> elements;  // Model::solids indices
    std::vector<bool> end_plate;    // element has a node on a rigid body
  };
  std::vector<Group> groups;
  std::vector<int32_t> tracked;                       // all muscle elements
  std::vector<double> emax, temax, wmax, twmax;       // parallel to tracked
  std::vector<size_t> first_of_group;                 // offset of each group in tracked

  Kin kin_now(const Simulation& sim);
  void take_rows(double t);
  void write_row(const Row& r, const Acc& a);
  void write_muscles() const;
};

NeckOutputs::NeckOutputs(const std::string& dir, const Simulation& sim) : impl_(std::make_unique<Impl>()) {
  Impl& o = *impl_;
  o.dir = dir;
  const Model& m = sim.model();
  const NeckInfo& n = m.neck;
  if (n.has_kinematics()) {
    o.head = body_of_part(m, sim, n.head_part);
    o.t1 = body_of_part(m, sim, n.t1_part);
  }
  if (n.has_kinematics() && (o.head < 0 || o.t1 < 0)) {
    // The reader checks that both are *MAT_RIGID parts; a part without elements or nodes has no body.
    std::fprintf(stderr, "warning: $NECKDYN HEAD/T1: part %lld is on no rigid body; no kinematics.csv\n",
                 static_cast<long long>(m.parts[o.head < 0 ? n.head_part : n.t1_part].id));
  } else if (n.has_kinematics()) {
    o.origin = n.t1_origin_node;
    o.dt_out = n.kinematics_dt;
    if (n.occ_joint >= 0) {
      const BeamElement& el = m.beams[n.occ_joint];
      o.occ = n.occ_joint;
      o.occ_a = sim.rigid_body_of_node(el.n1);
      o.occ_b = sim.rigid_body_of_node(el.n2);
      o.head_is_node1 = o.occ_a == o.head;
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) o.q0[i][j] = el.axes0[j][i];  // columns r, s, t
      const double scoor = m.beam_sections[m.parts[el.part].section_beam].scoor;
      o.triad = scoor < 0 ? 0.0 : scoor > 0 ? 1.0 : 0.5;
    }
    o.kinematics = true;
    std::string seg_header = "time_ms";
    for (const NeckSegment& ns : n.segments) {
      Impl::Segment sg;
      sg.lower = body_of_part(m, sim, ns.lower_part);
      sg.upper = body_of_part(m, sim, ns.upper_part);
      if (sg.lower < 0 || sg.upper < 0) {
        std::fprintf(stderr, "warning: $NECKDYN SEGMENT %s: a part is on no rigid body; left out of segments.csv\n",
                     ns.name.c_str());
        continue;
      }
      o.segments.push_back(sg);
      for (const char* q : {"lat_deg", "flex_deg", "axial_deg", "x_mm", "y_mm", "z_mm"})
        seg_header += fmt::format(",{}_{}", ns.name, q);
    }
    if (!o.segments.empty()) o.seg_csv = std::make_unique<CsvFile>(dir + "/segments.csv", seg_header);
    o.csv = std::make_unique<CsvFile>(
        dir + "/kinematics.csv",
        "time_ms,head_rot_y_deg,t1_rot_y_deg,head_rot_rel_t1_deg,head_x_rel_t1_mm,head_y_rel_t1_mm,"
        "head_z_rel_t1_mm,head_ax_g,head_ay_g,head_az_g,head_alpha_y_rad_s2,occ_fx_n,occ_fz_n,occ_my_nm,"
        "t1_ax_g,t1_az_g");
  }
  for (const NeckMuscle& mu : n.muscles) {
    auto it = std::find_if(o.groups.begin(), o.groups.end(),
                           [&](const Impl::Group& gr) { return gr.name == mu.name && gr.side == mu.side; });
    if (it == o.groups.end()) {
      o.groups.push_back(Impl::Group{mu.name, mu.side, 0.0, {}, {}});
      it = o.groups.end() - 1;
    }
    for (size_t e = 0; e < m.solids.size(); ++e) {
      const SolidElement& el = m.solids[e];
      if (el.part != mu.part) continue;
      it->elements.push_back(static_cast<int32_t>(e));
      it->volume += sim.element_result(static_cast<int32_t>(e)).volume0;
      bool end = false;
      for (int32_t node : el.nodes)
        if (node >= 0 && sim.rigid_body_of_node(node) >= 0) end = true;
      it->end_plate.push_back(end);
    }
  }
  for (const Impl::Group& gr : o.groups) {
    o.first_of_group.push_back(o.tracked.size());
    o.tracked.insert(o.tracked.end(), gr.elements.begin(), gr.elements.end());
  }
  const double lowest = -std::numeric_limits<double>::infinity();
  o.emax.assign(o.tracked.size(), lowest);
  o.wmax.assign(o.tracked.size(), lowest);
  o.temax.assign(o.tracked.size(), 0.0);
  o.twmax.assign(o.tracked.size(), 0.0);
}

NeckOutputs::~NeckOutputs() = default;

NeckOutputs::Impl::Kin NeckOutputs::Impl::kin_now(const Simulation& sim) {
  Kin k;
  k.t = sim.time();
  const Simulation::RigidBodyResult h = sim.rigid_body_result(head), b = sim.rigid_body_result(t1);
  // Angles, unwrapped continuously from the previous cycle.
  const double rh = sagittal_angle(h.R), rt = sagittal_angle(b.R);
  if (prev) {
    k.th_head = prev->th_head + std::remainder(rh - raw_head, 2.0 * M_PI);
    k.th_t1 = prev->th_t1 + std::remainder(rt - raw_t1, 2.0 * M_PI);
  } else {
    k.th_head = rh;
    k.th_t1 = rt;
  }
  raw_head = rh;
  raw_t1 = rt;
  Vec3 p{b.x[0], b.x[1], b.x[2]};
  if (origin >= 0) {
    const auto& x = sim.x();
    p = {x[3 * origin], x[3 * origin + 1], x[3 * origin + 2]};
  }
  for (int i = 0; i < 3; ++i) k.d[i] = h.x[i] - p[i];
  // Each level: the upper body's rotation relative to the lower one, in the lower body's axes,
  // as a rotation vector psi = log(R_lo^T R_up) (x lateral bending, y flexion, z axial; the
  // bodies' axes are the global axes in the reference posture), and the upper body's centre
  // relative to the lower one in the lower body's axes (written minus its value at t = 0).
  k.seg.resize(6 * segments.size());
  for (size_t i = 0; i < segments.size(); ++i) {
    const Simulation::RigidBodyResult lo = sim.rigid_body_result(segments[i].lower);
    const Simulation::RigidBodyResult up = sim.rigid_body_result(segments[i].upper);
    const Mat3 rlo_t = transpose(mat_of(lo.R));
    const joint::Vec3 psi = joint::rotation_log(mul(rlo_t, mat_of(up.R)));
    const Vec3 rel = mat_vec(rlo_t, {up.x[0] - lo.x[0], up.x[1] - lo.x[1], up.x[2] - lo.x[2]});
    for (int c = 0; c < 3; ++c) {
      k.seg[6 * i + c] = psi[c];
      k.seg[6 * i + 3 + c] = rel[c];
    }
  }
  if (occ >= 0) {
    // The joint's current axes Q = R_A exp(w log(R_A^T R_B)) Q0 (include/neckdyn/materials/
    // joint6dof.hpp) and its resultants f (forces), m (moments) in those axes. Loads on the bodies:
    // node 1 (body A) F1 = +Q f, moment about node 1 Q m + (x2 - x1) x Q f; node 2 (body B)
    // F2 = -Q f, moment about node 2 -Q m.
    const Mat3 ra = mat_of(sim.rigid_body_result(occ_a).R), rb = mat_of(sim.rigid_body_result(occ_b).R);
    const joint::Vec3 psi = joint::rotation_log(mul(transpose(ra), rb));
    const Mat3 q = mul(mul(ra, joint::rotation_exp({triad * psi[0], triad * psi[1], triad * psi[2]})), q0);
    const Simulation::JointResult jr = sim.joint_result(occ);
    const Vec3 qf = mat_vec(q, {jr.resultant[0], jr.resultant[1], jr.resultant[2]});
    const Vec3 qm = mat_vec(q, {jr.resultant[3], jr.resultant[4], jr.resultant[5]});
    Vec3 F{}, M{};
    if (head_is_node1) {
      const BeamElement& el = sim.model().beams[occ];
      const auto& x = sim.x();
      const Vec3 x21{x[3 * el.n2] - x[3 * el.n1], x[3 * el.n2 + 1] - x[3 * el.n1 + 1],
                     x[3 * el.n2 + 2] - x[3 * el.n1 + 2]};
      const Vec3 c = cross(x21, qf);
      F = qf;
      M = {qm[0] + c[0], qm[1] + c[1], qm[2] + c[2]};
    } else {
      F = {-qf[0], -qf[1], -qf[2]};
      M = {-qm[0], -qm[1], -qm[2]};
    }
    // Into the skull's current axes (the global axes at t = 0, turned with the head), then the
    // SAE J211 upper-neck signs: J211 axes are x forward, y right, z down, so Fz = -F_z (tension
    // positive), My = -M_y (flexion positive), Fx = F_x.
    const Mat3 rh_t = transpose(mat_of(h.R));
    const Vec3 Fh = mat_vec(rh_t, F), Mh = mat_vec(rh_t, M);
    k.occ = {Fh[0], -Fh[2], -Mh[1]};
  }
  return k;
}

void NeckOutputs::Impl::write_row(const Row& r, const Acc& a) {
  const Kin& k = r.k;
  constexpr double deg = 180.0 / M_PI;
  std::string s = fmt::format("{},{},{},{}", g(r.t * 1000.0), g(k.th_head * deg), g(k.th_t1 * deg),
                              g((k.th_head - k.th_t1) * deg));
  for (int i = 0; i < 3; ++i) s += "," + g((k.d[i] - d0[i]) * 1000.0);
  for (int i = 0; i < 3; ++i) s += "," + g(a.a[i] / kG);
  s += "," + g(a.alpha_y);
  if (occ >= 0) s += fmt::format(",{},{},{}", g(k.occ[0]), g(k.occ[1]), g(k.occ[2]));
  else s += ",,,";
  s += "," + g(a.t1a[0] / kG) + "," + g(a.t1a[2] / kG);
  csv->write(s + "\n");
  if (seg_csv) {
    std::string q = g(r.t * 1000.0);
    for (size_t i = 0; i < segments.size(); ++i) {
      for (int c = 0; c < 3; ++c) q += "," + g(k.seg[6 * i + c] * deg);
      for (int c = 0; c < 3; ++c) q += "," + g((k.seg[6 * i + 3 + c] - seg0[6 * i + 3 + c]) * 1000.0);
    }
    seg_csv->write(q + "\n");
  }
}

// Rows whose time the accelerations have reached: accelerations interpolated linearly between
// the two cycles that bracket the row time.
void NeckOutputs::Impl::take_rows(double tol) {
  bool wrote = false;
  while (!pending.empty() && acc_cur && pending.front().t <= acc_cur->t + tol) {
    const Row& r = pending.front();
    Acc a = *acc_cur;
    if (acc_prev && r.t < acc_cur->t && acc_cur->t > acc_prev->t) {
      const double f = std::clamp((r.t - acc_prev->t) / (acc_cur->t - acc_prev->t), 0.0, 1.0);
      for (int i = 0; i < 3; ++i) a.a[i] = lerp(acc_prev->a[i], acc_cur->a[i], f);
      a.alpha_y = lerp(acc_prev->alpha_y, acc_cur->alpha_y, f);
      for (int i = 0; i < 3; ++i) a.t1a[i] = lerp(acc_prev->t1a[i], acc_cur->t1a[i], f);
    }
    write_row(r, a);
    pending.pop_front();
    wrote = true;
  }
  if (wrote) {
    csv->flush();
    if (seg_csv) seg_csv->flush();
  }
}

void NeckOutputs::write(const Simulation& sim) {
  Impl& o = *impl_;
  const double t = sim.time();
  const int64_t nt = static_cast<int64_t>(o.tracked.size());
  const std::vector<Simulation::ElementPeak>& peaks = sim.element_peaks();
#pragma omp parallel for schedule(static) if (nt >= 4096)  // each element's own slots
  for (int64_t i = 0; i < nt; ++i) {
    const Simulation::ElementPeak& r = peaks[o.tracked[i]];
    if (r.max_principal_strain > o.emax[i]) {
      o.emax[i] = r.max_principal_strain;
      o.temax[i] = t;
    }
    if (r.energy_density > o.wmax[i]) {
      o.wmax[i] = r.energy_density;
      o.twmax[i] = t;
    }
  }
  if (!o.kinematics) return;
  if (o.prev && !(t > o.prev->t)) return;  // no new cycle
  const Impl::Kin cur = o.kin_now(sim);
  if (!o.prev) {
    o.d0 = cur.d;
    o.seg0 = cur.seg;
  }
  // The head's acceleration of the step just taken belongs to the time before it, t^n: the
  // central difference (v^n+1/2 - v^n-1/2) / dt_avg of the rigid body solver.
  if (o.prev) {
    const Simulation::RigidBodyResult h = sim.rigid_body_result(o.head);
    o.acc_prev = o.acc_cur;
    const Simulation::RigidBodyResult b1 = sim.rigid_body_result(o.t1);
    o.acc_cur = Impl::Acc{o.prev->t, {h.a[0], h.a[1], h.a[2]}, h.alpha[1], {b1.a[0], b1.a[1], b1.a[2]}};
  }
  const double tol = 1e-9 * o.dt_out;
  for (;;) {
    const double T = static_cast<double>(o.next_row) * o.dt_out;
    if (T > t + tol) break;
    Impl::Row row{T, cur};
    if (o.prev && T < t) {
      const double f = std::clamp((T - o.prev->t) / (t - o.prev->t), 0.0, 1.0);
      const Impl::Kin& p = *o.prev;
      row.k.th_head = lerp(p.th_head, cur.th_head, f);
      row.k.th_t1 = lerp(p.th_t1, cur.th_t1, f);
      for (int i = 0; i < 3; ++i) {
        row.k.d[i] = lerp(p.d[i], cur.d[i], f);
        row.k.occ[i] = lerp(p.occ[i], cur.occ[i], f);
      }
      for (size_t i = 0; i < cur.seg.size(); ++i) row.k.seg[i] = lerp(p.seg[i], cur.seg[i], f);
    }
    o.pending.push_back(row);
    ++o.next_row;
  }
  o.prev = cur;
  o.take_rows(tol);
}

void NeckOutputs::finish(const Simulation& sim) {
  Impl& o = *impl_;
  if (o.kinematics) {
    // Rows past the last acceleration (the end of the run): the last acceleration is held.
    if (o.acc_cur) o.acc_cur->t = std::numeric_limits<double>::infinity();
    else if (!o.pending.empty()) o.acc_cur = Impl::Acc{std::numeric_limits<double>::infinity(), {}, 0.0, {}};
    o.take_rows(0.0);
    o.csv->flush();
    if (o.seg_csv) o.seg_csv->flush();
  }
  (void)sim;
  if (!o.groups.empty()) o.write_muscles();
}

void NeckOutputs::Impl::write_muscles() const {
  const std::string path = dir + "/muscles.csv";
  {
    CsvFile f(path + ".tmp",
              "muscle,side,volume_m3,max_strain,max_strain_p95,t_max_strain_ms,max_energy_density,t_max_energy_ms");
    std::string block;
    for (size_t gi = 0; gi < groups.size(); ++gi) {
      const Group& gr = groups[gi];
      const size_t off = first_of_group[gi];
      double smax = 0, ts = 0, wm = 0, tw = 0;
      bool any = false;
      std::vector<double> inner;
      for (size_t j = 0; j < gr.elements.size(); ++j) {
        const size_t i = off + j;
        if (!any || emax[i] > smax) {
          smax = emax[i];
          ts = temax[i];
        }
        if (!any || wmax[i] > wm) {
          wm = wmax[i];
          tw = twmax[i];
        }
        any = true;
        if (!gr.end_plate[j]) inner.push_back(emax[i]);
      }
      const std::string p95 = inner.empty() ? std::string() : g(percentile95(inner));
      if (any)
        block += fmt::format("{},{},{},{},{},{},{},{}\n", gr.name, gr.side, g(gr.volume), g(smax), p95,
                             g(ts * 1000.0), g(wm), g(tw * 1000.0));
      else
        block += fmt::format("{},{},0,,,,,\n", gr.name, gr.side);
    }
    f.write(block);
    f.close();
  }
  rename_output(path + ".tmp", path);
}

}  // namespace neckdyn
