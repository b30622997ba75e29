// The state of a Simulation and its cycle's stages (docs/architecture.md, "The solver"; the
// order: docs/theory.md, "The cycle"). Private to src/solver: simulation.cpp holds the public
// API, setup.cpp the set-up steps, stages.cpp the stages of a cycle.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "neckdyn/contact/contact_set.hpp"
#include "neckdyn/loads/body_loads.hpp"
#include "neckdyn/loads/force_provider.hpp"
#include "neckdyn/solver/simulation.hpp"

#include "discrete_set.hpp"
#include "joint_set.hpp"
#include "rigid_set.hpp"

namespace neckdyn {

// Node loops run on several threads only above this many entries (see kParallelElements in
// src/elements/solid_batch.cpp for why).
constexpr int kParallelDofs = 30000;
// The element pass runs on several threads from this many solids (all batches together).
constexpr int64_t kParallelSolids = 1024;

// Which dofs of a node are driven by what.
enum DofKind : uint8_t { kFree = 0, kSpc = 1, kPrescribed = 2, kRigid = 3 };

// The time bookkeeping of the leapfrog, one name per quantity. The state is at cycle n: time
// tⁿ, velocities vⁿ⁻½, accelerations aⁿ.
struct StepClock {
  double t = 0.0;             // tⁿ: the time of the current positions
  int64_t cycle = 0;          // n: the cycles taken
  double dt_half_prev = 0.0;  // Δtⁿ⁻½ = tⁿ − tⁿ⁻¹: the step that led to the state (0 at n = 0)
  double dt_half_next = 0.0;  // Δtⁿ⁺½: the step the next cycle takes (from the force pass at tⁿ)
  // The step of the last completed cycle, the one the accelerations in `a` go with: vⁿ =
  // vⁿ⁻½ + ½ dt_half_done aⁿ (0 before the first cycle). Equal to dt_half_prev between cycles;
  // during a cycle's force pass (after advance(), before complete()) still the step before.
  double dt_half_done = 0.0;

  // Δtⁿ = ½(Δtⁿ⁻½ + Δtⁿ⁺½), the step of the velocity update (½Δt⁰⁺½ in the first cycle, so
  // that v⁰ is the initial velocity).
  double dt_avg() const { return cycle == 0 ? 0.5 * dt_half_next : 0.5 * (dt_half_prev + dt_half_next); }
  double t_next() const { return t + dt_half_next; }  // tⁿ⁺¹
  // The positions have reached tⁿ⁺¹: n -> n + 1.
  void advance() {
    t = t_next();
    dt_half_prev = dt_half_next;
    ++cycle;
  }
  // The cycle's force pass is done: the accelerations in `a` are those of tⁿ.
  void complete() { dt_half_done = dt_half_prev; }
};

struct Simulation::Impl {
  Model model;
  SimulationOptions options;
  int nn = 0;

  // Node state, 3 per node. v_half holds v^{n+1/2} after the update of a cycle.
  std::vector<double> X, x, v_half, a, mass, mass_phys, force;
  // v^{n+1} = v^{n+1/2} + dt/2 a^{n+1} (free dofs), formed when asked for (velocities()):
  // outputs and energies need it at their intervals, not every cycle.
  mutable std::vector<double> v_now;
  mutable int64_t v_now_cycle = 0;  // the cycle v_now belongs to
  const std::vector<double>& velocities() const;
  std::vector<uint8_t> dof_kind;
  std::vector<double> v_prev;   // v^{n-1/2} during a cycle, for the external work
  std::vector<double> pm_base;  // per prescribed motion: position when it became active (NaN before)
  std::vector<double> work_chunks;  // external work per chunk of dofs (stage 2)
  double g_now[3] = {0.0, 0.0, 0.0};  // the body loads' acceleration at tⁿ, for stages 2 and 3

