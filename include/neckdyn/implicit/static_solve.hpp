// The implicit static solve (docs/theory.md, "Implicit statics"): Newton-Raphson with line
// search on a StaticProblem, the tangent from finite differences of the force pass (columns
// grouped by a distance-2 colouring of the dof owners), sparse direct solves by CHOLMOD
// (supernodal LL^T; simplicial LDL^T when the tangent is not positive definite), the load
// ramped over pseudo-time with automatic step control.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "neckdyn/model/preload.hpp"
#include "neckdyn/solver/simulation.hpp"

namespace neckdyn {

struct StaticSolveOptions {
  double t_end = 1.0;  // pseudo-time of the end of the phase
  bool quiet = false;
  std::FILE* csv = nullptr;  // one row per Newton iteration (docs/outputs.md, preload.csv)
};

struct NewtonIteration {
  int step = 0, iteration = 0;
  double time = 0.0;
  double residual = 0.0;      // |r| after the iteration
  double residual_ratio = 0;  // |r| / |r_0| of the step
  double displacement_ratio = 0, energy_ratio = 0, line_search = 1.0;
  bool ldlt = false;          // the tangent was not positive definite: LDL^T
};

struct StaticSolveResult {
  int steps = 0, iterations = 0, tangents = 0, force_passes = 0;
  int unknowns = 0;
  int64_t nonzeros = 0;        // of the tangent's upper triangle
  double factor_nonzeros = 0;  // of the Cholesky factor L (CHOLMOD lnz)
  double factor_flops = 0;     // of one factorization
  double factor_memory = 0;    // CHOLMOD's peak memory, bytes
  int colours = 0;             // force passes per tangent
  double wall = 0.0, tangent_wall = 0.0, factor_wall = 0.0;
  std::vector<NewtonIteration> history;
};

// Solves for equilibrium from pseudo-time 0 to options.t_end with the Simulation's current
// curves and leaves the equilibrium as its state (time t_end, at rest). Throws SolverError on a
// singular tangent (naming the dof) or when a step does not converge within ILIMIT x MAXREF
// iterations (and, with IAUTO = 1, not at DTMIN either); the history is in the CSV as far as it
// went.
StaticSolveResult solve_static(Simulation& sim, const ControlImplicit& controls, const StaticSolveOptions& options);

// The check of the coloured tangent (tests): at the Simulation's state and pseudo-time t, the
// largest |K_coloured - K_central| over all entries, relative to the largest |K_central|, where
// K_central is formed column by column by central differences with no colouring (every row
// read, the rigid-body rows of node columns included).
double tangent_check(Simulation& sim, const ControlImplicit& controls, double t);

}  // namespace neckdyn
