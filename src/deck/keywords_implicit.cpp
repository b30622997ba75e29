// Keyword handlers of the preload phase and the implicit static solve:
// *CONTROL_DYNAMIC_RELAXATION, *CONTROL_IMPLICIT_GENERAL, *CONTROL_IMPLICIT_SOLUTION (card 1),
// *CONTROL_IMPLICIT_AUTO (card 1). Card layouts and defaults as in LS-DYNA (docs/keywords.md);
// the phase itself runs in src/implicit.
#include <fmt/format.h>

#include "handlers.hpp"

namespace neckdyn::deck {

namespace {

// A field where blank and 0 both mean the LS-DYNA default.
double or_default(const Card& c, const char* field, double def) {
  const double v = c.real(field);
  return c.blank(field) || v == 0.0 ? def : v;
}

void read_control_dynamic_relaxation(CardReader& r, DeckState& s) {
  static const CardSpec card1{I("NRCYCK").in(Range::non_negative()), F("DRTOL").in(Range::non_negative()),
                              F("DRFCTR").in(Range::closed(0.0, 1.0)), F("DRTERM").in(Range::non_negative()),
                              F("TSSFDR").in(Range::non_negative()), I("IRELAL").in(Range::closed(0, 1)),
                              F("EDTTL").in(Range::non_negative()), I("IDRFLG")};
  static const CardSpec card2{I("DRPSET").in(Range::non_negative())};
  const Card c = r.next(card1);
  bool bad = !c.ok();
  if (r.has_data()) {
    const Card c2 = r.next(card2, false);
    if (c2.ok() && reject_nonzero(r, c2, "DRPSET", "a part set for the convergence check (IDRFLG = 3, -3, 6) is not "
                                                   "available: the check covers the whole model"))
      bad = true;
  }
  r.expect_end();
  if (bad) return;
  const int64_t idrflg = c.integer("IDRFLG");
  if (idrflg != 0 && idrflg != 1 && idrflg != 5 && idrflg != -999) {
    r.error(c.where("IDRFLG"), "IDRFLG",
            fmt::format("IDRFLG {} is not supported (supported: 0 off, 1 dynamic relaxation, 5 implicit statics, "
                        "-999 never, not even for curves with SIDR = 1)", idrflg));
    return;
  }
  if (reject_nonzero(r, c, "IRELAL", "the automatic control of dynamic relaxation is not available; DRFCTR "
                                     "sets the damping"))
    return;
  ControlDynamicRelaxation& d = s.model.dynamic_relaxation;
  d.nrcyck = c.blank("NRCYCK") || c.integer("NRCYCK") == 0 ? 250 : static_cast<int>(c.integer("NRCYCK"));
  d.drtol = or_default(c, "DRTOL", 1e-3);
  d.drfctr = or_default(c, "DRFCTR", 0.995);
  d.drterm = c.real("DRTERM");
  d.tssfdr = c.real("TSSFDR");
  d.irelal = 0;
  d.edttl = or_default(c, "EDTTL", 0.04);
  d.idrflg = static_cast<int>(idrflg);
  d.given = true;
  const SourceLoc at = loc_of(c);
  d.file = at.file;
  d.line = at.line;
}

// *CONTROL_IMPLICIT_GENERAL: IMFLAG, DT0 (the other fields: the defaults only).
void read_control_implicit_general(CardReader& r, DeckState& s) {
  static const CardSpec card{I("IMFLAG"), F("DT0").in(Range::non_negative()), I("IMFORM"), I("NSBS"), I("IGS"),
                             I("CNSTN"), I("FORM"), I("ZERO_V")};
  const Card c = r.next(card);
  r.expect_end();
  if (!c.ok()) return;
  const int64_t imflag = c.integer("IMFLAG");
  if (imflag != 0 && imflag != 1) {
    r.error(c.where("IMFLAG"), "IMFLAG",
            fmt::format("IMFLAG {} is not supported (supported: 0 explicit, 1 implicit statics)", imflag));
    return;
  }
  bool bad = false;
  for (const char* f : {"NSBS", "IGS", "CNSTN", "FORM", "ZERO_V"})
    bad |= reject_nonzero(r, c, f, "only the defaults are available");
  if (!c.blank("IMFORM") && c.integer("IMFORM") != 2) {
    r.error(c.where("IMFORM"), "IMFORM", "IMFORM other than 2 (keep the element formulation) is not supported");
    bad = true;
  }
  if (bad) return;
  ControlImplicit& im = s.model.implicit;
  im.imflag = static_cast<int>(imflag);
  im.dt0 = c.real("DT0");
  const SourceLoc at = loc_of(c);
  im.file = at.file;
  im.line = at.line;
}

// *CONTROL_IMPLICIT_SOLUTION card 1: NSOLVR ILIMIT MAXREF DCTOL ECTOL RCTOL LSTOL ABSTOL.
void read_control_implicit_solution(CardReader& r, DeckState& s) {
  static const CardSpec card{I("NSOLVR"), I("ILIMIT").in(Range::non_negative()), I("MAXREF"),
                             F("DCTOL").in(Range::non_negative()), F("ECTOL").in(Range::non_negative()),
                             F("RCTOL").in(Range::non_negative()), F("LSTOL"), F("ABSTOL")};
  const Card c = r.next(card);
  r.expect_end();
  if (!c.ok()) return;
  const int64_t nsolvr = c.blank("NSOLVR") || c.integer("NSOLVR") == 0 ? 12 : c.integer("NSOLVR");
  if (nsolvr != 1 && nsolvr != 2 && nsolvr != 12) {
    r.error(c.where("NSOLVR"), "NSOLVR",
            fmt::format("NSOLVR {} is not supported (supported: 1 linear, 2 and 12 nonlinear: solved by full "
                        "Newton-Raphson)", nsolvr));
    return;
  }
  if (c.integer("MAXREF") < 0) {
    r.error(c.where("MAXREF"), "MAXREF", "a negative MAXREF (forced convergence) is not supported");
    return;
  }
  if (c.real("LSTOL") < 0.0 || c.real("ABSTOL") < 0.0) {
    r.error(c.where(c.real("LSTOL") < 0.0 ? "LSTOL" : "ABSTOL"), c.real("LSTOL") < 0.0 ? "LSTOL" : "ABSTOL",
            "negative values (the alternative strategies) are not supported");
    return;
  }
  ControlImplicit& im = s.model.implicit;
  im.nsolvr = static_cast<int>(nsolvr);
  im.ilimit = c.integer("ILIMIT") == 0 ? 11 : static_cast<int>(c.integer("ILIMIT"));
  im.maxref = c.integer("MAXREF") == 0 ? 15 : static_cast<int>(c.integer("MAXREF"));
  im.dctol = or_default(c, "DCTOL", 1e-3);
  im.ectol = or_default(c, "ECTOL", 1e-2);
  im.rctol = or_default(c, "RCTOL", 1e10);
  im.lstol = or_default(c, "LSTOL", 0.9);
  im.abstol = or_default(c, "ABSTOL", 1e-10);
}

// *CONTROL_IMPLICIT_AUTO card 1: IAUTO ITEOPT ITEWIN DTMIN DTMAX (DTEXP KFAIL KCYCLE: defaults).
void read_control_implicit_auto(CardReader& r, DeckState& s) {
  static const CardSpec card{I("IAUTO"), I("ITEOPT").in(Range::non_negative()),
                             I("ITEWIN").in(Range::non_negative()), F("DTMIN"), F("DTMAX"), F("DTEXP"),
                             I("KFAIL"), I("KCYCLE")};
  const Card c = r.next(card);
  r.expect_end();
  if (!c.ok()) return;
  const int64_t iauto = c.integer("IAUTO");
  if (iauto != 0 && iauto != 1) {
    r.error(c.where("IAUTO"), "IAUTO",
            fmt::format("IAUTO {} is not supported (supported: 0 constant step, 1 automatic)", iauto));
    return;
  }
  if (c.real("DTMIN") < 0.0 || c.real("DTMAX") < 0.0) {
    const char* f = c.real("DTMIN") < 0.0 ? "DTMIN" : "DTMAX";
    r.error(c.where(f), f, "negative values (key points, curves) are not supported");
    return;
  }
  bool bad = false;
  for (const char* f : {"DTEXP", "KFAIL", "KCYCLE"}) bad |= reject_nonzero(r, c, f, "implicit-explicit switching");
  if (bad) return;
  ControlImplicit& im = s.model.implicit;
  im.iauto = static_cast<int>(iauto);
  im.iteopt = c.integer("ITEOPT") == 0 ? 11 : static_cast<int>(c.integer("ITEOPT"));
  im.itewin = c.integer("ITEWIN") == 0 ? 5 : static_cast<int>(c.integer("ITEWIN"));
  im.dtmin = c.real("DTMIN");
  im.dtmax = c.real("DTMAX");
}

}  // namespace

void add_implicit_keywords(Registry& reg) {
  reg["*CONTROL_DYNAMIC_RELAXATION"] = read_control_dynamic_relaxation;
  reg["*CONTROL_IMPLICIT_GENERAL"] = read_control_implicit_general;
  reg["*CONTROL_IMPLICIT_SOLUTION"] = read_control_implicit_solution;
  reg["*CONTROL_IMPLICIT_AUTO"] = read_control_implicit_auto;
}

}  // namespace neckdyn::deck