  std::vector<SolidBatch> batches;
  // The work units of all providers in one list (provider, unit), for a single parallel loop:
  // the neck models have dozens of parts of a few hundred elements, each too small to share
  // alone.
  std::vector<std::pair<int32_t, int32_t>> units;
  int64_t solid_count = 0;
  // The split of the unit list among the threads of the element pass ([thread + 1] bounds):
  // contiguous ranges (each thread keeps its elements' data in its cache from cycle to cycle),
  // balanced from the measured busy time of each thread, so that the last thread,
  // which computes the providers without units first, gets fewer units. Which thread computes a
  // unit changes no number: the split only moves work.
  std::vector<int> unit_split;
  std::vector<double> thread_busy;  // [thread] seconds of the last element pass
  void balance_units();
  std::unique_ptr<DiscreteSet> discretes;  // null when the model has none
  std::unique_ptr<RigidSet> rigids;        // null when the model has none
  std::unique_ptr<JointSet> joints;        // null when the model has none
  std::unique_ptr<BodyLoads> body_loads;
  std::unique_ptr<ContactSet> contacts;    // null when the model has no *CONTACT_
  std::vector<Eigen::Vector3d> joint_moments;  // [rigid body] moments from the joints
  std::vector<std::pair<int32_t, int32_t>> solid_loc;  // Model::solids -> (batch, local)
  mutable std::vector<Simulation::ElementPeak> peaks;  // element_peaks() of cycle peaks_cycle
  mutable int64_t peaks_cycle = -1;

  // The force providers, in the fixed order of every reduction: the solid batches (batch i is
  // provider i), the discrete elements, the body loads, the joints. By route: the element pass
  // computes row_providers (those with work units share the unit list, the others run beside
  // them: `beside`), field_providers before the assembly, assembled_providers after it.
  std::vector<ForceProvider*> providers;
  std::vector<std::unique_ptr<ForceProvider>> adapters;  // the providers of the solver's sets
  std::vector<int> row_providers, beside, field_providers, assembled_providers;
  std::vector<StepLimit> limits;  // [provider] stable-step candidate of the last force pass
  StepLimit step_limit;           // the smallest of them (the element that sets the step)
  // Node gather table: for node i, entries [ptr[i], ptr[i+1]) point at its force rows (3
  // doubles), the rows of the Rows providers in provider and row order: one per solid force
  // group that touches it (batch order, group order), then one per discrete-element end; all
  // allocated once, in the constructors, and summed in this fixed order.
  std::vector<int64_t> gather_ptr;
  std::vector<const double*> gather_src;

  StepClock clock;
  double dt0 = 0.0;
  int32_t dt0_solid = -1;
  int32_t dt0_discrete = -1;
  double dt_target_ms = 0.0;  // mass-scaling target step (0: off)
  double added = 0.0;
  double phys_mass_total = 0.0;

  double external_work = 0.0;
  double dissipated = 0.0;  // kinetic energy removed by discrete deflection limits (a "damping" loss)
  double initial_total = 0.0;

  // Set-up (setup.cpp), in this order.
  void build();
  void build_contacts();
  void init_node_state();
  void build_solid_batches();
  void lump_masses();
  void build_rigid_bodies();
  void classify_dofs();
  void set_initial_velocities();
  void build_joints();
  void check_discrete_nodes() const;
  void check_deflection_limits() const;
  void ground_massless_nodes();
  void apply_mass_scaling();
  void build_force_providers();
  void build_gather_table();

  // The stages of a cycle (stages.cpp), in the order of Simulation::step().
  bool deflection_limits_on() const { return discretes && discretes->has_limits(); }
  void begin_cycle();
  void prescribed_motion();
  void advance_dofs();
  void advance_velocities();
  void apply_deflection_limits();
  void work_and_positions();
  void rigid_bodies();
  void compute_forces();
  void scale_masses();
  void assemble();
  void add_assembled_forces();
  void next_step();
  void check_dtmin() const;
  void force_pass();  // compute_forces ... check_dtmin: the force pass at the current state

  ForceInput force_input() const;
  void work_and_position(const double g[3], double dt, double dt_avg, int k, double vp, double vn, double& w);
  double raise_mass_scaling(SolidBatch& B);  // DT2MS < 0 during the run; see the definition
  void check_step(double dt, int32_t solid, int32_t discrete) const;
  Energies energies() const;
};

}  // namespace neckdyn
