// LS-DYNA ASCII time-history files (include/neckdyn/output/lsdyna_ascii.hpp). The formats are
// the fixed-column layouts LS-DYNA writes (as its l2a binout translator prints them: LSTC l2a
// source, format strings only); docs/outputs.md, "LS-DYNA ASCII files", says which fields neckdyn
// fills and where it deviates.
#include "neckdyn/output/lsdyna_ascii.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

#include "neckdyn/model/rigid_groups.hpp"
#include "neckdyn/output/file.hpp"

namespace neckdyn {

namespace {

long long ll(int64_t v) { return static_cast<long long>(v); }

// Rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix, row-major, through its
// unit quaternion (robust near 0 and pi).
void rotation_vector(const double* R, double out[3]) {
  const double tr = R[0] + R[4] + R[8];
  double w, x, y, z;
  if (tr > 0) {
    const double s = 2.0 * std::sqrt(tr + 1.0);
    w = 0.25 * s;
    x = (R[7] - R[5]) / s;
    y = (R[2] - R[6]) / s;
    z = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    const double s = 2.0 * std::sqrt(1.0 + R[0] - R[4] - R[8]);
    w = (R[7] - R[5]) / s;
    x = 0.25 * s;
    y = (R[1] + R[3]) / s;
    z = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    const double s = 2.0 * std::sqrt(1.0 + R[4] - R[0] - R[8]);
    w = (R[2] - R[6]) / s;
    x = (R[1] + R[3]) / s;
    y = 0.25 * s;
    z = (R[5] + R[7]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + R[8] - R[0] - R[4]);
    w = (R[3] - R[1]) / s;
    x = (R[2] + R[6]) / s;
    y = (R[5] + R[7]) / s;
    z = 0.25 * s;
  }
  if (w < 0) w = -w, x = -x, y = -y, z = -z;
  const double sn = std::sqrt(x * x + y * y + z * z);
  const double f = sn > 1e-300 ? 2.0 * std::atan2(sn, w) / sn : 2.0;
  out[0] = f * x;
  out[1] = f * y;
  out[2] = f * z;
}

// out = R^T q: a global vector in the body's current axes (the direction-cosine rows).
void to_local(const double* R, const double* q, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = R[i] * q[0] + R[3 + i] * q[1] + R[6 + i] * q[2];
}

// Opens `file` as DIR/NAME and writes the header. Line 1: a blank and the 72-character title;
// line 2: the code version and the date, in 10-character fields.
void open_with_header(OutputFile& file, const std::string& dir, const char* name, const LsdynaAsciiHeader& h) {
  file.open(dir + "/" + name);
  std::FILE* f = file.stream();
  std::fprintf(f, " %-72.72s\n", h.title.c_str());
  std::fprintf(f, "                         ls-dyna (version %-10.10s)     date %-10.10s\n",
               "nd " NECKDYN_VERSION, h.date.c_str());
  file.commit();
}

class AsciiGlstat final : public RecordForm<GlstatRecord> {
 public:
  AsciiGlstat(const std::string& dir, const LsdynaAsciiHeader& h) { open_with_header(file_, dir, "glstat", h); }
  void write(const GlstatRecord& r) override;

