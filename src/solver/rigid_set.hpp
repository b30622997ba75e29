// The model's rigid bodies (*MAT_RIGID parts, merged by *CONSTRAINED_RIGID_BODIES, with
// *CONSTRAINED_EXTRA_NODES, and *CONSTRAINED_NODAL_RIGID_BODY node sets): membership of nodes,
// mass properties, and one explicit step per body with the kernels of include/neckdyn/rigid.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "neckdyn/model/model.hpp"
#include "neckdyn/rigid/rigid_body.hpp"

namespace neckdyn {

// A damping discrete element with at least one end on a rigid body, as the semi-implicit body
// step sees it (RigidSet::step, DiscreteSet::correct_implicit_damping): its elongation rate is
// sum over its ends of g . V, V = [v; w] of the end's body about its centre (g = -+[n, r x n]),
// or g[0..2] . v of the end's node when that end is on no body.
struct DampingLink {
  int32_t element = -1;
  double c = 0, dl = 0;        // damping (force per rate, scaled), length change of the pass
  int body[2] = {-1, -1};      // body of each end, -1: a node
  int32_t node[2] = {-1, -1};
  double g[2][6] = {};
};

class RigidSet {
 public:
  // X: reference coordinates (3 per node). node_mass: lumped nodal masses from deformable
  // elements and *ELEMENT_MASS; the masses of nodes that belong to a body are moved into the body
  // (set to zero in node_mass) and the body's effective translational mass at each of its nodes
  // is written back for the time step of discrete elements attached there.
  RigidSet(const Model& model, const std::vector<double>& X, std::vector<double>& node_mass);

  int size() const { return static_cast<int>(bodies_.size()); }
  bool empty() const { return bodies_.empty(); }
  // Body of node i, -1 if the node is not on a rigid body.
  int32_t body_of(int32_t node) const { return node_body_[node]; }
  int64_t id(int b) const { return ids_[b]; }          // part id or nodal rigid body PID
  const std::string& name(int b) const { return names_[b]; }
  double mass(int b) const { return bodies_[b].m; }
  int first_part(int b) const { return parts_[b]; }  // -1 for nodal rigid bodies

  // One step of every body: forces f (3 per node, element forces on the body's nodes) at t^n,
  // body-load acceleration g(t^n), prescribed motion from the model's curves. Updates the bodies
  // to n+1/2, n+1, places their nodes in x and gives them the velocities of n+1/2 in v.
  // Returns the external work of the step (body load and prescription reactions).
  // `moments`: extra moments on the bodies (from joints), one per body, or null.
  // Semi-implicit damping input: the coupled damping matrix of the discrete elements on the
  // bodies (DiscreteSet::coupled_damping, (6 nb)^2), the elements themselves (for their ends on
  // deformable nodes), and the nodes' velocities of the previous half step (v holds the new ones).
  struct ImplicitDamping {
    const std::vector<double>* bodies = nullptr;
    const std::vector<DampingLink>* links = nullptr;
    const double* v_prev = nullptr;
  };
  // `damping`: null for the plain explicit step. Else the damping of the bodies free of
  // constraints and prescribed motion (free_body) is integrated semi-implicitly: their velocity
  // changes solve (M + dt_avg C) dV = dt_avg (F - C_driven dV_driven), coupled through the
  // elements between them, and each is given F - (C dV), the damping force at the end of the
  // step (DiscreteSet::correct_implicit_damping then books that force in the elements' energy;
  // docs/theory.md, "Damping on rigid bodies").
  double step(const Model& model, const double* f, const double g[3], double t, double dt, double dt_avg,
              double* x, double* v, const std::vector<Eigen::Vector3d>* moments = nullptr,
              const ImplicitDamping* damping = nullptr);

  // No *MAT_RIGID CMO constraint and no *BOUNDARY_PRESCRIBED_MOTION_RIGID on body b, positive
  // mass and principal inertias: its damping may be integrated semi-implicitly.
  bool free_body(int b) const;

  // Places the bodies' nodes at their current state (positions and velocities).
  void place(double* x, double* v) const;

