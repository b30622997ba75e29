// The preload phase's controls (*CONTROL_DYNAMIC_RELAXATION, *CONTROL_IMPLICIT_GENERAL,
// *CONTROL_IMPLICIT_SOLUTION, *CONTROL_IMPLICIT_AUTO), as plain data: what the deck
// says, checked by the reader (src/deck/keywords_implicit.cpp); run by src/implicit before the
// transient. Card layout and defaults: docs/keywords.md.
#pragma once

#include <string>

namespace neckdyn {

struct ControlDynamicRelaxation {
  int nrcyck = 250;      // cycles between convergence checks
  double drtol = 1e-3;   // kinetic energy / its peak at which the phase has converged
  double drfctr = 0.995; // factor on the velocities every cycle
  double drterm = 0.0;   // pseudo-time at which the phase ends unconverged; 0: none (infinity)
  double tssfdr = 0.0;   // TSSFAC of the phase; 0: the transient's TSSFAC
  int irelal = 0;        // automatic control (Papadrakakis): only 0 is read
  double edttl = 0.04;   // tolerance of the automatic control (read; used only with IRELAL = 1)
  int idrflg = 0;        // 0 off, 1 explicit dynamic relaxation, 5 implicit statics, -999 never
  bool given = false;
  std::string file;      // where the card is, for messages
  int line = 0;
};

// The implicit static solve (IDRFLG = 5, or IMFLAG = 1 for the whole analysis).
struct ControlImplicit {
  int imflag = 0;        // *CONTROL_IMPLICIT_GENERAL: 0 explicit, 1 implicit statics
  double dt0 = 0.0;      // first load step (pseudo-time); 0: the whole phase in one step
  int nsolvr = 12;       // *CONTROL_IMPLICIT_SOLUTION: 1 linear (one iteration), else Newton
  int ilimit = 11, maxref = 15;  // at most ILIMIT x MAXREF Newton iterations per step
  double dctol = 1e-3, ectol = 1e-2, rctol = 1e10, lstol = 0.9, abstol = 1e-10;
  int iauto = 0;         // *CONTROL_IMPLICIT_AUTO: 1 adapt the step to the iteration count
  int iteopt = 11, itewin = 5;
  double dtmin = 0.0, dtmax = 0.0;  // 0: DT0 / 1000 and the phase length
  std::string file;      // the *CONTROL_IMPLICIT_GENERAL card, for messages
  int line = 0;
};

}  // namespace neckdyn
