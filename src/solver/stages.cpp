// The stages of one explicit cycle (docs/theory.md, "The cycle"; Simulation::step() lists them in
// order). Each stage reads and writes the node arrays of Simulation::Impl; the numbers and the
// summation orders are those of the theory manual, the same for any number of threads.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "neckdyn/simd/lanes.hpp"
#include "simulation_impl.hpp"

namespace neckdyn {

namespace {

// Keeps a product rounded to double before it is added (x += dt v as two roundings, not one
// contracted FMA, which GCC would form at -O3): an empty asm that "changes" the value in its
// register. Moves no number; costs nothing.
inline void keep_rounded(double& v) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(v));
#elif defined(__GNUC__)
  asm("" : "+w"(v));
#else
  (void)v;
#endif
}

// The external work is summed in fixed chunks of dofs, then the chunks in order: the same sum
// on any number of threads.
constexpr int kChunk = 4096;

}  // namespace

ForceInput Simulation::Impl::force_input() const {
  ForceInput in;
  in.model = &model;
  in.x = x.data();
  in.v = v_half.data();
  in.t = clock.t;
  in.dt_hist = clock.dt_half_prev;
  in.cycle = clock.cycle;
  in.mass = &mass;
  return in;
}

// The body loads at tⁿ (stages 2 and 3) and the external-work chunks of this cycle.
void Simulation::Impl::begin_cycle() {
  body_loads->acceleration(clock.t, g_now);
  const int n3 = 3 * nn;
  work_chunks.assign((n3 + kChunk - 1) / kChunk, 0.0);
}

// 1. Velocities vⁿ⁺½ of the prescribed dofs (vⁿ⁻½ kept in v_prev) from their curves (LS-DYNA
//    BIRTH/DEATH: active for BIRTH <= t <= DEATH, free otherwise). They read only their own
//    dof and xⁿ.
void Simulation::Impl::prescribed_motion() {
  const double t = clock.t, dt = clock.dt_half_next, dt_avg = clock.dt_avg(), t_new = clock.t_next();
  for (const PrescribedMotionNode& p : model.prescribed) {
    const int k = 3 * p.node + (p.dof - 1);
    v_prev[k] = v_half[k];
  }
  for (size_t ip = 0; ip < model.prescribed.size(); ++ip) {
    const PrescribedMotionNode& p = model.prescribed[ip];
    const int k = 3 * p.node + (p.dof - 1);
    const Curve& c = model.curves[p.curve];
    const double v_old = v_half[k];
    if (t < p.birth || t > p.death) {
      a[k] = mass[p.node] > 0.0 ? force[k] / mass[p.node] : 0.0;
      v_half[k] += dt_avg * a[k];
      continue;
    }
    if (p.vad == 0) {
      v_half[k] = p.sf * c.eval(t + 0.5 * dt);
    } else if (p.vad == 1) {
      v_half[k] += dt_avg * p.sf * c.eval(t);
    } else {
      // Displacement relative to the position at BIRTH: x = X + sf (d(t) - d(birth)).
      if (std::isnan(pm_base[ip])) pm_base[ip] = x[k];
      const double target = pm_base[ip] + p.sf * (c.eval(t_new) - c.eval(p.birth));
      v_half[k] = (target - x[k]) / dt;
    }
    a[k] = dt_avg > 0.0 ? (v_half[k] - v_old) / dt_avg : 0.0;
  }
}

// 2. and 3. for one deformable dof k, from vp = vⁿ⁻½ and vn = vⁿ⁺½: the external action on the
// dof at tⁿ (body load, or for driven dofs what the constraint supplies, m aⁿ - f_elementsⁿ)
// times dt_avg (vⁿ⁻½ + vⁿ⁺½)/2 into w, and the position xⁿ⁺¹ = xⁿ + Δtⁿ⁺½ vⁿ⁺½.
// (g, dt = Δtⁿ⁺½ and dt_avg are the callers' copies of g_now and the clock's.)
[[gnu::always_inline]] inline void Simulation::Impl::work_and_position(const double g[3], double dt, double dt_avg,
                                                                      int k, double vp, double vn, double& w) {
  const int i = k / 3;
  const double fext = -mass_phys[i] * g[k % 3];
  const double f_action = dof_kind[k] == kFree ? fext : mass[i] * a[k] - force[k] + fext;
  w += f_action * dt_avg * 0.5 * (vp + vn);
  double dx = dt * vn;
  keep_rounded(dx);
  x[k] += dx;  // (rigid-body nodes are placed by rigid_bodies())
}

