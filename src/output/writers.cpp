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

// Voigt xx yy zz xy yz zx -> the largest principal value of a symmetric tensor is not needed
// here; stresses are written as components.
std::string g(double v) { return fmt::format("{:.9g}", v); }

}  // namespace

struct RunOutputs::Impl {
  std::string dir;
  OutputClock glstat_clock{0}, matsum_clock{0}, nodout_clock{0}, elout_clock{0}, d3plot_clock{0};
  OutputClock rbdout_clock{0}, deforc_clock{0}, rcforc_clock{0}, sleout_clock{0};
  std::unique_ptr<CsvFile> glstat, matsum, nodout, elout, rbdout, deforc, jntforc, rcforc, sleout;
  std::vector<int32_t> deforc_elements;  // Model::discretes indices written to deforc.csv
  std::vector<std::pair<double, std::string>> states;  // (time, file) for results.pvd
  // Per-element maxima over time.
  std::vector<double> max_strain, t_max_strain, max_energy, t_max_energy;
  double last_state_time = -1.0;
  std::vector<std::pair<double, double>> error_history;  // (energy scale, error) at glstat times
  std::unique_ptr<NeckOutputs> neck;  // kinematics.csv, muscles.csv ($NECKDYN directives)
  std::unique_ptr<LsdynaAsciiFiles> ascii;  // glstat, matsum, nodout, rbdout, deforc (LS-DYNA layout)
  std::unique_ptr<D3plotWriter> d3plot;  // d3plot family (LS-DYNA binary), same times as the VTU states

  void write_pvd() const;
  void record_error(const Energies& e);
};

// The energy error is a ratio to the current energy scale, which is meaningless while the
// energies are still tiny (an impulsive start gives an O(1) ratio of O(dt) energies). The run's
// maximum counts only the times when the scale is at least 1 % of the largest scale of the run.
void RunOutputs::Impl::record_error(const Energies& e) {
  const double scale = std::max({std::fabs(e.kinetic) + std::fabs(e.internal) + std::fabs(e.hourglass),
                                 std::fabs(e.external_work)});
  error_history.emplace_back(scale, e.energy_error);
}

void RunOutputs::Impl::write_pvd() const {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, file] : states)
    text += fmt::format("  <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, file);
  text += "</Collection>\n</VTKFile>\n";
  write_file_atomically(dir + "/results.pvd", text);  // never a half-written collection
}

