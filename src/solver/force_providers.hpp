// The solver's force providers (include/neckdyn/loads/force_provider.hpp): one per solid batch,
// the discrete elements, the 6-DOF joints. Each keeps the arrays and the summation order of the
// set it wraps.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "neckdyn/elements/solid_batch.hpp"
#include "neckdyn/loads/force_provider.hpp"

#include "discrete_set.hpp"
#include "joint_set.hpp"
#include "rigid_set.hpp"

namespace neckdyn {

// One solid batch: its force groups are the work units of the element pass; its rows are the
// force groups' node rows (group order). finish() closes the pass and stops the run on a
// negative volume or a non-finite stress (SolverError with the ElementFailure).
class SolidBatchForces final : public ForceProvider {
 public:
  // index: the batch's index in the solver's batch list (ElementFailure::batch).
  SolidBatchForces(SolidBatch& batch, int32_t index) : B_(&batch), index_(index) {}
  SolidBatch& batch() const { return *B_; }

  Route route() const override { return Route::Rows; }
  void begin(const ForceInput& in) override { B_->begin_pass(in.dt_hist); }
  int work_units() const override { return B_->work_units(); }
  void compute_unit(const ForceInput& in, int u) override { B_->compute_unit(in.x, in.v, in.dt_hist, u); }
  StepLimit finish(const ForceInput& in) override;
  int64_t row_count() const override { return B_->force_rows(); }
  int32_t row_node(int64_t r) const override { return B_->force_row_node(static_cast<int>(r)); }
  const double* row(int64_t r) const override { return B_->force_row(static_cast<int>(r)); }

 private:
  SolidBatch* B_;
  int32_t index_;
};

// The discrete elements: computed whole (beside the solid units in the element pass); two rows
// per element, its two ends (element order).
class DiscreteForces final : public ForceProvider {
 public:
  explicit DiscreteForces(DiscreteSet& set) : D_(&set) {}

  Route route() const override { return Route::Rows; }
  void compute(const ForceInput& in) override;
  StepLimit finish(const ForceInput& in) override;
  int64_t row_count() const override { return 2 * static_cast<int64_t>(D_->size()); }
  int32_t row_node(int64_t r) const override { return D_->node(static_cast<int>(r / 2), static_cast<int>(r % 2)); }
  const double* row(int64_t r) const override { return D_->forces() + r * 3; }

 private:
  DiscreteSet* D_;
  double dt_ = 0.0;
  int32_t elem_ = -1;
};

// The 6-DOF joints between rigid bodies: node forces added to the assembled forces (joint
// order), moments to the bodies (moments, by rigid body).
class JointForces final : public ForceProvider {
 public:
  JointForces(JointSet& set, const RigidSet& rigids, std::vector<Eigen::Vector3d>& moments)
      : J_(&set), rigids_(&rigids), moments_(&moments) {}

  Route route() const override { return Route::Assembled; }
  void compute(const ForceInput& in) override;
  StepLimit finish(const ForceInput& in) override;
  void add_to(double* f) const override;

 private:
  JointSet* J_;
  const RigidSet* rigids_;
  std::vector<Eigen::Vector3d>* moments_;
  double dt_ = 0.0;
};

}  // namespace neckdyn