// 1.-3. without deflection limits, one pass over the dofs (after prescribed_motion()):
// velocities vⁿ⁺½ of the free (from aⁿ) and SPC (held at 0) dofs, the external work and the
// positions of all deformable dofs.
void Simulation::Impl::advance_dofs() {
  const int n3 = 3 * nn;
  const double dt = clock.dt_half_next, dt_avg = clock.dt_avg();
  const double g[3] = {g_now[0], g_now[1], g_now[2]};
  const int nchunks = static_cast<int>(work_chunks.size());
#pragma omp parallel for schedule(static) if (n3 >= kParallelDofs)
  for (int ch = 0; ch < nchunks; ++ch) {
    double w = 0.0;
    const int k1 = std::min(n3, (ch + 1) * kChunk);
    for (int k = ch * kChunk; k < k1; ++k) {
      const uint8_t kind = dof_kind[k];
      if (kind == kPrescribed) {  // v_prev and v_half set by prescribed_motion()
        work_and_position(g, dt, dt_avg, k, v_prev[k], v_half[k], w);
        continue;
      }
      const double vp = v_half[k];
      v_prev[k] = vp;
      if (kind == kRigid) continue;
      const double vn = kind == kFree ? vp + dt_avg * a[k] : 0.0;  // else SPC
      v_half[k] = vn;
      work_and_position(g, dt, dt_avg, k, vp, vn, w);
    }
    work_chunks[ch] = w;
  }
  double work = 0.0;
  for (double wc : work_chunks) work += wc;
  external_work += work;
}

// 1. with deflection limits: velocities vⁿ⁺½ of the free and SPC dofs (vⁿ⁻½ kept in v_prev).
void Simulation::Impl::advance_velocities() {
  const int n3 = 3 * nn;
  const double dt_avg = clock.dt_avg();
#pragma omp parallel for schedule(static) if (n3 >= kParallelDofs)
  for (int k = 0; k < n3; ++k) {
    v_prev[k] = v_half[k];
    if (dof_kind[k] == kFree) v_half[k] += dt_avg * a[k];
    else if (dof_kind[k] == kSpc) v_half[k] = 0.0;
  }
}

// 1b. *SECTION_DISCRETE deflection limits: ends that would pass a limit move on together.
void Simulation::Impl::apply_deflection_limits() {
  dissipated += discretes->apply_deflection_limits(x.data(), v_half.data(), clock.dt_half_next, mass);
}

// 2. and 3. with deflection limits: the external work and the positions of the deformable dofs.
void Simulation::Impl::work_and_positions() {
  const int n3 = 3 * nn;
  const double dt = clock.dt_half_next, dt_avg = clock.dt_avg();
  const double g[3] = {g_now[0], g_now[1], g_now[2]};
  const int nchunks = static_cast<int>(work_chunks.size());
#pragma omp parallel for schedule(static) if (n3 >= kParallelDofs)
  for (int ch = 0; ch < nchunks; ++ch) {
    double w = 0.0;
    const int k1 = std::min(n3, (ch + 1) * kChunk);
    for (int k = ch * kChunk; k < k1; ++k)
      if (dof_kind[k] != kRigid) work_and_position(g, dt, dt_avg, k, v_prev[k], v_half[k], w);
    work_chunks[ch] = w;
  }
  double work = 0.0;
  for (double wc : work_chunks) work += wc;
  external_work += work;
}

// 3. Rigid bodies: Newton-Euler step with the forces on their nodes at tⁿ, then their nodes.
void Simulation::Impl::rigid_bodies() {
  if (!rigids) return;
  const double dt = clock.dt_half_next;
  const bool implicit = discretes && options.implicit_body_damping;
  RigidSet::ImplicitDamping damp;
  if (implicit) {
    damp.bodies = &discretes->coupled_damping();
    damp.links = &discretes->damping_links();
    damp.v_prev = v_prev.data();
  }
  external_work += rigids->step(model, force.data(), g_now, clock.t, dt, clock.dt_avg(), x.data(), v_half.data(),
                                joints ? &joint_moments : nullptr, implicit ? &damp : nullptr);
  if (implicit) discretes->correct_implicit_damping(*rigids, clock.dt_avg(), v_half.data(), v_prev.data());
  for (int b = 0; b < rigids->size(); ++b) {
    const rigid::RigidState& rs = rigids->state(b);
    if (!rs.x.allFinite() || !rs.w.allFinite() || !rs.R.allFinite())
      throw SolverError(fmt::format("non-finite motion (NaN) of rigid body {} ({}) at t = {:.6g}, cycle {}",
                                    rigids->id(b), rigids->name(b), clock.t_next(), clock.cycle));
  }
}

