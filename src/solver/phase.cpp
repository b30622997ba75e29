// The operations of the preload phase on a Simulation (src/implicit drives them; docs/theory.md,
// "Dynamic relaxation"): the curves of a phase, the step factor, the velocity damping, the
// kinetic energy and the restart of the transient from the preloaded state.
#include <algorithm>
#include <cmath>
#include <limits>

#include "simulation_impl.hpp"

namespace neckdyn {

void Simulation::set_curves(const std::vector<Curve>& curves) {
  Impl& s = *impl_;
  if (curves.size() != s.model.curves.size())
    throw std::invalid_argument("Simulation::set_curves: the curve count differs from the model's");
  // Element-wise assignment: the providers keep pointers to the curves, which stay valid.
  for (size_t i = 0; i < curves.size(); ++i) s.model.curves[i] = curves[i];
}

void Simulation::set_time_step_factor(double tssfac) {
  Impl& s = *impl_;
  s.model.timestep.tssfac = tssfac;
  if (!std::isfinite(s.step_limit.dt)) return;  // DTINIT sets the step
  double dt = tssfac * s.step_limit.dt;
  if (s.clock.cycle == 0) {
    if (s.model.timestep.dtinit > 0.0) dt = std::min(dt, s.model.timestep.dtinit);
    s.dt0 = dt;
  }
  s.clock.dt_half_next = dt;
}

void Simulation::damp_velocities(double factor) {
  Impl& s = *impl_;
  const int n3 = 3 * s.nn;
  for (int k = 0; k < n3; ++k)
    if (s.dof_kind[k] == kFree) s.v_half[k] *= factor;
  if (s.rigids) s.rigids->scale_velocities(factor, s.x.data(), s.v_half.data());
  s.v_now_cycle = -1;
}

double Simulation::half_step_kinetic_energy() const {
  const Impl& s = *impl_;
  double ke = 0.0;
  for (int i = 0; i < s.nn; ++i) {
    if (s.dof_kind[3 * i] == kRigid) continue;  // counted with its body
    const double* v = &s.v_half[3 * i];
    ke += 0.5 * s.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  if (s.rigids) ke += s.rigids->kinetic_energy();
  return ke;
}

void Simulation::restart_at_rest() {
  Impl& s = *impl_;
  s.clock = StepClock{};
  std::fill(s.v_half.begin(), s.v_half.end(), 0.0);
  std::fill(s.v_prev.begin(), s.v_prev.end(), 0.0);
  std::fill(s.pm_base.begin(), s.pm_base.end(), std::numeric_limits<double>::quiet_NaN());
  if (s.rigids) s.rigids->scale_velocities(0.0, s.x.data(), s.v_half.data());
  s.v_now_cycle = -1;
  s.peaks_cycle = -1;
  s.external_work = 0.0;
  s.dissipated = 0.0;
  s.dt0 = 0.0;
  s.force_pass();
  s.initial_total = s.energies().total;
}

}  // namespace neckdyn