RunOutputs::RunOutputs(const std::string& dir, const Simulation& sim, const D3plotOptions& d3plot)
    : impl_(std::make_unique<Impl>()) {
  Impl& o = *impl_;
  o.dir = dir;
  const Model& m = sim.model();
  const OutputRequests& req = m.outputs;
  // glstat and matsum are always written: every 1/100 of the run unless the deck says.
  const double dflt = m.termination.endtim > 0 ? m.termination.endtim / 100.0 : 0.0;
  o.glstat_clock = OutputClock(req.glstat.given ? req.glstat.dt : dflt);
  o.matsum_clock = OutputClock(req.matsum.given ? req.matsum.dt : dflt);
  o.nodout_clock = OutputClock(req.nodout.given ? req.nodout.dt : dflt);
  o.elout_clock = OutputClock(req.elout.given ? req.elout.dt : dflt);
  o.rbdout_clock = OutputClock(req.rbdout.given ? req.rbdout.dt : dflt);
  o.deforc_clock = OutputClock(req.deforc.given ? req.deforc.dt : dflt);
  o.d3plot_clock = OutputClock(req.d3plot.given ? req.d3plot.dt : (m.termination.endtim > 0 ? m.termination.endtim / 20.0 : 0.0));
  make_output_folder(dir);
  make_output_folder(dir + "/vtu");
  if (d3plot.enabled && o.d3plot_clock.enabled()) o.d3plot = std::make_unique<D3plotWriter>(dir, sim, d3plot);
  // With contact, glstat.csv has the sliding energy and its friction part as two more columns.
  o.glstat = std::make_unique<CsvFile>(
      dir + "/glstat.csv",
      std::string("time,kinetic,internal,hourglass,damping,external_work,total,energy_error,added_mass,dt") +
          (sim.contacts() ? ",sliding,friction" : ""));
  if (sim.contacts()) {
    if (req.rcforc.given) {
      o.rcforc_clock = OutputClock(req.rcforc.dt);
      o.rcforc = std::make_unique<CsvFile>(dir + "/rcforc.csv",
                                           "time,interface,slave_fx,slave_fy,slave_fz,master_fx,master_fy,"
                                           "master_fz,contacts");
    }
    if (req.sleout.given) {
      o.sleout_clock = OutputClock(req.sleout.dt);
      o.sleout = std::make_unique<CsvFile>(dir + "/sleout.csv", "time,interface,slave,master,friction,total");
    }
  }
  o.matsum = std::make_unique<CsvFile>(dir + "/matsum.csv", "time,part,internal,kinetic,hourglass,mass");
  if (!req.history_nodes.empty())
    o.nodout = std::make_unique<CsvFile>(dir + "/nodout.csv",
                                         "time,node,x,y,z,dx,dy,dz,vx,vy,vz,ax,ay,az");
  if (!req.history_solids.empty())
    o.elout = std::make_unique<CsvFile>(
        dir + "/elout.csv",
        "time,element,sxx,syy,szz,sxy,syz,szx,max_principal_strain,energy_density");
  if (sim.rigid_body_count() > 0)
    o.rbdout = std::make_unique<CsvFile>(
        dir + "/rbdout.csv",
        "time,part,x,y,z,vx,vy,vz,ax,ay,az,wx,wy,wz,alphax,alphay,alphaz,r11,r12,r13,r21,r22,r23,r31,r32,r33");
  if (!m.discretes.empty()) {
    // *DATABASE_HISTORY_DISCRETE selects elements; without it every discrete element is written.
    if (!req.history_discretes.empty()) {
      o.deforc_elements = req.history_discretes;
    } else {
      o.deforc_elements.resize(m.discretes.size());
      for (size_t i = 0; i < m.discretes.size(); ++i) o.deforc_elements[i] = static_cast<int32_t>(i);
    }
    o.deforc = std::make_unique<CsvFile>(dir + "/deforc.csv", "time,element,length,velocity,force,activation");
  }
  // 6-DOF joints (*ELEMENT_BEAM ELFORM 6) at the *DATABASE_DEFORC interval: displacements and
  // rotations in the joint's current local axes r, s, t, and the resultant forces and moments.
  if (!m.beams.empty())
    o.jntforc = std::make_unique<CsvFile>(dir + "/jntforc.csv",
                                          "time,element,dr,ds,dt,rr,rs,rt,fr,fs,ft,mr,ms,mt,energy");
  const size_t ne = m.solids.size();
  o.max_strain.assign(ne, 0.0);
  o.t_max_strain.assign(ne, 0.0);
  o.max_energy.assign(ne, 0.0);
  o.t_max_energy.assign(ne, 0.0);
  if (m.neck.has_kinematics() || !m.neck.muscles.empty()) o.neck = std::make_unique<NeckOutputs>(dir, sim);
  o.ascii = std::make_unique<LsdynaAsciiFiles>(dir, sim, o.deforc_elements);
  if (sim.contacts())  // initial penetrations found at t = 0 (LS-DYNA lists them in its messag file)
    for (const std::string& note : sim.contacts()->notes()) std::fprintf(stderr, "contact: %s\n", note.c_str());
}

RunOutputs::~RunOutputs() = default;

double RunOutputs::d3plot_seconds() const { return impl_->d3plot ? impl_->d3plot->seconds() : 0.0; }

double RunOutputs::max_abs_energy_error() const {
  double top = 0.0, worst = 0.0;
  for (const auto& [sc, err] : impl_->error_history) top = std::max(top, sc);
  for (const auto& [sc, err] : impl_->error_history)
    if (sc >= 0.01 * top) worst = std::max(worst, std::fabs(err));
  return worst;
}