// 4. The forces of every provider at xⁿ⁺¹ (velocities vⁿ⁺½ for the rate terms, material history
// advanced by Δtⁿ⁺½), except those added after the assembly, and their checks. The element pass:
// the work units of all providers in one list and the providers without units (the discrete
// elements, which read only x and v and write only their own arrays). On several threads: one
// contiguous range of units per thread (unit_split), the last thread computes the providers
// without units first. (The units are force groups of up to 128 elements. schedule(dynamic)
// balances too but costs locality: a thread's elements no longer stay in its cache.)
void Simulation::Impl::compute_forces() {
  const ForceInput in = force_input();
  for (int p : row_providers) providers[p]->begin(in);
  const int nu = static_cast<int>(units.size());
  const int nt_plan = solid_count >= kParallelSolids ? omp_get_max_threads() : 1;
  if (nt_plan > 1) {
    if (static_cast<int>(unit_split.size()) != nt_plan + 1) {
      unit_split.resize(nt_plan + 1);
      for (int i = 0; i <= nt_plan; ++i) unit_split[i] = static_cast<int>(int64_t{nu} * i / nt_plan);
      thread_busy.assign(nt_plan, 0.0);
    }
    bool planned = true;
#pragma omp parallel num_threads(nt_plan)
    {
      const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
      const double t0 = omp_get_wtime();
      if (tid == nt - 1)
        for (int p : beside) providers[p]->compute(in);
      int u0 = unit_split[tid], u1 = unit_split[tid + 1];
      if (nt != nt_plan) {  // a smaller team than asked for: an even split
        u0 = static_cast<int>(int64_t{nu} * tid / nt);
        u1 = static_cast<int>(int64_t{nu} * (tid + 1) / nt);
        if (tid == 0) planned = false;
      }
      for (int u = u0; u < u1; ++u) providers[units[u].first]->compute_unit(in, units[u].second);
      thread_busy[tid] = omp_get_wtime() - t0;
    }
    if (planned) balance_units();
  } else {
    for (int u = 0; u < nu; ++u) providers[units[u].first]->compute_unit(in, units[u].second);
    for (int p : beside) providers[p]->compute(in);
  }
  for (int p : row_providers) limits[p] = providers[p]->finish(in);
  for (int p : field_providers) {
    providers[p]->compute(in);
    limits[p] = providers[p]->finish(in);
  }
}

// Moves each boundary of unit_split towards equal busy times of the two threads beside it:
// by half the units that would equalise this cycle's times (at the mean time per unit), at
// most 2 units per cycle (a stall of one thread moves the split only a little).
void Simulation::Impl::balance_units() {
  const int nt = static_cast<int>(thread_busy.size());
  const int nu = unit_split[nt];
  double total = 0.0;
  for (int i = 0; i < nt; ++i) total += thread_busy[i];
  if (!(total > 0.0) || nu < 2 * nt) return;
  const double per_unit = total / nu;
  for (int i = 1; i < nt; ++i) {
    const double even = (thread_busy[i - 1] - thread_busy[i]) / (2.0 * per_unit);  // > 0: i - 1 slower
    const int move = std::clamp(static_cast<int>(std::lround(0.5 * even)), -2, 2);
    unit_split[i] = std::clamp(unit_split[i] - move, unit_split[i - 1] + 1, unit_split[i + 1] - 1);
  }
}

// Mass scaling during the run (DT2MS < 0): each batch whose step TSSFAC dt fell below the target
// gets mass (raise_mass_scaling), and its step candidate is the step after.
void Simulation::Impl::scale_masses() {
  if (dt_target_ms <= 0.0) return;
  for (size_t b = 0; b < batches.size(); ++b) {  // batch b is provider b
    StepLimit& l = limits[b];
    if (model.timestep.tssfac * l.dt < dt_target_ms) l.dt = raise_mass_scaling(batches[b]);
  }
}