 private:
  OutputFile file_;
  bool have_e0_ = false;
  double e0_ = 0.0;  // total energy at the first state
};

void AsciiGlstat::write(const GlstatRecord& r) {
  const Simulation& sim = r.sim;
  const Energies& e = r.energies;
  std::FILE* f = file_.stream();
  const Model& m = sim.model();
  // The element that limits the step: neckdyn knows the one of the first step only.
  const int32_t es = sim.initial_dt_element();
  const int32_t ed = sim.initial_dt_discrete();
  if (es >= 0)
    std::fprintf(f, "\n\n dt of cycle%8lld is controlled by %-11selement%8lld\n\n", ll(sim.cycle()), "solid",
                 ll(m.solids[es].id));
  else if (ed >= 0)
    std::fprintf(f, "\n\n dt of cycle%8lld is controlled by %-11selement%8lld\n\n", ll(sim.cycle()), "discrete",
                 ll(m.discretes[ed].id));
  else
    std::fprintf(f, "\n\n dt of cycle%8lld is controlled by load curve\n\n", ll(sim.cycle()));
  if (!have_e0_) {
    e0_ = e.total;
    have_e0_ = true;
  }
  // LS-DYNA's "total energy / initial energy" is total / (initial + external work).
  const double den = e0_ + e.external_work;
  const double ratio = den != 0.0 ? e.total / den : 1.0;
  // Global velocity: total momentum / total mass (rigid bodies by their own mass and centre
  // velocity, the other nodes by their lumped mass).
  const auto& v = sim.v();
  const auto& mass = sim.mass();
  double p[3] = {0, 0, 0}, mt = 0;
  for (size_t n = 0; n < mass.size(); ++n) {
    if (sim.rigid_body_of_node(static_cast<int32_t>(n)) >= 0) continue;
    for (int k = 0; k < 3; ++k) p[k] += mass[n] * v[3 * n + k];
    mt += mass[n];
  }
  for (int b = 0; b < sim.rigid_body_count(); ++b) {
    const Simulation::RigidBodyResult rb = sim.rigid_body_result(b);
    for (int k = 0; k < 3; ++k) p[k] += rb.mass * rb.v[k];
    mt += rb.mass;
  }
  for (double& c : p) c = mt > 0 ? c / mt : 0.0;
  std::fprintf(f, " time...........................%14.5E\n", r.t);
  std::fprintf(f, " time step......................%14.5E\n", sim.dt());
  std::fprintf(f, " kinetic energy.................%14.5E\n", e.kinetic);
  std::fprintf(f, " internal energy................%14.5E\n", e.internal);
  std::fprintf(f, " hourglass energy ..............%14.5E\n", e.hourglass);
  std::fprintf(f, " system damping energy..........%14.5E\n", e.damping);
  std::fprintf(f, " sliding interface energy.......%14.5E\n", e.sliding);
  std::fprintf(f, " external work..................%14.5E\n", e.external_work);
  std::fprintf(f, " total energy...................%14.5E\n", e.total);
  std::fprintf(f, " total energy / initial energy..%14.5E\n", ratio);
  std::fprintf(f, " global x velocity..............%14.5E\n", p[0]);
  std::fprintf(f, " global y velocity..............%14.5E\n", p[1]);
  std::fprintf(f, " global z velocity..............%14.5E\n", p[2]);
  std::fprintf(f, " time per zone cycle.(nanosec)..%14d\n", 0);
  if (m.timestep.dt2ms < 0) {
    const double phys = sim.total_mass();
    std::fprintf(f, "\n\n added mass.....................%14.5E\n", sim.added_mass());
    std::fprintf(f, " percentage increase............%14.5E\n", phys > 0 ? 100.0 * sim.added_mass() / phys : 0.0);
  }
  file_.commit();
}

// Rigid parts carry the velocity of the body they move with (RigidGroups, the bodies' order).
class AsciiMatsum final : public RecordForm<MatsumRecord> {
 public:
  AsciiMatsum(const std::string& dir, const Simulation& sim, const LsdynaAsciiHeader& h) : groups_(sim.model()) {
    open_with_header(file_, dir, "matsum", h);
  }
  void write(const MatsumRecord& r) override;

 private:
  OutputFile file_;
  RigidGroups groups_;
};

void AsciiMatsum::write(const MatsumRecord& r) {
  const Simulation& sim = r.sim;
  std::FILE* f = file_.stream();
  const Model& m = sim.model();
  const auto& parts = r.parts;
  std::vector<Simulation::RigidBodyResult> rb(static_cast<size_t>(sim.rigid_body_count()));
  for (int b = 0; b < sim.rigid_body_count(); ++b) rb[b] = sim.rigid_body_result(b);
  std::fprintf(f, "\n\n time =%13.4E\n", r.t);
  for (size_t p = 0; p < parts.size(); ++p) {
    const int64_t id = m.parts[p].id;
    if (id < 100000)
      std::fprintf(f, " mat.#=%5lld   ", ll(id));
    else
      std::fprintf(f, " mat.#=%8lld", ll(id));
    std::fprintf(f, "          inten=%13.4E     kinen=%13.4E\n", parts[p].internal, parts[p].kinetic);
    double mom[3] = {0, 0, 0}, rbv[3] = {0, 0, 0};
    const int body = groups_.body_of_part(static_cast<int32_t>(p));
    if (body >= 0)
      for (int k = 0; k < 3; ++k) {
        rbv[k] = rb[body].v[k];
        mom[k] = parts[p].mass * rbv[k];
      }
    std::fprintf(f, " x-mom=%13.4E     y-mom=%13.4E     z-mom=%13.4E\n", mom[0], mom[1], mom[2]);
    std::fprintf(f, " x-rbv=%13.4E     y-rbv=%13.4E     z-rbv=%13.4E\n", rbv[0], rbv[1], rbv[2]);
    std::fprintf(f, "                         hgeng=%13.4E     +mass=%13.4E\n", parts[p].hourglass,
                 parts[p].mass);
  }
  file_.commit();
}

class AsciiNodout final : public RecordForm<NodoutRecord> {
 public:
  AsciiNodout(const std::string& dir, const LsdynaAsciiHeader& h) { open_with_header(file_, dir, "nodout", h); }
  void write(const NodoutRecord& r) override;

