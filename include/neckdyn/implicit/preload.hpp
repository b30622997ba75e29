// The preload phase before the transient (*CONTROL_DYNAMIC_RELAXATION; docs/theory.md, "Dynamic
// relaxation" and "Implicit statics"): IDRFLG = 1, explicit dynamic relaxation on the
// Simulation's own cycle until the kinetic energy has fallen to DRTOL of its peak; IDRFLG = 5,
// the implicit static solve (static_solve.hpp); then the transient from that state at t = 0.
// *CONTROL_IMPLICIT_GENERAL IMFLAG = 1: the whole analysis is the static solve to ENDTIM.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "neckdyn/model/model.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

// A load curve: the curve of a body load or a prescribed motion (nodes or rigid bodies), the
// curves on which SIDR acts.
std::vector<bool> load_curves(const Model& m);

// The model's curves in the preload phase (preload = true: load curves with SIDR = 0 zeroed) or
// in the transient (load curves with SIDR = 1 zeroed).
std::vector<Curve> phase_curves(const Model& m, bool preload);

// LS-DYNA's rule: IDRFLG = 1, or a load curve with SIDR = 1 or 2 and IDRFLG != -999.
bool preload_requested(const Model& m);

struct PreloadOptions {
  bool quiet = false;
  std::string csv;  // convergence history (docs/outputs.md, preload.csv); "" for none
  int64_t max_cycles = 10000000;  // without DRTERM: a phase that does not converge stops here
};

struct PreloadResult {
  bool ran = false, converged = false;
  int64_t cycles = 0;      // dynamic relaxation
  int iterations = 0;      // implicit statics: Newton iterations
  double time = 0.0;   // pseudo-time reached
  double ratio = 0.0;  // kinetic energy / its peak at the last check
  double wall = 0.0;   // seconds
};

// Runs the phase the model asks for (nothing when none) and restarts `sim` for the transient
// from its end state. Throws SolverError on a numerical failure or when the phase has not
// converged within max_cycles (no DRTERM); the history written so far is kept.
PreloadResult run_preload(Simulation& sim, const PreloadOptions& options = {});

}  // namespace neckdyn
