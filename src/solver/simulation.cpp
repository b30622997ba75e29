// The public face of the explicit central-difference simulation: the constructor (set-up in
// setup.cpp, the first force pass), Simulation::step() (the stages of one cycle, stages.cpp, one
// line each, in the order of docs/theory.md, "The cycle") and the results.
#include "neckdyn/solver/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "simulation_impl.hpp"

namespace neckdyn {

const std::vector<double>& Simulation::Impl::velocities() const {
  if (v_now_cycle != clock.cycle) {
    const int n3 = 3 * nn;
    const double dt = clock.dt_half_done;
#pragma omp parallel for schedule(static) if (n3 >= kParallelDofs)
    for (int k = 0; k < n3; ++k) v_now[k] = dof_kind[k] == kFree ? v_half[k] + 0.5 * dt * a[k] : v_half[k];
    v_now_cycle = clock.cycle;
  }
  return v_now;
}

Energies Simulation::Impl::energies() const {
  Energies en;
  const std::vector<double>& v_now = velocities();
  for (int i = 0; i < nn; ++i) {
    if (dof_kind[3 * i] == kRigid) continue;  // counted with its body
    const double* vi = &v_now[3 * i];
    en.kinetic += 0.5 * mass[i] * (vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]);
  }
  double rigid_half_work = 0.0;
  if (rigids) {
    if (clock.cycle > 0) {
      double g[3];
      body_loads->acceleration(clock.t, g);
      double ke = 0.0;
      rigids->end_of_step(model, force.data(), x.data(), g, clock.t, clock.dt_half_prev, ke, rigid_half_work,
                          joints ? &joint_moments : nullptr);
      en.kinetic += ke;
    } else {
      en.kinetic += rigids->kinetic_energy();
    }
  }
  for (const SolidBatch& B : batches)
    for (int e = 0; e < B.size(); ++e) {
      en.internal += B.internal_energy(e);
      en.hourglass += B.hourglass_energy(e);
    }
  if (discretes)
    for (int e = 0; e < discretes->size(); ++e) en.internal += discretes->energy(e);
  if (joints)
    for (int e = 0; e < joints->size(); ++e) en.internal += joints->energy(e);
  // The accumulated work is centred like the leapfrog velocities (it reaches t^n+1/2); add the
  // external action at t^n+1 over the second half of the last step, so that the work is
  // reported at the same time as the internal and kinetic energies. Driven dofs' acceleration
  // at t^n+1 is not known yet and taken as zero here (its effect is second order).
  double w_half = 0.0;
  if (clock.cycle > 0) {
    double g[3];
    body_loads->acceleration(clock.t, g);
    for (int k = 0; k < 3 * nn; ++k) {
      if (dof_kind[k] == kRigid) continue;
      const double fext = -mass_phys[k / 3] * g[k % 3];
      const double f_action = dof_kind[k] == kFree ? fext : -(force[k] - fext) + fext;
      w_half += f_action * 0.5 * clock.dt_half_prev * v_half[k];
    }
  }
  en.external_work = external_work + w_half + rigid_half_work;
  en.damping = dissipated;
  en.total = en.kinetic + en.internal + en.hourglass + en.damping;
  if (contacts) {
    en.sliding = contacts->energy();
    en.friction = contacts->friction_energy();
    en.total += en.sliding;
  }
  const double ref = std::max({std::fabs(en.total), std::fabs(initial_total), std::fabs(en.external_work),
                               std::numeric_limits<double>::min()});
  en.energy_error = (en.total - initial_total - en.external_work) / ref;
  return en;
}

Simulation::Simulation(const Model& model, const SimulationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->model = model;
  impl_->options = options;
  if (options.threads > 0) omp_set_num_threads(options.threads);
  impl_->build();
  Impl& s = *impl_;
  s.force_pass();  // at t = 0, the initial velocities taken as v^{-1/2}
  Energies e0 = s.energies();
  s.initial_total = e0.total;
}