// DT2MS < 0 during the run (LS-DYNA re-evaluates the scaling every cycle): an element whose step
// TSSFAC dt_e fell below the target gets the density factor that brings it back to the target
// (factors only grow; mass is never taken away). The mass goes to the element's nodes that are
// not on rigid bodies and moves with them: velocities are kept, and the kinetic energy the new
// mass brings, dm |v|^2 / 2, is booked as external work (docs/theory.md, "Mass scaling").
// Returns the batch's smallest step after.
double Simulation::Impl::raise_mass_scaling(SolidBatch& B) {
  const double floor_step = dt_target_ms / model.timestep.tssfac;  // the target without TSSFAC
  double batch_min = std::numeric_limits<double>::infinity();
  for (int e = 0; e < B.size(); ++e) {
    const double raw = B.element_step(e);
    const double f_old = B.mass_scale(e);
    if (raw * std::sqrt(f_old) >= floor_step) {
      batch_min = std::min(batch_min, raw * std::sqrt(f_old));
      continue;
    }
    const double f_new = (floor_step / raw) * (floor_step / raw);
    const double dm = (f_new - f_old) * B.node_mass(e);
    B.set_mass_scale(e, f_new);
    batch_min = std::min(batch_min, floor_step);
    for (int k = 0; k < B.nodes_per_element(); ++k) {
      const int32_t i = B.nodes(e)[k];
      if (dof_kind[3 * i] == kRigid) continue;
      // v^n (the start of this cycle): v^{n-1/2} + dt/2 a^n on free dofs, as velocities()
      // formed it at the end of the last cycle (a still holds a^n here: the assembly comes later)
      double vi[3];
      for (int d = 0; d < 3; ++d) {
        const int k = 3 * i + d;
        vi[d] = dof_kind[k] == kFree ? v_prev[k] + 0.5 * clock.dt_half_done * a[k] : v_prev[k];
      }
      if (clock.cycle > 0)  // (at the set-up pass the initial kinetic energy already counts it)
        external_work += 0.5 * dm * (vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]);
      mass[i] += dm;
      added += dm;
    }
  }
  return batch_min;
}

// The assembly: each node sums its rows from the node -> row table (solid groups in batch and
// group order, then the discrete-element ends) onto the body load -m_phys g(tⁿ⁺¹), and aⁿ⁺¹ =
// f/m for free dofs. No atomics: the same sums on any number of threads.
void Simulation::Impl::assemble() {
  double g[3] = {0.0, 0.0, 0.0};
  for (int p : field_providers) {
    double gp[3];
    providers[p]->field(gp);
    for (int d = 0; d < 3; ++d) g[d] += gp[d];
  }
#pragma omp parallel for schedule(static) if (3 * nn >= kParallelDofs)
  for (int i = 0; i < nn; ++i) {
    double f[3] = {-mass_phys[i] * g[0], -mass_phys[i] * g[1], -mass_phys[i] * g[2]};
    for (int64_t k = gather_ptr[i]; k < gather_ptr[i + 1]; ++k) {
      const double* fe = gather_src[k];
      f[0] += fe[0];
      f[1] += fe[1];
      f[2] += fe[2];
    }
    // the three quotients f_d / m in one vector division (the same IEEE quotients as three
    // scalar divisions, a third of the divider's time)
    const simd::f64x4 q = simd::make(f[0], f[1], f[2], 0.0) / mass[i];
    for (int d = 0; d < 3; ++d) {
      force[3 * i + d] = f[d];
      a[3 * i + d] = dof_kind[3 * i + d] == kFree ? q[d] : 0.0;
    }
  }
}

// The providers that act after the assembly (joints between rigid bodies, whose nodes have no
// acceleration of their own): computed, checked, added to the assembled forces in list order.
void Simulation::Impl::add_assembled_forces() {
  if (assembled_providers.empty()) return;
  const ForceInput in = force_input();
  for (int p : assembled_providers) {
    providers[p]->compute(in);
    limits[p] = providers[p]->finish(in);
    providers[p]->add_to(force.data());
  }
}