void RunOutputs::sample(const Simulation& sim) {
  Impl& o = *impl_;
  const Model& m = sim.model();
  const double t = sim.time();

  // Element maxima are tracked every cycle, so a short peak is not missed between outputs
  // (each element's own slots: the same on any number of threads).
  const int64_t ns = static_cast<int64_t>(m.solids.size());
  const std::vector<Simulation::ElementPeak>& peaks = sim.element_peaks();
#pragma omp parallel for schedule(static) if (ns >= 4096)
  for (int64_t i = 0; i < ns; ++i) {
    const Simulation::ElementPeak& r = peaks[i];
    if (r.max_principal_strain > o.max_strain[i]) {
      o.max_strain[i] = r.max_principal_strain;
      o.t_max_strain[i] = t;
    }
    if (r.energy_density > o.max_energy[i]) {
      o.max_energy[i] = r.energy_density;
      o.t_max_energy[i] = t;
    }
  }

  if (o.glstat_clock.due(t)) {
    const Energies e = sim.energies();
    o.record_error(e);
    std::string row = fmt::format("{},{},{},{},{},{},{},{},{},{}", g(t), g(e.kinetic), g(e.internal),
                                  g(e.hourglass), g(e.damping), g(e.external_work), g(e.total),
                                  g(e.energy_error), g(sim.added_mass()), g(sim.dt()));
    if (sim.contacts()) row += fmt::format(",{},{}", g(e.sliding), g(e.friction));
    o.glstat->write(row + "\n");
    o.glstat->flush();
    o.ascii->glstat(sim, e);
  }
  if (o.rcforc && o.rcforc_clock.due(t)) {  // *DATABASE_RCFORC: resultant force of each side
    const ContactSet& cs = *sim.contacts();
    std::string block;
    for (int i = 0; i < cs.size(); ++i) {
      const ContactSet::Result r = cs.result(i);
      block += fmt::format("{},{},{},{},{},{},{},{},{}\n", g(t), m.contacts[i].id != 0 ? m.contacts[i].id : i + 1,
                           g(r.slave_force[0]), g(r.slave_force[1]), g(r.slave_force[2]), g(r.master_force[0]),
                           g(r.master_force[1]), g(r.master_force[2]), r.contacts);
    }
    o.rcforc->write(block);
    o.rcforc->flush();
  }
  if (o.sleout && o.sleout_clock.due(t)) {  // *DATABASE_SLEOUT: sliding energy of each side
    const ContactSet& cs = *sim.contacts();
    std::string block;
    for (int i = 0; i < cs.size(); ++i) {
      const ContactSet::Result r = cs.result(i);
      block += fmt::format("{},{},{},{},{},{}\n", g(t), m.contacts[i].id != 0 ? m.contacts[i].id : i + 1,
                           g(r.slave_energy), g(r.master_energy), g(r.friction_energy),
                           g(r.slave_energy + r.master_energy));
    }
    o.sleout->write(block);
    o.sleout->flush();
  }
  if (o.matsum_clock.due(t)) {
    const auto parts = sim.part_results();
    std::string block;
    for (size_t p = 0; p < parts.size(); ++p)
      block += fmt::format("{},{},{},{},{},{}\n", g(t), m.parts[p].id, g(parts[p].internal),
                           g(parts[p].kinetic), g(parts[p].hourglass), g(parts[p].mass));
    o.matsum->write(block);
    o.matsum->flush();
    o.ascii->matsum(sim);
  }
  if (o.nodout && o.nodout_clock.due(t)) {
    const auto& x = sim.x();
    const auto& v = sim.v();
    const auto& a = sim.a();
    std::string block;
    for (int32_t n : m.outputs.history_nodes) {
      const auto& X = m.node_x[n];
      block += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g(t), m.node_ids[n],
                           g(x[3 * n]), g(x[3 * n + 1]), g(x[3 * n + 2]), g(x[3 * n] - X[0]),
                           g(x[3 * n + 1] - X[1]), g(x[3 * n + 2] - X[2]), g(v[3 * n]), g(v[3 * n + 1]),
                           g(v[3 * n + 2]), g(a[3 * n]), g(a[3 * n + 1]), g(a[3 * n + 2]));
    }
    o.nodout->write(block);
    o.nodout->flush();
    o.ascii->nodout(sim);
  }
  if (o.elout && o.elout_clock.due(t)) {
    std::string block;
    for (int32_t s : m.outputs.history_solids) {
      const auto r = sim.element_result(s);
      block += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", g(t), m.solids[s].id, g(r.stress[0]),
                           g(r.stress[1]), g(r.stress[2]), g(r.stress[3]), g(r.stress[4]),
                           g(r.stress[5]), g(r.max_principal_strain), g(r.energy_density));
    }
    o.elout->write(block);
    o.elout->flush();
  }
  if (o.rbdout && o.rbdout_clock.due(t)) {
    std::string block;
    for (int b = 0; b < sim.rigid_body_count(); ++b) {
      const Simulation::RigidBodyResult r = sim.rigid_body_result(b);
      block += fmt::format("{},{}", g(t), r.id);
      for (const double* q : {r.x, r.v, r.a, r.w, r.alpha})
        block += fmt::format(",{},{},{}", g(q[0]), g(q[1]), g(q[2]));
      for (double c : r.R) block += "," + g(c);
      block += "\n";
    }
    o.rbdout->write(block);
    o.rbdout->flush();
    o.ascii->rbdout(sim);
  }
  if ((o.deforc || o.jntforc) && o.deforc_clock.due(t)) {
    if (o.deforc) {
      std::string block;
      for (int32_t e : o.deforc_elements) {
        const Simulation::DiscreteResult r = sim.discrete_result(e);
        block += fmt::format("{},{},{},{},{},{}\n", g(t), m.discretes[e].id, g(r.length), g(r.velocity),
                             g(r.force), g(r.activation));
      }
      o.deforc->write(block);
      o.deforc->flush();
      o.ascii->deforc(sim);
    }
    if (o.jntforc) {
      std::string block;
      for (size_t e = 0; e < m.beams.size(); ++e) {
        const Simulation::JointResult r = sim.joint_result(static_cast<int32_t>(e));
        block += fmt::format("{},{}", g(t), m.beams[e].id);
        for (double d : r.dof) block += "," + g(d);
        for (double f : r.resultant) block += "," + g(f);
        block += "," + g(r.energy) + "\n";
      }
      o.jntforc->write(block);
      o.jntforc->flush();
    }
  }
  if (o.d3plot_clock.due(t)) write_state(sim);
  if (o.neck) o.neck->sample(sim);
}