Simulation::~Simulation() = default;

void Simulation::step() {
  Impl& s = *impl_;
  if (s.options.threads > 0) omp_set_num_threads(s.options.threads);
  s.begin_cycle();                  // the body loads at tⁿ, the external-work chunks
  if (!s.deflection_limits_on()) {  // 1.-3. of the deformable dofs in one pass over the dofs:
    s.prescribed_motion();          //   1. velocities vⁿ⁺½ of the prescribed dofs
    s.advance_dofs();               //   1.-3. the other velocities, the external work, xⁿ⁺¹
  } else {
    s.advance_velocities();         // 1. velocities vⁿ⁺½ of the free and SPC dofs
    s.prescribed_motion();          // 1. the prescribed dofs
    s.apply_deflection_limits();    // 1b. discrete deflection limits
    s.work_and_positions();         // 2.-3. external work, positions xⁿ⁺¹
  }
  s.rigid_bodies();                 // 3. Newton-Euler step of the rigid bodies, their nodes
  s.clock.advance();                // tⁿ⁺¹
  s.compute_forces();               // 4. the force providers at xⁿ⁺¹, their checks
  s.scale_masses();                 // 4. DT2MS < 0: mass where a step fell below the target
  s.assemble();                     // 4. nodal forces, accelerations aⁿ⁺¹
  s.add_assembled_forces();         // 4. forces between rigid bodies (joints)
  s.next_step();                    // 4. Δtⁿ⁺³ᐟ², the zero/absurd-step check
  s.check_dtmin();                  // 4. DTMIN
  s.clock.complete();               // 5. vⁿ⁺¹ is formed when asked for (Impl::velocities())
}

bool Simulation::finished() const {
  const Impl& s = *impl_;
  const ControlTermination& term = s.model.termination;
  if (term.endcyc > 0 && s.clock.cycle >= term.endcyc) return true;
  return s.clock.t >= term.endtim * (1.0 - 1e-12);
}

const Model& Simulation::model() const { return impl_->model; }
double Simulation::time() const { return impl_->clock.t; }
double Simulation::dt() const {
  const StepClock& c = impl_->clock;
  return c.cycle == 0 ? c.dt_half_next : c.dt_half_prev;
}
int64_t Simulation::cycle() const { return impl_->clock.cycle; }
Energies Simulation::energies() const { return impl_->energies(); }
const ContactSet* Simulation::contacts() const { return impl_->contacts.get(); }
double Simulation::added_mass() const { return impl_->added; }
double Simulation::total_mass() const { return impl_->phys_mass_total; }
double Simulation::initial_dt() const { return impl_->dt0; }
int32_t Simulation::initial_dt_element() const { return impl_->dt0_solid; }
const std::vector<double>& Simulation::x() const { return impl_->x; }
const std::vector<double>& Simulation::v() const { return impl_->velocities(); }
const std::vector<double>& Simulation::a() const { return impl_->a; }
const std::vector<double>& Simulation::mass() const { return impl_->mass; }

Simulation::ElementResult Simulation::element_result(int32_t solid) const {
  const auto [b, e] = impl_->solid_loc.at(solid);
  ElementResult r;
  if (b < 0) return r;  // an element of a rigid body: no stress, strain or energy
  const SolidBatch& B = impl_->batches[b];
  r.stress = B.cauchy_stress(e, impl_->x.data());
  r.max_principal_strain = B.max_principal_log_strain(e);
  r.volume0 = B.reference_volume(e);
  r.energy_density = B.internal_energy(e) / r.volume0;
  return r;
}

