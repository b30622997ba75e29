// The model's 2-node discrete elements (*ELEMENT_DISCRETE) as one batch of plain arrays: the
// laws of include/neckdyn/materials/discrete.hpp applied along each element's axis.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neckdyn/materials/discrete.hpp"
#include "neckdyn/model/model.hpp"
#include "rigid_set.hpp"

namespace neckdyn {

class DiscreteSet {
 public:
  // Builds the laws from the model's materials (curves point into `model`, which must outlive
  // this object). X: reference coordinates, 3 per node. Throws SetupError on unusable input.
  DiscreteSet(const Model& model, const std::vector<double>& X);

  int size() const { return static_cast<int>(n1_.size()); }
  int32_t node(int e, int k) const { return k == 0 ? n1_[e] : n2_[e]; }

  // Forces at positions x, velocities v (3 per node), time t; advances the laws' history.
  // Returns the smallest stable step (without TSSFAC) from the nodal masses `mass`.
  // Besides each element's own limit, the elements meeting at one mass are summed: a node (or a
  // rigid body, see set_groups) carrying many springs and dampers is limited by their total
  // stiffness and damping on its (smallest effective) mass.
  double compute(const double* x, const double* v, double t, double dt, const std::vector<double>& mass,
                 int32_t& dt_elem);

  // Rigid bodies: the elements attached to one body are combined into the body's 6 x 6 stiffness
  // and damping matrices (J^T k J with J = [n, r x n] at each attachment) and limited by their
  // largest eigenvalue on the body's mass and inertia. Null: no rigid bodies.
  void set_rigid_bodies(const class RigidSet* rigids);

  // Bodies whose damping is integrated semi-implicitly by the rigid-body step (RigidSet::step
  // with coupled_damping()): their time step counts the stiffness only, since the damping part is
  // then stable for any step (docs/theory.md, "Damping on rigid bodies"). [body] 1 = implicit.
  void set_implicit_bodies(std::vector<uint8_t> implicit) { implicit_ = std::move(implicit); }
  // With implicit bodies set: the damping of the last compute() coupling the bodies, for the
  // semi-implicit rigid-body step. coupled_damping() is the dense (6 nb) x (6 nb) matrix C
  // (row-major, body velocities [v; w] about each centre, global axes) with
  // C = sum_e c_e g_e g_e^T over the body ends; damping_links() the elements with a body end.
  const std::vector<double>& coupled_damping() const { return coupled_c_; }
  const std::vector<DampingLink>& damping_links() const { return links_; }
  // After the semi-implicit body step: each damping element's force of the last compute() is
  // raised by its c times the rate change the step gave it (c g . dV: the force the bodies
  // were actually given), and its energy increment of that compute() redone with that force,
  // so that the dampers' internal energy is the work the bodies lost to them. v, v_prev: node
  // velocities of n+1/2 and n-1/2 (for deformable ends).
  void correct_implicit_damping(const class RigidSet& rigids, double dt_avg, const double* v, const double* v_prev);

  // *SECTION_DISCRETE CDL/TDL: for every element whose deflection at t^n+1 (x + dt v) would pass
  // its limit while its ends still separate (tension) or approach (compression), the relative
  // axial velocity is cut to what brings the ends exactly to the limit, conserving momentum:
  // at the limit the two ends move as one along the axis.
  // Returns the kinetic energy this removes (dissipated by the stop).
  double apply_deflection_limits(const double* x, double* v, double dt, const std::vector<double>& mass) const;
  bool has_limits() const { return !limited_.empty(); }

  // Forces of the last compute() on the two nodes: [e][2][3].
  const double* forces() const { return force_.data(); }

  double energy(int e) const { return energy_[e]; }  // work done on the element so far
  double length(int e) const { return length_[e]; }
  double rate(int e) const { return rate_[e]; }
  double force(int e) const { return axial_[e]; }       // scaled axial force, > 0 tension
  double activation(int e) const { return activation_[e]; }

 private:
  std::vector<discrete::DiscreteParams> law_;
  std::vector<discrete::DiscreteState> state_;
  std::vector<int32_t> n1_, n2_;
  std::vector<double> length0_, scale_, offset_;
  const class RigidSet* rigids_ = nullptr;
  std::vector<double> sum_k_, sum_c_;             // per deformable node: summed stiffness, damping
  std::vector<int32_t> free_ends_;                // the deformable nodes that are element ends,
                                                  // ascending (the only nonzero sum_k_, sum_c_)
  void find_free_ends();                          // free_ends_ for the present rigids_
  std::vector<std::array<double, 21>> body_k_, body_c_;  // per body: packed upper 6 x 6
  std::vector<uint8_t> implicit_;                        // [body] damping integrated implicitly
  std::vector<double> coupled_c_;                        // (6 nb)^2, see coupled_damping()
  std::vector<DampingLink> links_;                      // see damping_links()
  std::vector<int> limited_;                 // elements with a deflection limit
  std::vector<double> cdl_, tdl_;            // [e] limits (0: none)
  std::vector<double> force_, energy_, length_, rate_, axial_, activation_;
};

}  // namespace neckdyn