void RunOutputs::write_state(const Simulation& sim) {
  Impl& o = *impl_;
  const std::string name = fmt::format("vtu/state_{:04d}.vtu", o.states.size());
  write_vtu(o.dir + "/" + name, sim);
  if (o.d3plot) o.d3plot->write_state(sim);
  o.states.emplace_back(sim.time(), name);
  o.last_state_time = sim.time();
  o.write_pvd();
}

void RunOutputs::finish(const Simulation& sim) {
  Impl& o = *impl_;
  const Model& m = sim.model();
  // The small tables first, the last mesh state (the largest file) at the end: on a full disk
  // a failure there must not lose the others.
  if (o.neck) o.neck->finish(sim);
  // The final energies line, if the last cycle was not on an output time.
  o.record_error(sim.energies());
  CsvFile el(o.dir + "/elements.csv",
             "element,part,max_principal_strain,t_max_strain,max_energy_density,t_max_energy,volume");
  std::string block;
  for (size_t i = 0; i < m.solids.size(); ++i) {
    const auto r = sim.element_result(static_cast<int32_t>(i));
    block += fmt::format("{},{},{},{},{},{},{}\n", m.solids[i].id, m.parts[m.solids[i].part].id,
                         g(o.max_strain[i]), g(o.t_max_strain[i]), g(o.max_energy[i]),
                         g(o.t_max_energy[i]), g(r.volume0));
  }
  el.write(block);
  el.close();
  if (o.last_state_time != sim.time()) write_state(sim);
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