 private:
  OutputFile file_;
};

void AsciiNodout::write(const NodoutRecord& r) {
  const Simulation& sim = r.sim;
  std::FILE* f = file_.stream();
  const Model& m = sim.model();
  const auto& x = sim.x();
  const auto& v = sim.v();
  const auto& a = sim.a();
  std::fprintf(f, "\n\n\n n o d a l   p r i n t   o u t   f o r   t i m e  ");
  std::fprintf(f, "s t e p%8lld                              ( at time%12.5E )\n", ll(sim.cycle()), r.t);
  std::fprintf(f,
               "\n nodal point  x-disp     y-disp      z-disp      x-vel       y-vel       z-vel      "
               "x-accl      y-accl      z-accl      x-coor      y-coor      z-coor\n");
  for (int32_t n : m.outputs.history_nodes) {
    const auto& X = m.node_x[n];
    std::fprintf(f, "%9lld%13.4E%12.4E%12.4E", ll(m.node_ids[n]), x[3 * n] - X[0], x[3 * n + 1] - X[1],
                 x[3 * n + 2] - X[2]);
    std::fprintf(f, "%12.4E%12.4E%12.4E", v[3 * n], v[3 * n + 1], v[3 * n + 2]);
    std::fprintf(f, "%12.4E%12.4E%12.4E", a[3 * n], a[3 * n + 1], a[3 * n + 2]);
    std::fprintf(f, "%12.4E%12.4E%12.4E\n", x[3 * n], x[3 * n + 1], x[3 * n + 2]);
  }
  file_.commit();
}

class AsciiRbdout final : public RecordForm<RbdoutRecord> {
 public:
  AsciiRbdout(const std::string& dir, const LsdynaAsciiHeader& h) { open_with_header(file_, dir, "rbdout", h); }
  void write(const RbdoutRecord& r) override;

 private:
  OutputFile file_;
  std::vector<double> x0_;  // centres at the first state (3 per body)
  bool have_x0_ = false;
};

void AsciiRbdout::write(const RbdoutRecord& rec) {
  const Simulation& sim = rec.sim;
  std::FILE* f = file_.stream();
  const Model& m = sim.model();
  const std::vector<Simulation::RigidBodyResult>& rb = rec.bodies;
  const int nb = static_cast<int>(rb.size());
  const int first_nodal = nb - static_cast<int>(m.nodal_rigid_bodies.size());
  if (!have_x0_) {
    x0_.resize(3 * static_cast<size_t>(nb));
    for (int b = 0; b < nb; ++b)
      for (int k = 0; k < 3; ++k) x0_[3 * b + k] = rb[b].x[k];
    have_x0_ = true;
  }
  std::fprintf(f, "1\n\n  r i g i d   b o d y   m o t i o n   a t  cycle=%8lld    time=%15.6E\n", ll(sim.cycle()),
               rec.t);
  for (int b = 0; b < nb; ++b) {
    const Simulation::RigidBodyResult& r = rb[b];
    if (b < first_nodal)
      std::fprintf(f, "\n rigid body%8lld\n", ll(r.id));
    else
      std::fprintf(f, "\n nodal rigid body%8lld\n", ll(r.id));
    double d[3], rot[3];
    for (int k = 0; k < 3; ++k) d[k] = r.x[k] - x0_[3 * b + k];
    rotation_vector(r.R, rot);
    std::fprintf(f, "   global             x           y           z          x-rot       y-rot       z-rot\n");
    std::fprintf(f, "   coordinates:  %12.4E%12.4E%12.4E\n", r.x[0], r.x[1], r.x[2]);
    std::fprintf(f, " displacements:  %12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n", d[0], d[1], d[2], rot[0], rot[1],
                 rot[2]);
    std::fprintf(f, "    velocities:  %12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n", r.v[0], r.v[1], r.v[2], r.w[0],
                 r.w[1], r.w[2]);
    std::fprintf(f, " accelerations:  %12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n", r.a[0], r.a[1], r.a[2],
                 r.alpha[0], r.alpha[1], r.alpha[2]);
    // Direction cosines: row i = body axis i (global axis i at t = 0, turned with the body) in
    // global components, i.e. column i of R.
    std::fprintf(f, "\nprincipal or user defined local coordinate direction vectors\n");
    std::fprintf(f, "                     a           b           c\n");
    std::fprintf(f, "     row 1%15.4E%15.4E%15.4E\n", r.R[0], r.R[3], r.R[6]);
    std::fprintf(f, "     row 2%15.4E%15.4E%15.4E\n", r.R[1], r.R[4], r.R[7]);
    std::fprintf(f, "     row 3%15.4E%15.4E%15.4E\n\n", r.R[2], r.R[5], r.R[8]);
    double ld[3], lr[3], lv[3], lw[3], la[3], lal[3];
    to_local(r.R, d, ld);
    to_local(r.R, rot, lr);
    to_local(r.R, r.v, lv);
    to_local(r.R, r.w, lw);
    to_local(r.R, r.a, la);
    to_local(r.R, r.alpha, lal);
    std::fprintf(f, " output in principal or user defined local coordinate directions\n");
    std::fprintf(f, "                      a           b           c          a-rot       b-rot       c-rot\n");
    std::fprintf(f, " displacements:  %12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n", ld[0], ld[1], ld[2], lr[0], lr[1],
                 lr[2]);
    std::fprintf(f, "    velocities:  %12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n", lv[0], lv[1], lv[2], lw[0], lw[1],
                 lw[2]);
    std::fprintf(f, " accelerations:  %12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n", la[0], la[1], la[2], lal[0],
                 lal[1], lal[2]);
  }
  file_.commit();
}

class AsciiDeforc final : public RecordForm<DeforcRecord> {
 public:
  AsciiDeforc(const std::string& dir, const LsdynaAsciiHeader& h) { open_with_header(file_, dir, "deforc", h); }
  void write(const DeforcRecord& r) override;

