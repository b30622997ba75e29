// The solver's force providers: solid batches, discrete elements, 6-DOF joints.
#include "force_providers.hpp"

#include <cmath>

#include <fmt/format.h>

#include "neckdyn/errors.hpp"

namespace neckdyn {

StepLimit SolidBatchForces::finish(const ForceInput& in) {
  const Model& model = *in.model;
  const SolidPassResult r = B_->end_pass();
  if (r.failed >= 0) {
    const ElementFailure f{index_, r.failed, B_->model_element(r.failed),
                           r.failed_nan ? ElementFailureKind::NonFiniteStress : ElementFailureKind::NegativeVolume};
    const SolidElement& el = model.solids[f.solid];
    throw SolverError(fmt::format("{} in solid element {} (part {}) at t = {:.6g}, cycle {}", to_string(f.kind),
                                  el.id, model.parts[el.part].id, in.t, in.cycle),
                      f);
  }
  return {r.dt_min, r.dt_elem >= 0 ? B_->model_element(r.dt_elem) : -1, -1};
}

void DiscreteForces::compute(const ForceInput& in) {
  dt_ = D_->compute(in.x, in.v, in.t, in.dt_hist, *in.mass, elem_);
}

StepLimit DiscreteForces::finish(const ForceInput& in) {
  const Model& model = *in.model;
  const double* fd = D_->forces();
  for (int e = 0; e < D_->size(); ++e)
    if (!std::isfinite(fd[6 * e]) || !std::isfinite(fd[6 * e + 1]) || !std::isfinite(fd[6 * e + 2])) {
      const DiscreteElement& el = model.discretes[e];
      throw SolverError(fmt::format("non-finite force (NaN) in discrete element {} (part {}) at t = {:.6g}, cycle {}",
                                    el.id, model.parts[el.part].id, in.t, in.cycle));
    }
  return {dt_, -1, elem_};
}

void JointForces::compute(const ForceInput& in) {
  for (Eigen::Vector3d& m : *moments_) m.setZero();
  int32_t elem = -1;
  dt_ = J_->compute(in.x, in.v, *rigids_, *moments_, elem);
}

StepLimit JointForces::finish(const ForceInput& in) {
  const Model& model = *in.model;
  const double* fj = J_->forces();
  for (int e = 0; e < J_->size(); ++e)
    for (int c = 0; c < 6; ++c)
      if (!std::isfinite(fj[6 * e + c])) {
        const BeamElement& el = model.beams[e];
        throw SolverError(fmt::format("non-finite force (NaN) in 6-DOF joint {} (part {}) at t = {:.6g}, cycle {}",
                                      el.id, model.parts[el.part].id, in.t, in.cycle));
      }
  return {dt_, -1, -1};
}

void JointForces::add_to(double* f) const {
  const double* fj = J_->forces();
  for (int e = 0; e < J_->size(); ++e)
    for (int k = 0; k < 2; ++k)
      for (int c = 0; c < 3; ++c) f[3 * J_->node(e, k) + c] += fj[6 * e + 3 * k + c];
}

}  // namespace neckdyn
