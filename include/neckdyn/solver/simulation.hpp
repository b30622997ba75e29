// The explicit central-difference simulation: Model -> flat state arrays + element batches ->
// one cycle at a time. Cycle order: docs/theory.md, "The cycle".
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/errors.hpp"
#include "neckdyn/model/model.hpp"

namespace neckdyn {

class ContactSet;  // include/neckdyn/contact/contact_set.hpp

struct Energies {
  double kinetic = 0, internal = 0, hourglass = 0, damping = 0, external_work = 0;
  double sliding = 0;       // contact: work of the contact forces (penalty and friction)
  double friction = 0;      // of which dissipated by friction
  double total = 0;         // kinetic + internal + hourglass + damping + sliding
  double energy_error = 0;  // (total - initial total - external work) / reference, see theory.md
};

struct SimulationOptions {
  int threads = 0;  // 0: OpenMP default
  // Damping of discrete elements on free rigid bodies integrated semi-implicitly (stable for any
  // step; docs/theory.md, "Damping on rigid bodies"). false: fully explicit, as LS-DYNA.
  bool implicit_body_damping = true;
};

class Simulation {
 public:
  Simulation(const Model& model, const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances one cycle: t^n -> t^n+1. Throws SolverError on numerical failure.
  void step();
  bool finished() const;  // ENDTIM or ENDCYC reached

  const Model& model() const;
  double time() const;
  double dt() const;  // the step last taken
  int64_t cycle() const;
  Energies energies() const;
  double added_mass() const;   // mass added by DT2MS < 0
  double total_mass() const;   // physical mass (without added mass)
  double initial_dt() const;   // TSSFAC * smallest element step at t = 0 (after mass scaling)
  int32_t initial_dt_element() const;  // Model::solids index of that element, -1 if none

  // Node state, 3 doubles per node in Model node order.
  const std::vector<double>& x() const;  // current coordinates
  const std::vector<double>& v() const;  // velocities at the current time (averaged)
  const std::vector<double>& a() const;  // accelerations at the current time
  const std::vector<double>& mass() const;  // lumped nodal mass incl. added mass

  // Element results of the last force pass, by Model::solids index.
  struct ElementResult {
    Sym6 stress{};
    double max_principal_strain = 0;
    double energy_density = 0;  // internal energy per reference volume
    double volume0 = 0;
  };
  ElementResult element_result(int32_t solid) const;
  // The two numbers the outputs track every cycle (the same as element_result's), without the
  // stress, for every solid (by Model::solids index; zero for rigid-body solids): formed once
  // per cycle and shared by the callers of that cycle.
  struct ElementPeak {
    double max_principal_strain = 0;
    double energy_density = 0;
  };
  const std::vector<ElementPeak>& element_peaks() const;

  // Discrete elements, by Model::discretes index.
  struct DiscreteResult {
    double length = 0, velocity = 0, force = 0, activation = 0, energy = 0;
  };
  DiscreteResult discrete_result(int32_t i) const;
  int32_t initial_dt_discrete() const;  // Model::discretes index limiting the first step, -1 if none

  // 6-DOF joints (*ELEMENT_BEAM ELFORM 6), by Model::beams index: displacements and rotations in
  // the current local axes (r, s, t), and the element's resultant forces and moments.
  struct JointResult {
    std::array<double, 6> dof{}, resultant{};
    double energy = 0;
  };
  JointResult joint_result(int32_t i) const;

  // Rigid bodies (parts with *MAT_RIGID, merged, and nodal rigid bodies), in set-up order.
  struct RigidBodyResult {
    int64_t id = 0;           // lead part id, or the nodal rigid body's PID
    double mass = 0;
    double x[3] = {0, 0, 0};  // centre of mass (t^n)
    double v[3] = {0, 0, 0};  // centre velocity (t^n-1/2)
    double a[3] = {0, 0, 0};  // acceleration of the last step
    double w[3] = {0, 0, 0};  // angular velocity, global (t^n-1/2)
    double alpha[3] = {0, 0, 0};
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // rotation from the reference, row-major
    double reaction_force[3] = {0, 0, 0};   // applied by prescribed motion / constraints, last step
    double reaction_moment[3] = {0, 0, 0};
  };
  // The contact interfaces (results, notes of initial penetrations); null when there are none.
  const ContactSet* contacts() const;
  int rigid_body_count() const;
  RigidBodyResult rigid_body_result(int b) const;
  // The rigid body (index for rigid_body_result) that node i belongs to, -1 when it is on none.
  int rigid_body_of_node(int32_t node) const;

  // Per-part sums, by Model::parts index.
  struct PartResult {
    double internal = 0, kinetic = 0, hourglass = 0, mass = 0;
  };
  std::vector<PartResult> part_results() const;

  // The preload phase (src/implicit; docs/theory.md, "Dynamic relaxation"), src/solver/phase.cpp.
  // The curves of the phase that follows: the points and factors of every curve replaced by
  // those of `curves` (the model's curves, same count and order; load curves zeroed where
  // SIDR says they do not act).
  void set_curves(const std::vector<Curve>& curves);
  void set_time_step_factor(double tssfac);  // TSSFAC of the following steps
  // Velocities v^n+1/2 of the free dofs and of the rigid bodies times `factor` (DRFCTR).
  void damp_velocities(double factor);
  // Kinetic energy of the half-step velocities v^n-1/2 (deformable nodes and rigid bodies): the
  // convergence measure of dynamic relaxation.
  double half_step_kinetic_energy() const;
  // The transient starts from the current state: time and cycle 0, every velocity and the
  // external work zero, prescribed displacements measured from here; stresses, material
  // history and positions kept; then the force pass at t = 0 with the current curves.
  void restart_at_rest();

 private:
  friend class StaticProblem;  // src/solver/static_problem.cpp: the state as a static problem
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace neckdyn