 private:
  OutputFile file_;
  std::vector<double> l0_;  // lengths at the first state
  bool have_l0_ = false;
};

void AsciiDeforc::write(const DeforcRecord& rec) {
  const Simulation& sim = rec.sim;
  std::FILE* f = file_.stream();
  const Model& m = sim.model();
  const auto& x = sim.x();
  const std::vector<Simulation::DiscreteResult>& res = rec.results;
  if (!have_l0_) {
    l0_.resize(res.size());
    for (size_t i = 0; i < res.size(); ++i) l0_[i] = res[i].length;
    have_l0_ = true;
  }
  std::fprintf(f, "\n time.........................%14.5E\n", rec.t);
  for (size_t i = 0; i < rec.elements.size(); ++i) {
    const DiscreteElement& el = m.discretes[rec.elements[i]];
    // Components: the axial force times the unit vector from node 1 to node 2 (tension > 0:
    // the force on node 1, pulling it towards node 2).
    double u[3], len = 0;
    for (int k = 0; k < 3; ++k) {
      u[k] = x[3 * el.n2 + k] - x[3 * el.n1 + k];
      len += u[k] * u[k];
    }
    len = std::sqrt(len);
    for (double& c : u) c = len > 0 ? c / len : 0.0;
    const double F = res[i].force;
    std::fprintf(f, " spring/damper number.........%10lld\n", ll(el.id));
    std::fprintf(f, " x-force......................%14.5E\n", F * u[0]);
    std::fprintf(f, " y-force......................%14.5E\n", F * u[1]);
    std::fprintf(f, " z-force......................%14.5E\n", F * u[2]);
    std::fprintf(f, " resultant force..............%14.5E\n", F);
    std::fprintf(f, " change in length.............%14.5E\n", res[i].length - l0_[i]);
  }
  file_.commit();
}

}  // namespace

LsdynaAsciiHeader lsdyna_ascii_header(const Simulation& sim) {
  const std::time_t now = std::time(nullptr);
  char buf[16] = "";
  std::tm tm{};
  if (localtime_r(&now, &tm)) std::strftime(buf, sizeof buf, "%m/%d/%Y", &tm);
  return {sim.model().title, buf};
}

std::unique_ptr<RecordForm<GlstatRecord>> lsdyna_glstat(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header) {
  if (!sim.model().outputs.glstat.given) return nullptr;
  return std::make_unique<AsciiGlstat>(dir, header);
}

std::unique_ptr<RecordForm<MatsumRecord>> lsdyna_matsum(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header) {
  if (!sim.model().outputs.matsum.given) return nullptr;
  return std::make_unique<AsciiMatsum>(dir, sim, header);
}

std::unique_ptr<RecordForm<NodoutRecord>> lsdyna_nodout(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header) {
  const OutputRequests& req = sim.model().outputs;
  if (!req.nodout.given || req.history_nodes.empty()) return nullptr;
  return std::make_unique<AsciiNodout>(dir, header);
}

std::unique_ptr<RecordForm<RbdoutRecord>> lsdyna_rbdout(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header) {
  if (!sim.model().outputs.rbdout.given || sim.rigid_body_count() == 0) return nullptr;
  return std::make_unique<AsciiRbdout>(dir, header);
}

std::unique_ptr<RecordForm<DeforcRecord>> lsdyna_deforc(const std::string& dir, const Simulation& sim,
                                                        const LsdynaAsciiHeader& header,
                                                        const std::vector<int32_t>& deforc_elements) {
  if (!sim.model().outputs.deforc.given || deforc_elements.empty()) return nullptr;
  return std::make_unique<AsciiDeforc>(dir, header);
}

}  // namespace neckdyn