const std::vector<Simulation::ElementPeak>& Simulation::element_peaks() const {
  const Impl& s = *impl_;
  if (s.peaks_cycle != s.clock.cycle) {
    const int64_t ns = static_cast<int64_t>(s.solid_loc.size());
    s.peaks.resize(ns);
#pragma omp parallel for schedule(static) if (ns >= 4096)
    for (int64_t i = 0; i < ns; ++i) {
      const auto [b, e] = s.solid_loc[i];
      if (b < 0) {  // an element of a rigid body
        s.peaks[i] = ElementPeak{};
        continue;
      }
      const SolidBatch& B = s.batches[b];
      s.peaks[i] = {B.max_principal_log_strain(e), B.internal_energy(e) / B.reference_volume(e)};
    }
    s.peaks_cycle = s.clock.cycle;
  }
  return s.peaks;
}

Simulation::DiscreteResult Simulation::discrete_result(int32_t i) const {
  const DiscreteSet& d = *impl_->discretes;
  return {d.length(i), d.rate(i), d.force(i), d.activation(i), d.energy(i)};
}

int32_t Simulation::initial_dt_discrete() const { return impl_->dt0_discrete; }

Simulation::JointResult Simulation::joint_result(int32_t i) const {
  const JointSet& j = *impl_->joints;
  return {j.dof(i), j.resultant(i), j.energy(i)};
}

int Simulation::rigid_body_count() const { return impl_->rigids ? impl_->rigids->size() : 0; }

int Simulation::rigid_body_of_node(int32_t node) const {
  return impl_->rigids ? impl_->rigids->body_of(node) : -1;
}

Simulation::RigidBodyResult Simulation::rigid_body_result(int b) const {
  const RigidSet& rs = *impl_->rigids;
  const rigid::RigidState& st = rs.state(b);
  // The state's R maps principal axes to global; relative to the reference: R R0^T.
  const Eigen::Matrix3d Rrel = st.R * rs.body(b).R0.transpose();
  const Eigen::Vector3d acc = rs.acceleration(b), alp = rs.angular_acceleration(b);
  const Eigen::Vector3d rf = rs.reaction_force(b), rm = rs.reaction_moment(b);
  RigidBodyResult r;
  r.id = rs.id(b);
  r.mass = rs.mass(b);
  for (int i = 0; i < 3; ++i) {
    r.x[i] = st.x[i];
    r.v[i] = st.v[i];
    r.a[i] = acc[i];
    r.w[i] = st.w[i];
    r.alpha[i] = alp[i];
    r.reaction_force[i] = rf[i];
    r.reaction_moment[i] = rm[i];
    for (int j = 0; j < 3; ++j) r.R[3 * i + j] = Rrel(i, j);
  }
  return r;
}

std::vector<Simulation::PartResult> Simulation::part_results() const {
  const Impl& s = *impl_;
  std::vector<PartResult> out(s.model.parts.size());
  const std::vector<double>& v_now = s.velocities();
  for (const SolidBatch& B : s.batches)
    for (int e = 0; e < B.size(); ++e) {
      PartResult& p = out[s.model.solids[B.model_element(e)].part];
      p.internal += B.internal_energy(e);
      p.hourglass += B.hourglass_energy(e);
      const int npe = B.nodes_per_element();
      const double mn = B.node_mass(e);
      for (int k = 0; k < npe; ++k) {
        const double* v = &v_now[3 * B.nodes(e)[k]];
        p.kinetic += 0.5 * mn * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      }
      p.mass += mn * npe;
    }
  if (s.discretes)
    for (int e = 0; e < s.discretes->size(); ++e) out[s.model.discretes[e].part].internal += s.discretes->energy(e);
  // A rigid body's mass and kinetic energy go to its (lead) part.
  if (s.rigids)
    for (int b = 0; b < s.rigids->size(); ++b)
      if (s.rigids->first_part(b) >= 0) {
        const rigid::RigidBody& rb = s.rigids->body(b);
        const rigid::RigidState& st = s.rigids->state(b);
        out[s.rigids->first_part(b)].mass += rb.m;
        out[s.rigids->first_part(b)].kinetic += rigid::translational_energy(rb, st) + rigid::rotational_energy(rb, st);
      }
  return out;
}

}  // namespace neckdyn