  // The preload phase: velocities times `factor` (0: at rest; prescribed displacements are then
  // measured from the current state), the nodes placed at the new velocities.
  void scale_velocities(double factor, double* x, double* v);

  // Static solves (src/solver/static_problem.cpp): the dofs of body b held by *MAT_RIGID CMO or
  // a prescribed motion (in order x, y, z, rx, ry, rz); the resultant force and moment about the
  // centre of the forces f on its nodes, its weight -m g and the joint moments; its nodes; a new
  // pose (centre, rotation R of the principal axes), its nodes placed there at rest.
  std::array<bool, 6> held_dofs(int b) const;
  void wrench(int b, const double* f, const double* x, const double g[3], const std::vector<Eigen::Vector3d>* moments,
              Eigen::Vector3d& F, Eigen::Vector3d& M) const;
  const std::vector<int32_t>& nodes(int b) const { return nodes_[b]; }
  void set_pose(int b, const Eigen::Vector3d& centre, const Eigen::Matrix3d& R, double* x, double* v);

  // Kinetic energy of all bodies (half-step velocities).
  double kinetic_energy() const;

  // Kinetic energy at t^n+1 and the external work of the second half of the last step, estimated
  // from the forces f^n+1 on the bodies' nodes the way Simulation does for nodes:
  // v^n+1 = v^n+1/2 + dt/2 F/m, L^n+1 = L^n+1/2 + dt/2 M for free dofs; prescribed and
  // constrained dofs are taken as unaccelerated, their reaction cancelling the applied load.
  void end_of_step(const Model& model, const double* f, const double* x, const double g[3], double t,
                   double dt, double& kinetic, double& half_work,
                   const std::vector<Eigen::Vector3d>* moments = nullptr) const;

  const rigid::RigidState& state(int b) const { return states_[b]; }
  const rigid::RigidBody& body(int b) const { return bodies_[b]; }
  Eigen::Vector3d acceleration(int b) const { return accel_[b]; }
  Eigen::Vector3d angular_acceleration(int b) const { return alpha_[b]; }
  // Force and moment that the prescribed motion / CMO constraints applied in the last step
  // (m dv/dt_avg - F, dL/dt_avg - M): the reaction of the support, e.g. a bone driven by a curve.
  Eigen::Vector3d reaction_force(int b) const { return reaction_f_[b]; }
  Eigen::Vector3d reaction_moment(int b) const { return reaction_m_[b]; }

 private:
  // The set-up steps of the constructor, in order (Build: what they hand on).
  struct Build;
  void name_bodies(Build& b);
  void claim(const Model& model, int32_t node, int body, const SourceLoc& loc);
  void collect_element_points(Build& b);
  void collect_shell_points(Build& b);
  void collect_node_points(Build& b, const std::vector<double>& node_mass);
  void make_bodies(Build& b);
  int body_by_id(const Build& b, int64_t id) const;
  void set_initial_states(Build& b);
  void to_body_coordinates(const std::vector<double>& X, std::vector<double>& node_mass);
  void collect_constraints(const Build& b);

  void place_body(int b, double* x, double* v) const;  // nodes of body b at its state

  std::vector<rigid::RigidBody> bodies_;
  std::vector<rigid::RigidState> states_;
  std::vector<int64_t> ids_;
  std::vector<std::string> names_;
  std::vector<int> parts_;
  std::vector<int32_t> node_body_;
  std::vector<std::vector<int32_t>> nodes_;             // [body] node indices
  std::vector<std::vector<Eigen::Vector3d>> r_body_;    // [body] body coordinates of the nodes
  std::vector<std::vector<int>> prescribed_;            // [body] indices into model.prescribed_rigid
  std::vector<Eigen::Vector3d> accel_, alpha_, reaction_f_, reaction_m_;
  std::vector<std::array<bool, 6>> constrained_;  // [body] dofs held by *MAT_RIGID CMO = 1
  std::vector<double> base_;  // [prescribed_rigid] displacement at activation (NaN before)
};

}  // namespace neckdyn