// The next step Δtⁿ⁺³ᐟ² = TSSFAC · the smallest of the providers' steps (the first provider
// in list order on a tie names the element); DTINIT when no element limits it, and at set-up
// DTINIT caps it. (DT2MS < 0 is a floor, LS-DYNA's "minimum time step size permitted": the step
// may be larger.)
void Simulation::Impl::next_step() {
  step_limit = StepLimit{};
  for (const StepLimit& l : limits)
    if (l.dt < step_limit.dt) step_limit = l;
  double dt = model.timestep.tssfac * step_limit.dt;
  if (dt == std::numeric_limits<double>::infinity()) {
    if (model.timestep.dtinit > 0.0) dt = model.timestep.dtinit;
    else {
      const SourceLoc& at = model.timestep.loc.file.empty() ? model.termination.loc : model.timestep.loc;
      throw SetupError(fmt::format("{}:{}: no element limits the time step; give DTINIT in *CONTROL_TIMESTEP",
                                   at.file, at.line));
    }
  }
  check_step(dt, step_limit.solid, step_limit.discrete);
  if (clock.cycle == 0 && dt0 == 0.0) {
    if (model.timestep.dtinit > 0.0) dt = std::min(dt, model.timestep.dtinit);
    dt0 = dt;
    dt0_solid = step_limit.solid;
    dt0_discrete = step_limit.discrete;
  }
  clock.dt_half_next = dt;
}

// A step that is zero, negative or not a number, or one that no longer advances the time,
// would loop for ever: at set-up (cycle 0) it is a model error, later a numerical failure. Both
// name the element that sets the step. At cycle 0 a step so small that ENDTIM needs more than
// 1e12 cycles is refused too (a node placed absurdly far, a unit slip in a material constant).
void Simulation::Impl::check_step(double dt, int32_t solid, int32_t discrete) const {
  constexpr double kMaxCycles = 1e12;
  const double t = clock.t;
  const int64_t cycles = clock.cycle;
  const bool stuck = !(dt > 0.0) || !(t + dt > t);
  const double endtim = model.termination.endtim;
  const bool endless = cycles == 0 && endtim > 0.0 && endtim / dt > kMaxCycles &&
                       (model.termination.endcyc <= 0 || model.termination.endcyc > kMaxCycles);
  if (!stuck && !endless) return;
  std::string who = "no element";
  if (solid >= 0) {
    const SolidElement& el = model.solids[solid];
    who = fmt::format("{}:{}: *ELEMENT_SOLID {} (part {})", el.loc.file, el.loc.line, el.id, model.parts[el.part].id);
  } else if (discrete >= 0) {
    const DiscreteElement& el = model.discretes[discrete];
    who = fmt::format("{}:{}: *ELEMENT_DISCRETE {} (part {})", el.loc.file, el.loc.line, el.id,
                      model.parts[el.part].id);
  } else if (model.timestep.dtinit > 0.0) {
    who = fmt::format("{}:{}: *CONTROL_TIMESTEP DTINIT", model.timestep.loc.file, model.timestep.loc.line);
  }
  const std::string what =
      stuck ? fmt::format("{}: the time step is {:.6g} at t = {:.6g}, cycle {} (check its node coordinates, "
                          "material constants and units)",
                          who, dt, t, cycles)
            : fmt::format("{}: the time step {:.6g} would need {:.3g} cycles to reach ENDTIM = {:.6g} (check its "
                          "node coordinates, material constants and units)",
                          who, dt, endtim / dt, endtim);
  if (cycles == 0) throw SetupError(what);
  throw SolverError(what);
}

// *CONTROL_TERMINATION DTMIN: a step below DTMIN x the initial step stops the run (exit code 3),
// naming the element that sets it.
void Simulation::Impl::check_dtmin() const {
  const double dt = clock.dt_half_next;
  if (!(model.termination.dtmin > 0.0 && dt < model.termination.dtmin * dt0)) return;
  std::string where;
  if (step_limit.solid >= 0) {
    const SolidElement& el = model.solids[step_limit.solid];
    where = fmt::format(" (element {}, part {})", el.id, model.parts[el.part].id);
  } else if (step_limit.discrete >= 0) {
    const DiscreteElement& el = model.discretes[step_limit.discrete];
    where = fmt::format(" (discrete element {}, part {})", el.id, model.parts[el.part].id);
  }
  throw SolverError(fmt::format("time step {:.4g} fell below DTMIN x initial step = {:.4g}{} at t = {:.6g}",
                                dt, model.termination.dtmin * dt0, where, clock.t));
}

// 4. at the current state: forces, mass scaling, assembly, the next step and its checks.
void Simulation::Impl::force_pass() {
  compute_forces();
  scale_masses();
  assemble();
  add_assembled_forces();
  next_step();
  check_dtmin();
}

}  // namespace neckdyn
