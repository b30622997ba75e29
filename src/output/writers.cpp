#include "neckdyn/output/writers.hpp"

#include "neckdyn/contact/contact_set.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "neckdyn/output/lsdyna_ascii.hpp"
#include "neckdyn/output/neck_outputs.hpp"

namespace neckdyn {

namespace fs = std::filesystem;

CsvFile::CsvFile(const std::string& path, const std::string& header) : f_(path) {
  write(header + "\n");
  flush();
}

void CsvFile::write(const std::string& text) { f_.write(text); }
void CsvFile::flush() { f_.commit(); }
void CsvFile::close() { f_.close(); }

bool OutputClock::due(double t) {
  if (dt_ <= 0.0) return false;
  // A relative tolerance so that t = k*dt reached by summed steps counts as reached.
  if (t + 1e-9 * dt_ < next_) return false;
  next_ = (std::floor(t / dt_ + 1e-9) + 1.0) * dt_;
  return true;
}

void make_output_folder(const std::string& dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw OutputError(fmt::format("cannot use {} as a folder: it exists and is not a folder", dir));
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("cannot create the folder {}: {}", dir, ec.message()));
}

namespace {

// Numbers in the CSV files and VTU states: 9 significant digits.
std::string g(double v) { return fmt::format("{:.9g}", v); }

// ---- the CSV forms of the databases ----------------------------------------------------------

// With contact, glstat.csv has the sliding energy and its friction part as two more columns.
class CsvGlstat final : public RecordForm<GlstatRecord> {
 public:
  CsvGlstat(const std::string& dir, bool contact)
      : contact_(contact),
        f_(dir + "/glstat.csv", std::string("time,kinetic,internal,hourglass,damping,external_work,total,energy_error,"
                                            "added_mass,dt") +
                                    (contact ? ",sliding,friction" : "")) {}
  void write(const GlstatRecord& r) override {
    const Energies& e = r.energies;
    std::string row = fmt::format("{},{},{},{},{},{},{},{},{},{}", g(r.t), g(e.kinetic), g(e.internal),
                                  g(e.hourglass), g(e.damping), g(e.external_work), g(e.total), g(e.energy_error),
                                  g(r.sim.added_mass()), g(r.sim.dt()));
    if (contact_) row += fmt::format(",{},{}", g(e.sliding), g(e.friction));
    f_.write(row + "\n");
    f_.flush();
  }

 private:
  bool contact_;
  CsvFile f_;
};

// The energy error at the glstat times, for the run's maximum (max_abs). The error is a ratio to
// the current energy scale, which is meaningless while the energies are still tiny (an impulsive
// start gives an O(1) ratio of O(dt) energies): only the times when the scale is at least 1 % of
// the largest scale of the run count.
class EnergyErrorLog final : public RecordForm<GlstatRecord> {
 public:
  void write(const GlstatRecord& r) override { add(r.energies); }
  void add(const Energies& e) {
    const double scale = std::max({std::fabs(e.kinetic) + std::fabs(e.internal) + std::fabs(e.hourglass),
                                   std::fabs(e.external_work)});
    history_.emplace_back(scale, e.energy_error);
  }
  double max_abs() const {
    double top = 0.0, worst = 0.0;
    for (const auto& [sc, err] : history_) top = std::max(top, sc);
    for (const auto& [sc, err] : history_)
      if (sc >= 0.01 * top) worst = std::max(worst, std::fabs(err));
    return worst;
  }

