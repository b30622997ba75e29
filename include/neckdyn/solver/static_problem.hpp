// The static equilibrium problem of a Simulation (docs/theory.md, "Implicit statics"): the
// unknowns are the free dofs of the deformable nodes and the free dofs of the rigid bodies
// (translation of the centre, rotation vector applied on the left of the rotation); SPC,
// prescribed and rigid-body-constrained dofs are held where they are (eliminated). The
// residual is the net force on each unknown from the Simulation's own force pass (every
// provider: elements, discrete elements, body loads, joints), with the velocities zero and the
// viscoelastic (Prony) terms in their relaxed, long-term state.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

class StaticProblem {
 public:
  // The base configuration is the Simulation's current state. The element history is saved
  // and put back by commit().
  explicit StaticProblem(Simulation& sim);
  ~StaticProblem();
  StaticProblem(const StaticProblem&) = delete;
  StaticProblem& operator=(const StaticProblem&) = delete;

  int size() const;  // unknowns
  // The owners of the unknowns: each deformable node with a free dof, each rigid body with a
  // free dof; owner o holds the unknowns owner_dofs(o) (its components in owner_component).
  int owner_count() const;
  const std::vector<int>& owner_dofs(int o) const;
  // The owners that owner o shares an element, a discrete element or a joint with (o itself
  // included, sorted): the structure of the tangent by owners.
  const std::vector<int>& owner_neighbours(int o) const;
  bool owner_is_body(int o) const;  // a rigid body (else a node)
  bool is_rotation(int j) const;  // unknown j is a rigid-body rotation (else a length)
  std::string dof_name(int j) const;  // e.g. "node 1234 z", "rigid body 3 (C3) rotation y"
  double length_scale() const;        // the size of the model (bounding-box diagonal)

  // The net generalized forces r (0 at equilibrium) at base + u at pseudo-time t (the curves at
  // t). Throws SolverError when the force pass fails (an inverted element, NaN).
  void residual(const Eigen::VectorXd& u, double t, Eigen::VectorXd& r);
  // The norm of the external load on the unknowns at t (the body loads on the free dofs and
  // bodies): the reference of the residual tolerances.
  double load_norm(double t);
  // base + u becomes the base (the next load step starts there).
  void rebase(const Eigen::VectorXd& u);
  // Makes the base the Simulation's state: the element history as saved at construction, then
  // one force pass at the new positions at pseudo-time t (energies from the saved state).
  void commit(double t);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace neckdyn