 private:
  std::vector<std::pair<double, double>> history_;  // (energy scale, error)
};

class CsvMatsum final : public RecordForm<MatsumRecord> {
 public:
  explicit CsvMatsum(const std::string& dir) : f_(dir + "/matsum.csv", "time,part,internal,kinetic,hourglass,mass") {}
  void write(const MatsumRecord& r) override {
    const Model& m = r.sim.model();
    std::string block;
    for (size_t p = 0; p < r.parts.size(); ++p)
      block += fmt::format("{},{},{},{},{},{}\n", g(r.t), m.parts[p].id, g(r.parts[p].internal),
                           g(r.parts[p].kinetic), g(r.parts[p].hourglass), g(r.parts[p].mass));
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

class CsvNodout final : public RecordForm<NodoutRecord> {
 public:
  explicit CsvNodout(const std::string& dir) : f_(dir + "/nodout.csv", "time,node,x,y,z,dx,dy,dz,vx,vy,vz,ax,ay,az") {}
  void write(const NodoutRecord& r) override {
    const Model& m = r.sim.model();
    const auto& x = r.sim.x();
    const auto& v = r.sim.v();
    const auto& a = r.sim.a();
    std::string block;
    for (int32_t n : m.outputs.history_nodes) {
      const auto& X = m.node_x[n];
      block += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g(r.t), m.node_ids[n], g(x[3 * n]),
                           g(x[3 * n + 1]), g(x[3 * n + 2]), g(x[3 * n] - X[0]), g(x[3 * n + 1] - X[1]),
                           g(x[3 * n + 2] - X[2]), g(v[3 * n]), g(v[3 * n + 1]), g(v[3 * n + 2]), g(a[3 * n]),
                           g(a[3 * n + 1]), g(a[3 * n + 2]));
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

class CsvElout final : public RecordForm<EloutRecord> {
 public:
  explicit CsvElout(const std::string& dir)
      : f_(dir + "/elout.csv", "time,element,sxx,syy,szz,sxy,syz,szx,max_principal_strain,energy_density") {}
  void write(const EloutRecord& rec) override {
    const Model& m = rec.sim.model();
    std::string block;
    for (size_t i = 0; i < rec.elements.size(); ++i) {
      const Simulation::ElementResult& r = rec.elements[i];
      block += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", g(rec.t), m.solids[m.outputs.history_solids[i]].id,
                           g(r.stress[0]), g(r.stress[1]), g(r.stress[2]), g(r.stress[3]), g(r.stress[4]),
                           g(r.stress[5]), g(r.max_principal_strain), g(r.energy_density));
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

class CsvRbdout final : public RecordForm<RbdoutRecord> {
 public:
  explicit CsvRbdout(const std::string& dir)
      : f_(dir + "/rbdout.csv",
           "time,part,x,y,z,vx,vy,vz,ax,ay,az,wx,wy,wz,alphax,alphay,alphaz,r11,r12,r13,r21,r22,r23,r31,r32,r33") {}
  void write(const RbdoutRecord& rec) override {
    std::string block;
    for (const Simulation::RigidBodyResult& r : rec.bodies) {
      block += fmt::format("{},{}", g(rec.t), r.id);
      for (const double* q : {r.x, r.v, r.a, r.w, r.alpha}) block += fmt::format(",{},{},{}", g(q[0]), g(q[1]), g(q[2]));
      for (double c : r.R) block += "," + g(c);
      block += "\n";
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

class CsvDeforc final : public RecordForm<DeforcRecord> {
 public:
  explicit CsvDeforc(const std::string& dir)
      : f_(dir + "/deforc.csv", "time,element,length,velocity,force,activation") {}
  void write(const DeforcRecord& rec) override {
    const Model& m = rec.sim.model();
    std::string block;
    for (size_t i = 0; i < rec.elements.size(); ++i) {
      const Simulation::DiscreteResult& r = rec.results[i];
      block += fmt::format("{},{},{},{},{},{}\n", g(rec.t), m.discretes[rec.elements[i]].id, g(r.length),
                           g(r.velocity), g(r.force), g(r.activation));
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

// 6-DOF joints (*ELEMENT_BEAM ELFORM 6): displacements and rotations in the joint's current
// local axes r, s, t, and the resultant forces and moments.
class CsvJntforc final : public RecordForm<JntforcRecord> {
 public:
  explicit CsvJntforc(const std::string& dir)
      : f_(dir + "/jntforc.csv", "time,element,dr,ds,dt,rr,rs,rt,fr,fs,ft,mr,ms,mt,energy") {}
  void write(const JntforcRecord& rec) override {
    const Model& m = rec.sim.model();
    std::string block;
    for (size_t e = 0; e < rec.joints.size(); ++e) {
      const Simulation::JointResult& r = rec.joints[e];
      block += fmt::format("{},{}", g(rec.t), m.beams[e].id);
      for (double d : r.dof) block += "," + g(d);
      for (double f : r.resultant) block += "," + g(f);
      block += "," + g(r.energy) + "\n";
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

// The contact interfaces' results (rcforc: resultant forces; sleout: sliding energies), one row
// per interface, numbered by the card's id or else by its position.
struct ContactRecord {
  const Simulation& sim;
  double t;
  std::vector<ContactSet::Result> interfaces;
};

int64_t interface_id(const Model& m, size_t i) { return m.contacts[i].id != 0 ? m.contacts[i].id : static_cast<int64_t>(i) + 1; }

class CsvRcforc final : public RecordForm<ContactRecord> {
 public:
  explicit CsvRcforc(const std::string& dir)
      : f_(dir + "/rcforc.csv", "time,interface,slave_fx,slave_fy,slave_fz,master_fx,master_fy,master_fz,contacts") {}
  void write(const ContactRecord& r) override {
    std::string block;
    for (size_t i = 0; i < r.interfaces.size(); ++i) {
      const ContactSet::Result& c = r.interfaces[i];
      block += fmt::format("{},{},{},{},{},{},{},{},{}\n", g(r.t), interface_id(r.sim.model(), i), g(c.slave_force[0]),
                           g(c.slave_force[1]), g(c.slave_force[2]), g(c.master_force[0]), g(c.master_force[1]),
                           g(c.master_force[2]), c.contacts);
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

class CsvSleout final : public RecordForm<ContactRecord> {
 public:
  explicit CsvSleout(const std::string& dir) : f_(dir + "/sleout.csv", "time,interface,slave,master,friction,total") {}
  void write(const ContactRecord& r) override {
    std::string block;
    for (size_t i = 0; i < r.interfaces.size(); ++i) {
      const ContactSet::Result& c = r.interfaces[i];
      block += fmt::format("{},{},{},{},{},{}\n", g(r.t), interface_id(r.sim.model(), i), g(c.slave_energy),
                           g(c.master_energy), g(c.friction_energy), g(c.slave_energy + c.master_energy));
    }
    f_.write(block);
    f_.flush();
  }

 private:
  CsvFile f_;
};

ContactRecord contact_record(const Simulation& sim) {
  ContactRecord r{sim, sim.time(), {}};
  for (int i = 0; i < sim.contacts()->size(); ++i) r.interfaces.push_back(sim.contacts()->result(i));
  return r;
}

// ---- the records ------------------------------------------------------------------------------

GlstatRecord glstat_record(const Simulation& sim) { return {sim, sim.time(), sim.energies()}; }
MatsumRecord matsum_record(const Simulation& sim) { return {sim, sim.time(), sim.part_results()}; }
NodoutRecord nodout_record(const Simulation& sim) { return {sim, sim.time()}; }

EloutRecord elout_record(const Simulation& sim) {
  EloutRecord r{sim, sim.time(), {}};
  for (int32_t s : sim.model().outputs.history_solids) r.elements.push_back(sim.element_result(s));
  return r;
}

RbdoutRecord rbdout_record(const Simulation& sim) {
  RbdoutRecord r{sim, sim.time(), {}};
  for (int b = 0; b < sim.rigid_body_count(); ++b) r.bodies.push_back(sim.rigid_body_result(b));
  return r;
}

JntforcRecord jntforc_record(const Simulation& sim) {
  JntforcRecord r{sim, sim.time(), {}};
  for (size_t e = 0; e < sim.model().beams.size(); ++e) r.joints.push_back(sim.joint_result(static_cast<int32_t>(e)));
  return r;
}

// ---- the writers besides the databases --------------------------------------------------------

// Per-element maxima of the strain and energy density, tracked every cycle so that a short peak
// is not missed between outputs (each element's own slots: the same on any number of threads);
// elements.csv at the end.
class ElementMaxima final : public OutputWriter {
 public:
  ElementMaxima(const std::string& dir, size_t solids)
      : dir_(dir), max_strain_(solids, 0.0), t_max_strain_(solids, 0.0), max_energy_(solids, 0.0),
        t_max_energy_(solids, 0.0) {}
  bool due(double) override { return true; }
  void write(const Simulation& sim) override {
    const double t = sim.time();
    const int64_t ns = static_cast<int64_t>(max_strain_.size());
    const std::vector<Simulation::ElementPeak>& peaks = sim.element_peaks();
#pragma omp parallel for schedule(static) if (ns >= 4096)
    for (int64_t i = 0; i < ns; ++i) {
      const Simulation::ElementPeak& r = peaks[i];
      if (r.max_principal_strain > max_strain_[i]) {
        max_strain_[i] = r.max_principal_strain;
        t_max_strain_[i] = t;
      }
      if (r.energy_density > max_energy_[i]) {
        max_energy_[i] = r.energy_density;
        t_max_energy_[i] = t;
      }
    }
  }
  void finish(const Simulation& sim) override {
    const Model& m = sim.model();
    CsvFile el(dir_ + "/elements.csv",
               "element,part,max_principal_strain,t_max_strain,max_energy_density,t_max_energy,volume");
    std::string block;
    for (size_t i = 0; i < m.solids.size(); ++i) {
      const auto r = sim.element_result(static_cast<int32_t>(i));
      block += fmt::format("{},{},{},{},{},{},{}\n", m.solids[i].id, m.parts[m.solids[i].part].id,
                           g(max_strain_[i]), g(t_max_strain_[i]), g(max_energy_[i]), g(t_max_energy_[i]),
                           g(r.volume0));
    }
    el.write(block);
    el.close();
  }

 private:
  std::string dir_;
  std::vector<double> max_strain_, t_max_strain_, max_energy_, t_max_energy_;
};

// The mesh states at the *DATABASE_BINARY_D3PLOT interval: a VTU file each (vtu/, listed in
// results.pvd) and the d3plot family; the last state at the end unless it was just written.
class MeshStates final : public OutputWriter {
 public:
  MeshStates(const std::string& dir, OutputClock clock) : dir_(dir), clock_(clock) {}
  bool enabled() const { return clock_.enabled(); }
  void set_d3plot(std::unique_ptr<D3plotWriter> d3plot) { d3plot_ = std::move(d3plot); }
  double d3plot_seconds() const { return d3plot_ ? d3plot_->seconds() : 0.0; }
  bool due(double t) override { return clock_.due(t); }
  void write(const Simulation& sim) override {
    const std::string name = fmt::format("vtu/state_{:04d}.vtu", states_.size());
    write_vtu(dir_ + "/" + name, sim);
    if (d3plot_) d3plot_->write_state(sim);
    states_.emplace_back(sim.time(), name);
    last_time_ = sim.time();
    write_pvd();
  }
  void finish(const Simulation& sim) override {
    if (last_time_ != sim.time()) write(sim);
  }

 private:
  void write_pvd() const {
    std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& [t, file] : states_)
      text += fmt::format("  <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, file);
    text += "</Collection>\n</VTKFile>\n";
    write_file_atomically(dir_ + "/results.pvd", text);  // never a half-written collection
  }

  std::string dir_;
  OutputClock clock_;
  std::unique_ptr<D3plotWriter> d3plot_;
  std::vector<std::pair<double, std::string>> states_;  // (time, file) for results.pvd
  double last_time_ = -1.0;
};

template <class Record>
Database<Record>* add_database(std::vector<std::unique_ptr<OutputWriter>>& list, double dt,
                               Record (*former)(const Simulation&)) {
  auto db = std::make_unique<Database<Record>>(OutputClock(dt), former);
  Database<Record>* p = db.get();
  list.push_back(std::move(db));
  return p;
}

}  // namespace

struct RunOutputs::Impl {
  ElementMaxima* maxima = nullptr;
  MeshStates* states = nullptr;
  NeckOutputs* neck = nullptr;  // kinematics.csv, muscles.csv ($NECKDYN directives), or null
  EnergyErrorLog* energy_log = nullptr;
  std::vector<std::unique_ptr<OutputWriter>> writers;  // in the order they write
  std::vector<int32_t> deforc_elements;  // Model::discretes indices written to deforc
};

// The writers in their order: the element maxima, the databases (glstat, matsum, nodout, elout,
// rbdout, deforc, jntforc), the mesh states, the neck outputs. The files are made in the order
// d3plot, the CSV files, the neck outputs, the LS-DYNA ASCII files.
RunOutputs::RunOutputs(const std::string& dir, const Simulation& sim, const D3plotOptions& d3plot)
    : impl_(std::make_unique<Impl>()) {
  Impl& o = *impl_;
  const Model& m = sim.model();
  const OutputRequests& req = m.outputs;
  // glstat and matsum are always written: every 1/100 of the run unless the deck says.
  const double dflt = m.termination.endtim > 0 ? m.termination.endtim / 100.0 : 0.0;
  auto dt_of = [&](const DatabaseRequest& r) { return r.given ? r.dt : dflt; };
  auto states = std::make_unique<MeshStates>(
      dir, OutputClock(req.d3plot.given ? req.d3plot.dt : (m.termination.endtim > 0 ? m.termination.endtim / 20.0 : 0.0)));
  make_output_folder(dir);
  make_output_folder(dir + "/vtu");
  if (d3plot.enabled && states->enabled()) states->set_d3plot(std::make_unique<D3plotWriter>(dir, sim, d3plot));

  auto maxima = std::make_unique<ElementMaxima>(dir, m.solids.size());
  o.maxima = maxima.get();
  o.writers.push_back(std::move(maxima));
  auto* glstat = add_database(o.writers, dt_of(req.glstat), glstat_record);
  auto log = std::make_unique<EnergyErrorLog>();
  o.energy_log = log.get();
  glstat->add(std::move(log));
  glstat->add(std::make_unique<CsvGlstat>(dir, sim.contacts() != nullptr));
  if (sim.contacts()) {  // *DATABASE_RCFORC, *DATABASE_SLEOUT: only when asked
    if (req.rcforc.given) add_database(o.writers, req.rcforc.dt, contact_record)->add(std::make_unique<CsvRcforc>(dir));
    if (req.sleout.given) add_database(o.writers, req.sleout.dt, contact_record)->add(std::make_unique<CsvSleout>(dir));
  }
  auto* matsum = add_database(o.writers, dt_of(req.matsum), matsum_record);
  matsum->add(std::make_unique<CsvMatsum>(dir));
  Database<NodoutRecord>* nodout = nullptr;
  if (!req.history_nodes.empty()) {
    nodout = add_database(o.writers, dt_of(req.nodout), nodout_record);
    nodout->add(std::make_unique<CsvNodout>(dir));
  }
  if (!req.history_solids.empty()) add_database(o.writers, dt_of(req.elout), elout_record)->add(std::make_unique<CsvElout>(dir));
  Database<RbdoutRecord>* rbdout = nullptr;
  if (sim.rigid_body_count() > 0) {
    rbdout = add_database(o.writers, dt_of(req.rbdout), rbdout_record);
    rbdout->add(std::make_unique<CsvRbdout>(dir));
  }
  Database<DeforcRecord>* deforc = nullptr;
  if (!m.discretes.empty()) {
    // *DATABASE_HISTORY_DISCRETE selects elements; without it every discrete element is written.
    if (!req.history_discretes.empty()) {
      o.deforc_elements = req.history_discretes;
    } else {
      o.deforc_elements.resize(m.discretes.size());
      for (size_t i = 0; i < m.discretes.size(); ++i) o.deforc_elements[i] = static_cast<int32_t>(i);
    }
    const std::vector<int32_t>& elements = o.deforc_elements;
    auto db = std::make_unique<Database<DeforcRecord>>(OutputClock(dt_of(req.deforc)), [&elements](const Simulation& s) {
      DeforcRecord r{s, s.time(), elements, {}};
      for (int32_t e : elements) r.results.push_back(s.discrete_result(e));
      return r;
    });
    deforc = db.get();
    o.writers.push_back(std::move(db));
    deforc->add(std::make_unique<CsvDeforc>(dir));
  }
  // The joints at the *DATABASE_DEFORC interval.
  if (!m.beams.empty()) add_database(o.writers, dt_of(req.deforc), jntforc_record)->add(std::make_unique<CsvJntforc>(dir));
  o.states = states.get();
  o.writers.push_back(std::move(states));
  if (m.neck.has_kinematics() || !m.neck.muscles.empty()) {
    auto neck = std::make_unique<NeckOutputs>(dir, sim);
    o.neck = neck.get();
    o.writers.push_back(std::move(neck));
  }

  const LsdynaAsciiHeader header = lsdyna_ascii_header(sim);
  glstat->add(lsdyna_glstat(dir, sim, header));
  matsum->add(lsdyna_matsum(dir, sim, header));
  if (nodout) nodout->add(lsdyna_nodout(dir, sim, header));
  if (rbdout) rbdout->add(lsdyna_rbdout(dir, sim, header));
  if (deforc) deforc->add(lsdyna_deforc(dir, sim, header, o.deforc_elements));
  if (sim.contacts())  // initial penetrations found at t = 0 (LS-DYNA lists them in its messag file)
    for (const std::string& note : sim.contacts()->notes()) std::fprintf(stderr, "contact: %s\n", note.c_str());
}

RunOutputs::~RunOutputs() = default;

double RunOutputs::d3plot_seconds() const { return impl_->states->d3plot_seconds(); }

double RunOutputs::max_abs_energy_error() const { return impl_->energy_log->max_abs(); }

void RunOutputs::sample(const Simulation& sim) {
  const double t = sim.time();
  for (const auto& w : impl_->writers)
    if (w->due(t)) w->write(sim);
}

// The small tables first, the last mesh state (the largest file) at the end: on a full disk a
// failure there must not lose the others.
void RunOutputs::finish(const Simulation& sim) {
  Impl& o = *impl_;
  if (o.neck) o.neck->finish(sim);
  o.energy_log->add(sim.energies());  // the final energies, if the last cycle was not on an output time
  o.maxima->finish(sim);
  o.states->finish(sim);
}

void write_vtu(const std::string& path, const Simulation& sim) {
  const Model& m = sim.model();
  const size_t nn = m.node_x.size();
  const size_t ns = m.solids.size();
  const size_t nd = m.discretes.size();  // discrete elements (springs, dampers, Hill muscles): lines
  const size_t ne = ns + nd;
  std::string s;
  s.reserve(256 * (nn + ne));
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  s += fmt::format("<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", nn, ne);
  const auto& x = sim.x();
  const auto& v = sim.v();
  s += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < nn; ++i) s += fmt::format("{} {} {}\n", g(x[3 * i]), g(x[3 * i + 1]), g(x[3 * i + 2]));
  s += "</DataArray>\n</Points>\n<PointData Vectors=\"displacement\">\n";
  s += "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < nn; ++i)
    s += fmt::format("{} {} {}\n", g(x[3 * i] - m.node_x[i][0]), g(x[3 * i + 1] - m.node_x[i][1]),
                     g(x[3 * i + 2] - m.node_x[i][2]));
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < nn; ++i) s += fmt::format("{} {} {}\n", g(v[3 * i]), g(v[3 * i + 1]), g(v[3 * i + 2]));
  s += "</DataArray>\n<DataArray type=\"Int64\" Name=\"node_id\" format=\"ascii\">\n";
  for (size_t i = 0; i < nn; ++i) s += fmt::format("{}\n", m.node_ids[i]);
  s += "</DataArray>\n</PointData>\n<CellData Scalars=\"max_principal_strain\">\n";
  std::vector<Simulation::ElementResult> res(ns);
  for (size_t e = 0; e < ns; ++e) res[e] = sim.element_result(static_cast<int32_t>(e));
  std::vector<Simulation::DiscreteResult> dres(nd);
  for (size_t e = 0; e < nd; ++e) dres[e] = sim.discrete_result(static_cast<int32_t>(e));
  // Line cells: strain = axial engineering strain l / l_ref - 1 of the element (l_ref its
  // reference length); energy and stress 0 (their values are in deforc).
  s += "<DataArray type=\"Float64\" Name=\"max_principal_strain\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) s += g(res[e].max_principal_strain) + "\n";
  for (size_t e = 0; e < nd; ++e) {
    const DiscreteElement& el = m.discretes[e];
    double l0 = 0;
    for (int k = 0; k < 3; ++k) l0 += (m.node_x[el.n2][k] - m.node_x[el.n1][k]) * (m.node_x[el.n2][k] - m.node_x[el.n1][k]);
    l0 = std::sqrt(l0);
    s += g(l0 > 0 ? dres[e].length / l0 - 1.0 : 0.0) + "\n";
  }
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"energy_density\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) s += g(res[e].energy_density) + "\n";
  for (size_t e = 0; e < nd; ++e) s += "0\n";
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"stress\" NumberOfComponents=\"6\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) {
    const Sym6& t = res[e].stress;
    s += fmt::format("{} {} {} {} {} {}\n", g(t[0]), g(t[1]), g(t[2]), g(t[3]), g(t[4]), g(t[5]));
  }
  for (size_t e = 0; e < nd; ++e) s += "0 0 0 0 0 0\n";
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"discrete_force\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) s += "0\n";
  for (size_t e = 0; e < nd; ++e) s += g(dres[e].force) + "\n";
  s += "</DataArray>\n<DataArray type=\"Int64\" Name=\"part_id\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) s += fmt::format("{}\n", m.parts[m.solids[e].part].id);
  for (size_t e = 0; e < nd; ++e) s += fmt::format("{}\n", m.parts[m.discretes[e].part].id);
  s += "</DataArray>\n<DataArray type=\"Int64\" Name=\"element_id\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) s += fmt::format("{}\n", m.solids[e].id);
  for (size_t e = 0; e < nd; ++e) s += fmt::format("{}\n", m.discretes[e].id);
  s += "</DataArray>\n</CellData>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  // VTK's hexahedron uses LS-DYNA's node order; its wedge is (a0 a1 a2 b0 b1 b2) as stored.
  for (size_t e = 0; e < ns; ++e) {
    const SolidElement& el = m.solids[e];
    const int npe = el.shape == SolidShape::Hex8 ? 8 : 6;
    for (int k = 0; k < npe; ++k) s += fmt::format("{}{}", k ? " " : "", el.nodes[k]);
    s += "\n";
  }
  for (size_t e = 0; e < nd; ++e) s += fmt::format("{} {}\n", m.discretes[e].n1, m.discretes[e].n2);
  s += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  int64_t off = 0;
  for (size_t e = 0; e < ns; ++e) {
    off += m.solids[e].shape == SolidShape::Hex8 ? 8 : 6;
    s += fmt::format("{}\n", off);
  }
  for (size_t e = 0; e < nd; ++e) {
    off += 2;
    s += fmt::format("{}\n", off);
  }
  s += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t e = 0; e < ns; ++e) s += m.solids[e].shape == SolidShape::Hex8 ? "12\n" : "13\n";
  for (size_t e = 0; e < nd; ++e) s += "3\n";
  s += "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path, s);
}

}  // namespace neckdyn
