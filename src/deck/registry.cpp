// The keyword registry: keyword name -> handler. Each handler reads its cards through declarative
// CardSpecs (names, widths, types, defaults, allowed ranges) and stores the result in the state.
#include <array>
#include <cmath>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "neckdyn/deck/reader.hpp"
#include "handlers.hpp"
#include "neckdyn/deck/expression.hpp"

namespace neckdyn::deck {

bool IdBook::claim(int64_t id, const Where& where, CardReader& reader, const std::string& field) {
  const auto [it, inserted] = first_.emplace(id, where);
  if (inserted) return true;
  reader.error(where, field,
               fmt::format("duplicate {} id {} (first defined at {}:{})", what_, id,
                           it->second.file, it->second.line),
               "duplicate id");
  return false;
}

Ref ref_of(const Card& c, const std::string& field, const CardReader& r) {
  return Ref{c.integer(field), c.where(field), r.keyword(), field};
}

SourceLoc loc_of(const Card& c) { return SourceLoc{c.line().file, c.line().line}; }

bool check_vad(CardReader& r, const Card& c) {
  const int64_t vad = c.integer("VAD");
  if (vad >= 0 && vad <= 2) return true;
  r.error(c.where("VAD"), "VAD",
          fmt::format("VAD {} is not supported (supported: 0 velocity, 1 acceleration, 2 displacement)", vad));
  return false;
}

bool reject_nonzero(CardReader& r, const Card& c, const std::string& field, const std::string& why) {
  if (c.real(field) == 0.0) return false;
  r.error(c.where(field), field, fmt::format("{} is not supported ({}); leave it blank or 0",
                                             c.text(field), why));
  return true;
}

std::string title_if(CardReader& r, bool titled) {
  if (!titled) return {};
  static const CardSpec spec{A("TITLE", 80)};
  return r.next(spec).text("TITLE");
}

void add_titled(Registry& reg, const std::string& name, void (*f)(CardReader&, DeckState&, bool)) {
  reg[name] = [f](CardReader& r, DeckState& s) { f(r, s, false); };
  reg[name + "_TITLE"] = [f](CardReader& r, DeckState& s) { f(r, s, true); };
}

bool add_material(CardReader& r, DeckState& s, const Card& c, const std::string& keyword, MaterialData data) {
  if (!s.material_ids.claim(c.integer("MID"), c.where("MID"), r, "MID")) return false;
  s.model.materials.push_back(Material{c.integer("MID"), keyword, std::move(data), loc_of(c)});
  return true;
}

const CardSpec& part_card_spec() {
  static const CardSpec spec{I("PID").req().in(Range::positive()), I("SECID"), I("MID"), I("EOSID"),
                             I("HGID"), I("GRAV"), I("ADPOPT"), I("TMID")};
  return spec;
}

int add_part(CardReader& r, DeckState& s, const std::string& heading, const Card& c) {
  bool bad = reject_nonzero(r, c, "EOSID", "equations of state are not available");
  bad |= reject_nonzero(r, c, "TMID", "thermal analysis is not available");
  if (bad || !s.part_ids.claim(c.integer("PID"), c.where("PID"), r, "PID")) return -1;
  Part p;
  p.id = c.integer("PID");
  p.heading = heading;
  p.loc = loc_of(c);
  s.model.parts.push_back(p);
  s.parts.push_back(PendingPart{ref_of(c, "SECID", r), ref_of(c, "MID", r), ref_of(c, "HGID", r)});
  return static_cast<int>(s.model.parts.size()) - 1;
}

namespace {

const Range kUnitInterval = Range::closed(0, 1);
const Range kPoisson{0.0, 0.5, true, false};

// ---------------------------------------------------------------------------------------------
// *KEYWORD, *TITLE
void read_keyword(CardReader& r, DeckState& s) {
  std::string opts = upper_case(r.block().options);
  for (size_t p = 0; (p = opts.find("LONG=", p)) != std::string::npos; p += 5) {
    const char v = p + 5 < opts.size() ? opts[p + 5] : ' ';
    if (v == 'Y') s.long_default = true;
    else if (v == 'S' || v == 'K') s.long_default = false;
    else r.error(r.block().where, "LONG", "LONG= takes Y, S or K");
  }
}

void read_title(CardReader& r, DeckState& s) {
  static const CardSpec spec{A("TITLE", 80)};
  s.model.title = r.next(spec, false).text("TITLE");
  r.expect_end();
}

// ---------------------------------------------------------------------------------------------
// *PARAMETER, *PARAMETER_EXPRESSION
struct ParamName {
  char type = 0;
  std::string name;
};

std::optional<ParamName> parse_param_name(CardReader& r, const FieldValue& v, const std::string& field) {
  const std::string& t = v.text;
  const char type = t.empty() ? ' ' : static_cast<char>(std::toupper(static_cast<unsigned char>(t[0])));
  if (type != 'R' && type != 'I' && type != 'C') {
    r.error(v.where, field, fmt::format("'{}' does not start with a type letter R, I or C", t));
    return std::nullopt;
  }
  std::string name = t.substr(1);
  name.erase(0, name.find_first_not_of(' '));
  if (name.empty()) {
    r.error(v.where, field, fmt::format("'{}' has a type letter but no name", t));
    return std::nullopt;
  }
  return ParamName{type, name};
}

// Gives the parameter its number; false (after reporting) when the text does not fit the type.
bool set_number(CardReader& r, Parameter& p, const Where& w, const std::string& field) {
  if (p.type == 'C') return true;
  const std::string origin = p.overridden ? fmt::format(" (from --set {}={})", p.name, p.value) : "";
  if (p.type == 'I') {
    const auto i = parse_integer(p.value);
    if (!i) {
      r.error(w, field, fmt::format("integer parameter {}: '{}'{} is not an integer", p.name, p.value, origin));
      return false;
    }
    p.number = static_cast<double>(*i);
    return true;
  }
  const auto v = parse_real(p.value);
  if (!v) {
    r.error(w, field, fmt::format("real parameter {}: '{}'{} is not a number", p.name, p.value, origin));
    return false;
  }
  p.number = *v;
  return true;
}

void define_parameter(CardReader& r, DeckState& s, const ParamName& n, const FieldValue& value,
                      const std::string& field) {
  Parameter p{n.type, n.name, value.text};
  if (auto o = s.params.take_override(n.name)) {
    p.value = *o;
    p.overridden = true;
  }
  if (set_number(r, p, value.where, field)) s.params.define(std::move(p));
}

void read_parameter(CardReader& r, DeckState& s) {
  static const CardSpec spec{A("PRMR1"), A("VAL1"), A("PRMR2"), A("VAL2"),
                             A("PRMR3"), A("VAL3"), A("PRMR4"), A("VAL4")};
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok()) continue;
    for (size_t k = 0; k < 4; ++k) {
      const FieldValue& name = c.at(2 * k);
      if (name.blank) continue;
      const std::string val_field = fmt::format("VAL{}", k + 1);
      const auto n = parse_param_name(r, name, fmt::format("PRMR{}", k + 1));
      if (!n) continue;
      if (c.at(2 * k + 1).blank && n->type != 'C') {
        r.error(c.at(2 * k + 1).where, val_field, fmt::format("parameter {} has no value", n->name));
        continue;
      }
      define_parameter(r, s, *n, c.at(2 * k + 1), val_field);
    }
  }
}

// The expression as quoted in a message: a long one is cut (its column is in the location).
std::string quoted_expression(const std::string& text) {
  constexpr size_t kShown = 60;
  return text.size() <= kShown ? text : text.substr(0, kShown) + "...";
}

std::optional<double> evaluate_parameter_expression(CardReader& r, DeckState& s, const FieldValue& e,
                                                    const std::string& pname) {
  const auto lookup = [&](std::string_view name) -> std::optional<double> {
    const Parameter* p = s.params.find(name);
    if (!p || p->type == 'C') return std::nullopt;
    return p->number;
  };
  try {
    return evaluate_expression(e.text, lookup);
  } catch (const ExpressionError& err) {
    Where w = e.where;
    w.column += static_cast<int>(err.offset());
    r.error(w, "EXPRESSION", fmt::format("parameter {}: cannot evaluate '{}': {}", pname, quoted_expression(e.text), err.what()));
    return std::nullopt;
  }
}

void read_parameter_expression(CardReader& r, DeckState& s) {
  static const CardSpec spec{A("PRMR"), A("EXPRESSION", 0)};
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok()) continue;
    const auto n = parse_param_name(r, c.value("PRMR"), "PRMR");
    if (!n) continue;
    const FieldValue& e = c.value("EXPRESSION");
    if (n->type == 'C') {
      r.error(c.where("PRMR"), "PRMR", fmt::format("parameter {}: an expression must be of type R or I", n->name));
      continue;
    }
    Parameter p{n->type, n->name, e.text};
    if (auto o = s.params.take_override(n->name)) {
      p.value = *o;
      p.overridden = true;
      if (set_number(r, p, e.where, "EXPRESSION")) s.params.define(std::move(p));
      continue;
    }
    const auto v = evaluate_parameter_expression(r, s, e, n->name);
    if (!v) continue;
    double value = *v;
    if (n->type == 'I') {
      const double rounded = std::round(value);
      if (std::fabs(value - rounded) > 1e-9 * std::max(1.0, std::fabs(value))) {
        r.error(e.where, "EXPRESSION", fmt::format("integer parameter {}: '{}' = {} is not a whole number",
                                                   n->name, quoted_expression(e.text), number_text(value)));
        continue;
      }
      value = rounded;
    }
    p.number = value;
    p.value = number_text(value);
    s.params.define(std::move(p));
  }
}

// ---------------------------------------------------------------------------------------------
// *NODE
std::array<bool, 3> translational_code(int64_t tc) {
  switch (tc) {
    case 1: return {true, false, false};
    case 2: return {false, true, false};
    case 3: return {false, false, true};
    case 4: return {true, true, false};
    case 5: return {false, true, true};
    case 6: return {true, false, true};
    case 7: return {true, true, true};
    default: return {false, false, false};
  }
}

void read_node(CardReader& r, DeckState& s) {
  static const CardSpec spec{I("NID", 8).req().in(Range::positive()), F("X", 16), F("Y", 16),
                             F("Z", 16), I("TC", 8).in(Range::closed(0, 7)),
                             I("RC", 8).in(Range::closed(0, 7))};
  Model& m = s.model;
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok()) continue;
    const int64_t id = c.integer("NID");
    if (!s.node_ids.claim(id, c.where("NID"), r, "NID")) continue;
    m.node_index[id] = static_cast<int32_t>(m.node_ids.size());
    m.node_ids.push_back(id);
    m.node_x.push_back({c.real("X"), c.real("Y"), c.real("Z")});
    s.node_tc.push_back(translational_code(c.integer("TC")));
    if (c.integer("TC") != 0 || c.integer("RC") != 0)
      s.node_constraint_where.emplace(static_cast<int32_t>(m.node_ids.size()) - 1,
                                      ref_of(c, c.integer("TC") != 0 ? "TC" : "RC", r));
  }
}

// ---------------------------------------------------------------------------------------------
// *PART, *SECTION_SOLID, *HOURGLASS
void read_part(CardReader& r, DeckState& s) {
  static const CardSpec heading{A("HEADING", 70)};
  while (r.has_data()) {
    const std::string title = r.next(heading).text("HEADING");
    const Card c = r.next(part_card_spec());
    if (!c.present() || !c.ok()) continue;
    add_part(r, s, title, c);
  }
}

void read_section_solid(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec spec{I("SECID").req().in(Range::positive()), I("ELFORM").def(1), I("AET"),
                             F("UNUSED4"), F("UNUSED5"), F("UNUSED6"), F("COHOFF"), F("GASKETT")};
  while (r.has_data()) {
    title_if(r, titled);
    const Card c = r.next(spec);
    if (!c.ok()) continue;
    const int64_t elform = c.integer("ELFORM");
    if (elform != 1 && elform != 2) {
      r.error(c.where("ELFORM"), "ELFORM",
              fmt::format("ELFORM {} is not supported (supported: 1 = one-point hexahedron with "
                          "hourglass control, 2 = selective-reduced 8-point hexahedron)", c.text("ELFORM")));
      continue;
    }
    if (!s.section_ids.claim(c.integer("SECID"), c.where("SECID"), r, "SECID")) continue;
    s.model.sections.push_back(SectionSolid{c.integer("SECID"), static_cast<int>(elform), loc_of(c)});
  }
}

bool check_ihq(CardReader& r, const Card& c, const std::string& field) {
  const int64_t ihq = c.integer(field);
  if (ihq >= 0 && ihq <= 6) return true;
  r.error(c.where(field), field,
          fmt::format("IHQ {} is not supported (supported: 0 = default 1, 1-3 viscous, 4-6 stiffness forms)", ihq));
  return false;
}

void read_hourglass(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec spec{I("HGID").req().in(Range::positive()), I("IHQ"),
                             F("QM").def(0.1).in(Range::non_negative()), I("IBQ"),
                             F("Q1").def(1.5).in(Range::non_negative()),
                             F("Q2").def(0.06).in(Range::non_negative()), F("QB").def(0.1),
                             F("QW").def(0.1)};
  while (r.has_data()) {
    title_if(r, titled);
    const Card c = r.next(spec);
    if (!c.ok() || !check_ihq(r, c, "IHQ")) continue;
    if (!s.hourglass_ids.claim(c.integer("HGID"), c.where("HGID"), r, "HGID")) continue;
    Hourglass h;
    h.id = c.integer("HGID");
    h.ihq = static_cast<int>(c.integer("IHQ"));
    h.qm = c.real("QM");
    h.q1 = c.real("Q1");
    h.q2 = c.real("Q2");
    h.loc = loc_of(c);
    s.model.hourglasses.push_back(h);
  }
}

// ---------------------------------------------------------------------------------------------
// *ELEMENT_SOLID
CardSpec node_fields(int from, int to) {
  CardSpec spec;
  for (int i = from; i <= to; ++i) spec.push_back(I(fmt::format("N{}", i), 8).in(Range::non_negative()));
  return spec;
}

// One-line (legacy) form when the first data line has a non-zero value beyond EID and PID.
bool is_one_line_form(const CardReader& r) {
  const DataLine* first = r.peek();
  if (!first) return false;
  std::vector<RawField> f;
  if (is_free_format(first->text)) {
    f = split_free(first->text);
  } else {
    const int w = r.long_format() ? 20 : 8;
    f = split_fixed(first->text, std::vector<int>(10, w));
  }
  for (size_t i = 2; i < f.size(); ++i)
    if (!f[i].text.empty() && f[i].text != "0") return true;
  return false;
}

void add_solid(CardReader& r, DeckState& s, const Card& head, const Card& nodes) {
  std::array<int64_t, 8> n{};
  for (int i = 0; i < 8; ++i) n[i] = nodes.integer(fmt::format("N{}", i + 1));
  const int64_t eid = head.integer("EID");
  for (int i = 0; i < 8; ++i) {
    if (n[i] != 0) continue;
    const std::string f = fmt::format("N{}", i + 1);
    r.error(nodes.where(f), f, fmt::format("element {}: node {} is missing (0 or blank)", eid, f));
    return;
  }
  std::array<int64_t, 8> sorted = n;
  std::sort(sorted.begin(), sorted.end());
  const int distinct = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  std::vector<int> order;
  SolidShape shape = SolidShape::Hex8;
  if (distinct == 8) {
    order = {0, 1, 2, 3, 4, 5, 6, 7};
  } else if (distinct == 6 && n[4] == n[5] && n[6] == n[7]) {
    shape = SolidShape::Wedge6;
    order = {0, 1, 4, 3, 2, 6};
  } else {
    r.error(nodes.where("N1"), "N1..N8",
            fmt::format("element {} has repeated nodes in an unsupported pattern ({} {} {} {} {} {} {} {}); "
                        "supported: 8 distinct nodes (hexahedron) or N1 N2 N3 N4 N5 N5 N6 N6 (wedge)",
                        eid, n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7]));
    return;
  }
  if (!s.solid_ids.claim(eid, head.where("EID"), r, "EID")) return;
  SolidElement e;
  e.id = eid;
  e.shape = shape;
  e.nodes.fill(-1);
  e.loc = loc_of(head);
  PendingSolid p{ref_of(head, "PID", r), {}};
  for (int k : order) {
    const std::string f = fmt::format("N{}", k + 1);
    p.nodes.push_back(ref_of(nodes, f, r));
  }
  s.model.solids.push_back(e);
  s.solids.push_back(std::move(p));
}

void read_element_solid(CardReader& r, DeckState& s) {
  static const CardSpec one_line = [] {
    CardSpec spec{I("EID", 8).req().in(Range::positive()), I("PID", 8).req().in(Range::positive())};
    for (const FieldSpec& f : node_fields(1, 8)) spec.push_back(f);
    return spec;
  }();
  static const CardSpec head{I("EID", 8).req().in(Range::positive()),
                             I("PID", 8).req().in(Range::positive())};
  static const CardSpec nodes = node_fields(1, 10);
  r.skip_blank_lines();
  const bool legacy = is_one_line_form(r);
  while (r.skip_blank_lines()) {
    if (legacy) {
      const Card c = r.next(one_line);
      if (c.ok()) add_solid(r, s, c, c);
      continue;
    }
    const Card h = r.next(head);
    const Card n = r.next(nodes);
    if (!h.ok() || !n.ok()) continue;
    if (n.integer("N9") != 0 || n.integer("N10") != 0) {
      const std::string f = n.integer("N9") != 0 ? "N9" : "N10";
      r.error(n.where(f), f, fmt::format("element {}: N9/N10 (10-node elements) are not supported",
                                         h.integer("EID")));
      continue;
    }
    add_solid(r, s, h, n);
  }
}

// ---------------------------------------------------------------------------------------------
// Materials
void read_mat_elastic(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec spec{I("MID").req().in(Range::positive()), F("RO").req().in(Range::positive()),
                             F("E").req().in(Range::positive()), F("PR").in(kPoisson), F("DA"), F("DB"),
                             F("K")};
  title_if(r, titled);
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok() || reject_nonzero(r, c, "K", "the elastic fluid option is not available")) return;
  add_material(r, s, c, "*MAT_ELASTIC", MatElastic{c.real("RO"), c.real("E"), c.real("PR")});
}

CardSpec numbered(const std::string& prefix, int count) {
  CardSpec spec;
  for (int i = 1; i <= count; ++i) spec.push_back(F(fmt::format("{}{}", prefix, i)));
  return spec;
}

bool reject_ogden_options(CardReader& r, const Card& c) {
  const int64_t n = c.integer("N");
  if (n > 0) {
    r.error(c.where("N"), "N", fmt::format("N = {} (fit to test data) is not supported, give N=0 with MU/ALPHA", n));
    return true;
  }
  if (n < 0) {
    r.error(c.where("N"), "N", fmt::format("N = {} (temperature-dependent curves) is not supported, give N=0 with MU/ALPHA", n));
    return true;
  }
  bool bad = reject_nonzero(r, c, "G", "frictional damping is not available");
  bad |= reject_nonzero(r, c, "SIGF", "frictional damping is not available");
  bad |= reject_nonzero(r, c, "REF", "reference geometry is not available");
  if (std::fabs(c.real("PR")) >= 0.5) {
    r.error(c.where("PR"), "PR", fmt::format("|PR| = {} is out of range (expected 0 <= |PR| < 0.5)", std::fabs(c.real("PR"))));
    bad = true;
  }
  return bad;
}

// Fills the non-zero (MU, ALPHA) pairs; false (after reporting) when one has ALPHA = 0.
bool ogden_terms(CardReader& r, const Card& mu, const Card& alpha, MatOgden& m) {
  bool ok = true;
  for (int i = 1; i <= 8; ++i) {
    const double mi = mu.real(fmt::format("MU{}", i));
    const double ai = alpha.real(fmt::format("ALPHA{}", i));
    if (mi == 0.0) continue;
    if (ai == 0.0) {
      const std::string f = fmt::format("ALPHA{}", i);
      r.error(alpha.where(f), f, fmt::format("MU{} = {} needs a non-zero ALPHA{}", i, mi, i));
      ok = false;
      continue;
    }
    m.mu[m.nterms] = mi;
    m.alpha[m.nterms] = ai;
    ++m.nterms;
  }
  return ok;
}

bool ogden_prony_rows(CardReader& r, MatOgden& m) {
  static const CardSpec spec{F("GI").in(Range::non_negative()), F("BETAI").in(Range::non_negative()),
                             I("VFLAG")};
  bool ok = true;
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok()) { ok = false; continue; }
    if (reject_nonzero(r, c, "VFLAG", "only VFLAG = 0 (viscous stress added to the hyperelastic one)")) {
      ok = false;
      continue;
    }
    if (c.real("GI") == 0.0 && c.real("BETAI") == 0.0) continue;
    if (m.nprony == 6) {
      r.error(c.where("GI"), "GI", "more than 6 viscoelastic rows (GI, BETAI); at most 6 are supported");
      return false;
    }
    m.gi[m.nprony] = c.real("GI");
    m.betai[m.nprony] = c.real("BETAI");
    ++m.nprony;
  }
  return ok;
}

void read_mat_ogden(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec card1{I("MID").req().in(Range::positive()), F("RO").req().in(Range::positive()),
                              F("PR"), I("N"), I("NV").def(6), F("G"), F("SIGF"), F("REF")};
  static const CardSpec card2{F("TBHYS"), F("LCBI"), F("LCPL"), F("WBI"), F("WPL"), F("D1"), F("D2"), F("D3")};
  static const CardSpec mu_card = numbered("MU", 8);
  static const CardSpec alpha_card = numbered("ALPHA", 8);
  title_if(r, titled);
  const Card c = r.next(card1);
  if (!c.ok() || reject_ogden_options(r, c)) return;
  if (c.real("PR") < 0) {
    const Card c2 = r.next(card2);
    bool bad = false;
    for (const FieldSpec& f : card2)
      bad |= reject_nonzero(r, c2, f.name, "Mullins/hysteresis options are not available");
    if (bad) return;
  }
  const Card mu = r.next(mu_card);
  const Card alpha = r.next(alpha_card);
  if (!mu.ok() || !alpha.ok()) return;
  MatOgden m;
  m.rho = c.real("RO");
  m.pr = std::fabs(c.real("PR"));
  bool ok = ogden_terms(r, mu, alpha, m);
  if (ok && m.nterms == 0) {
    r.error(mu.where("MU1"), "MU1", "no non-zero MU: at least one (MU, ALPHA) pair is needed");
    ok = false;
  }
  if (ok && m.shear_modulus() <= 0.0) {
    r.error(mu.where("MU1"), "MU1", fmt::format("initial shear modulus G0 = 1/2 sum(MUi ALPHAi) = {} must be > 0",
                                                m.shear_modulus()));
    ok = false;
  }
  ok &= ogden_prony_rows(r, m);
  if (ok) add_material(r, s, c, "*MAT_OGDEN_RUBBER", m);
}

// ---------------------------------------------------------------------------------------------
// *MAT_QUASILINEAR_VISCOELASTIC (*MAT_176): card 1 MID RO K LC1 LC2 N GSTART M; card 2 SO E_MIN
// E_MAX GAMA1 GAMA2 K EH FORM; cards 3-5 (G1 BETA1) .. (G12 BETA12); card 6 C1 .. C6.
void read_mat_qlv(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec card1{I("MID").req().in(Range::positive()), F("RO").req().in(Range::positive()),
                              F("K").req().in(Range::positive()), I("LC1"), I("LC2"), F("N").def(6),
                              F("GSTART"), F("M").def(6)};
  static const CardSpec card2{F("SO").in(Range::closed(0, 2)), F("E_MIN").def(-0.9), F("E_MAX").def(5.1),
                              F("GAMA1"), F("GAMA2"), F("K"), F("EH"), I("FORM")};
  static const std::array<CardSpec, 3> relax = [] {
    std::array<CardSpec, 3> cards;
    for (int row = 0; row < 3; ++row)
      for (int j = 1; j <= 4; ++j) {
        const int k = 4 * row + j;
        cards[row].push_back(F(fmt::format("G{}", k)).in(Range::non_negative()));
        cards[row].push_back(F(fmt::format("BETA{}", k)).in(Range::non_negative()));
      }
    return cards;
  }();
  static const CardSpec coef = numbered("C", 6);
  title_if(r, titled);
  const Card c1 = r.next(card1);
  const Card c2 = r.next(card2);
  std::array<Card, 3> g{r.next(relax[0]), r.next(relax[1]), r.next(relax[2])};
  const Card cc = r.next(coef);
  r.expect_end();
  if (!c1.ok() || !c2.ok() || !g[0].ok() || !g[1].ok() || !g[2].ok() || !cc.ok()) return;
  bool bad = reject_nonzero(r, c1, "LC1", "fitting G(t) to a curve is not available; give Gi, BETAi");
  bad |= reject_nonzero(r, c1, "LC2", "fitting the elastic response to a curve is not available; give Ci");
  for (const char* f : {"GAMA1", "GAMA2", "K", "EH"})
    bad |= reject_nonzero(r, c2, f, "the failure model (see *MAT_SIMPLIFIED_RUBBER) is not available");
  const int64_t form = c2.integer("FORM");
  if (form != 0 && form != 1) {
    r.error(c2.where("FORM"), "FORM", fmt::format("FORM = {} is not supported (supported: 0, 1)", form));
    bad = true;
  }
  if (bad) return;
  MatQlv m;
  m.rho = c1.real("RO");
  m.K = c1.real("K");
  m.form = static_cast<int>(form);
  for (int row = 0; row < 3; ++row)
    for (int j = 1; j <= 4; ++j) {
      const int k = 4 * row + j;
      const double gk = g[row].real(fmt::format("G{}", k)), bk = g[row].real(fmt::format("BETA{}", k));
      if (gk == 0.0) continue;
      m.g[m.nterms] = gk;
      m.beta[m.nterms] = bk;
      ++m.nterms;
    }
  for (int i = 0; i < 6; ++i) m.c[i] = cc.real(fmt::format("C{}", i + 1));
  if (m.nterms == 0) {
    r.error(g[0].where("G1"), "G1", "no non-zero Gi: the relaxation function needs at least one term");
    return;
  }
  if (!(m.c[0] > 0.0)) {
    r.error(cc.where("C1"), "C1", fmt::format("C1 = {} must be > 0 (the small-strain stiffness, shear modulus "
                                              "G(0) C1 / 2)", m.c[0]));
    return;
  }
  add_material(r, s, c1, "*MAT_QUASILINEAR_VISCOELASTIC", m);
}

// ---------------------------------------------------------------------------------------------
// *DEFINE_CURVE
void read_curve_points(CardReader& r, Curve& curve, bool& ok) {
  static const CardSpec spec{F("A1", 20), F("O1", 20)};
  Where previous;
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok()) { ok = false; continue; }
    const double a = c.real("A1");
    if (!curve.a.empty() && a <= curve.a.back()) {
      r.error(c.where("A1"), "A1",
              fmt::format("curve {}: abscissa {} is not greater than the previous one, {} (line {}); "
                          "abscissae must increase strictly", curve.id, c.text("A1"),
                          number_text(curve.a.back()), previous.line), "abscissa order");
      ok = false;
    }
    previous = c.line();
    curve.a.push_back(a);
    curve.o.push_back(c.real("O1"));
  }
}

void read_define_curve(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec spec{I("LCID").req().in(Range::positive()), I("SIDR").in(Range::closed(0, 2)),
                             F("SFA"), F("SFO"), F("OFFA"), F("OFFO"), I("DATTYP"), I("LCINT")};
  Curve curve;
  curve.title = title_if(r, titled);
  const Card c = r.next(spec);
  if (!c.ok()) return;
  curve.id = c.integer("LCID");
  curve.sfa = c.real("SFA") == 0.0 ? 1.0 : c.real("SFA");
  curve.sfo = c.real("SFO") == 0.0 ? 1.0 : c.real("SFO");
  curve.offa = c.real("OFFA");
  curve.offo = c.real("OFFO");
  curve.sidr = static_cast<int>(c.integer("SIDR"));
  curve.loc = loc_of(c);
  const int64_t dattyp = c.integer("DATTYP");
  if (dattyp != 0 && dattyp != 1) {
    r.error(c.where("DATTYP"), "DATTYP", fmt::format("DATTYP {} is not supported (supported: 0, 1)", dattyp));
    return;
  }
  bool ok = true;
  read_curve_points(r, curve, ok);
  if (curve.a.empty()) {
    r.error(c.line(), "", fmt::format("curve {} has no points", curve.id));
    return;
  }
  if (ok && s.curve_ids.claim(curve.id, c.where("LCID"), r, "LCID")) s.model.curves.push_back(std::move(curve));
}

// ---------------------------------------------------------------------------------------------
// *SET_NODE_LIST, *SET_PART_LIST
std::vector<Ref> read_id_rows(CardReader& r) {
  static const CardSpec spec = [] {
    CardSpec sp;
    for (int i = 1; i <= 8; ++i) sp.push_back(I(fmt::format("ID{}", i)).in(Range::non_negative()));
    return sp;
  }();
  std::vector<Ref> ids;
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok()) continue;
    for (const FieldSpec& f : spec)
      if (c.integer(f.name) != 0) ids.push_back(ref_of(c, f.name, r));
  }
  return ids;
}

void read_set(CardReader& r, DeckState& s, bool titled, bool nodes) {
  static const CardSpec spec{I("SID").req().in(Range::positive()), F("DA1"), F("DA2"), F("DA3"), F("DA4"),
                             A("SOLVER"), I("ITS")};
  title_if(r, titled);
  const Card c = r.next(spec);
  std::vector<Ref> ids = read_id_rows(r);
  if (!c.ok()) return;
  const int64_t id = c.integer("SID");
  if (nodes) {
    if (!s.node_set_ids.claim(id, c.where("SID"), r, "SID")) return;
    s.model.node_sets.push_back(NodeSet{id, {}, loc_of(c)});
    s.node_sets.push_back(PendingSet{std::move(ids)});
  } else {
    if (!s.part_set_ids.claim(id, c.where("SID"), r, "SID")) return;
    s.model.part_sets.push_back(PartSet{id, {}, loc_of(c)});
    s.part_sets.push_back(PendingSet{std::move(ids)});
  }
}

// ---------------------------------------------------------------------------------------------
// Boundary conditions, initial velocities, body loads
void read_spc(CardReader& r, DeckState& s, bool is_set) {
  const std::string id = is_set ? "NSID" : "NID";
  const CardSpec spec{I(id).req().in(Range::positive()), I("CID"), I("DOFX").in(kUnitInterval),
                      I("DOFY").in(kUnitInterval), I("DOFZ").in(kUnitInterval), I("DOFRX").in(kUnitInterval),
                      I("DOFRY").in(kUnitInterval), I("DOFRZ").in(kUnitInterval)};
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok() || reject_nonzero(r, c, "CID", "local coordinate systems are not available")) continue;
    s.spcs.push_back(PendingSpc{is_set, ref_of(c, id, r),
                                {c.integer("DOFX") == 1, c.integer("DOFY") == 1, c.integer("DOFZ") == 1},
                                c.integer("DOFRX") == 1 || c.integer("DOFRY") == 1 || c.integer("DOFRZ") == 1});
  }
}

bool check_motion_codes(CardReader& r, const Card& c) {
  const int64_t dof = c.integer("DOF");
  bool ok = true;
  if (dof < 1 || dof > 3) {
    r.error(c.where("DOF"), "DOF", fmt::format("DOF {} is not supported (supported: 1 x, 2 y, 3 z translation)", dof));
    ok = false;
  }
  return check_vad(r, c) && ok;
}

void read_prescribed_motion(CardReader& r, DeckState& s, bool is_set) {
  const std::string id = is_set ? "NSID" : "NID";
  const CardSpec spec{I(id).req().in(Range::positive()), I("DOF").req(), I("VAD"),
                      I("LCID").req().in(Range::positive()), F("SF").def(1.0), I("VID"), F("DEATH"), F("BIRTH")};
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok() || !check_motion_codes(r, c)) continue;
    PendingMotion p{is_set, ref_of(c, id, r), ref_of(c, "LCID", r), {}};
    p.motion.dof = static_cast<int>(c.integer("DOF"));
    p.motion.vad = static_cast<int>(c.integer("VAD"));
    p.motion.sf = c.real("SF");
    p.motion.birth = c.real("BIRTH");
    p.motion.death = c.real("DEATH") == 0.0 ? 1e28 : c.real("DEATH");
    p.motion.loc = loc_of(c);
    if (p.motion.death <= p.motion.birth) {
      r.error(c.where("DEATH"), "DEATH", fmt::format("DEATH {} is not after BIRTH {}", p.motion.death, p.motion.birth));
      continue;
    }
    s.motions.push_back(std::move(p));
  }
}

void read_initial_velocity(CardReader& r, DeckState& s) {
  static const CardSpec card1{I("NSID").in(Range::non_negative()), I("NSIDEX").in(Range::non_negative()),
                              I("BOXID"), I("IRIGID"), I("ICID")};
  static const CardSpec card2{F("VX"), F("VY"), F("VZ"), F("VXR"), F("VYR"), F("VZR")};
  static const CardSpec card3{F("VXE"), F("VYE"), F("VZE"), F("VXRE"), F("VYRE"), F("VZRE")};
  const Card c1 = r.next(card1);
  const Card c2 = r.next(card2);
  const bool exempt = c1.integer("NSIDEX") != 0;
  const Card c3 = exempt ? r.next(card3) : Card(card3, std::vector<FieldValue>(card3.size()), c2.line(), false, true);
  r.expect_end();
  if (!c1.ok() || !c2.ok() || !c3.ok()) return;
  bool bad = reject_nonzero(r, c1, "BOXID", "boxes are not available");
  bad |= reject_nonzero(r, c1, "ICID", "local coordinate systems are not available");
  if (bad) return;
  PendingVelocity v;
  v.all_nodes = c1.integer("NSID") == 0;
  v.target = ref_of(c1, "NSID", r);
  v.exempt = ref_of(c1, "NSIDEX", r);
  v.v = {c2.real("VX"), c2.real("VY"), c2.real("VZ")};
  v.v_exempt = {c3.real("VXE"), c3.real("VYE"), c3.real("VZE")};
  s.velocities.push_back(v);
}

void read_initial_velocity_node(CardReader& r, DeckState& s) {
  static const CardSpec spec{I("NID").req().in(Range::positive()), F("VX"), F("VY"), F("VZ"),
                             F("VXR"), F("VYR"), F("VZR"), I("ICID")};
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    if (!c.ok() || reject_nonzero(r, c, "ICID", "local coordinate systems are not available")) continue;
    PendingVelocity v;
    v.single_node = true;
    v.target = ref_of(c, "NID", r);
    v.v = {c.real("VX"), c.real("VY"), c.real("VZ")};
    s.velocities.push_back(v);
  }
}

void read_load_body(CardReader& r, DeckState& s, int axis) {
  static const CardSpec spec{I("LCID").req().in(Range::positive()), F("SF").def(1.0), I("LCIDDR"),
                             F("XC"), F("YC"), F("ZC"), I("CID")};
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok() || reject_nonzero(r, c, "CID", "local coordinate systems are not available")) return;
  BodyLoad b;
  b.axis = axis;
  b.sf = c.real("SF");
  b.loc = loc_of(c);
  s.model.body_loads.push_back(b);
  s.body_loads.push_back(PendingBodyLoad{ref_of(c, "LCID", r)});
}

// ---------------------------------------------------------------------------------------------
// *CONTROL_*
void read_control_termination(CardReader& r, DeckState& s) {
  static const CardSpec spec{F("ENDTIM").req().in(Range::positive()), I("ENDCYC").in(Range::non_negative()),
                             F("DTMIN").in(Range::non_negative()), F("ENDENG"), F("ENDMAS").def(1e8),
                             I("NOSOL")};
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok()) return;
  s.model.termination = ControlTermination{c.real("ENDTIM"), c.integer("ENDCYC"), c.real("DTMIN"), true, loc_of(c)};
}

void read_control_timestep(CardReader& r, DeckState& s) {
  static const CardSpec spec{F("DTINIT").in(Range::non_negative()), F("TSSFAC"), I("ISDO"), F("TSLIMT"),
                             F("DT2MS"), I("LCTM"), I("ERODE"), I("MS1ST")};
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok()) return;
  if (c.real("TSSFAC") < 0) {
    r.error(c.where("TSSFAC"), "TSSFAC", "a negative TSSFAC (scale factor curve) is not supported");
    return;
  }
  bool bad = reject_nonzero(r, c, "LCTM", "a curve limiting the time step is not available");
  bad |= reject_nonzero(r, c, "MS1ST", "mass scaling only in the first step is not available");
  if (c.real("DT2MS") > 0) {
    r.error(c.where("DT2MS"), "DT2MS",
            "DT2MS > 0 (scaling every element to one step) is not available; a negative value scales "
            "only the elements whose step is below TSSFAC*|DT2MS|");
    bad = true;
  }
  if (bad) return;
  ControlTimestep& t = s.model.timestep;
  t.dtinit = c.real("DTINIT");
  t.tssfac = c.real("TSSFAC") == 0.0 ? 0.9 : c.real("TSSFAC");
  t.dt2ms = c.real("DT2MS");
  t.loc = loc_of(c);
}

void read_control_hourglass(CardReader& r, DeckState& s) {
  static const CardSpec spec{I("IHQ"), F("QH").def(0.1).in(Range::non_negative())};
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok() || !check_ihq(r, c, "IHQ")) return;
  s.model.hourglass_default.ihq = static_cast<int>(c.integer("IHQ"));
  s.model.hourglass_default.qm = c.real("QH");
}

void read_control_bulk_viscosity(CardReader& r, DeckState& s) {
  static const CardSpec spec{F("Q1").def(1.5).in(Range::non_negative()),
                             F("Q2").def(0.06).in(Range::non_negative()), I("TYPE").def(1), I("BTYPE"),
                             I("TSTYPE")};
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok()) return;
  const int64_t type = c.integer("TYPE");
  if (type != 1 && type != -1) {
    r.error(c.where("TYPE"), "TYPE", fmt::format("TYPE {} is not supported (supported: 1 standard bulk viscosity; "
                                                 "-1 is read as 1 since only solids are modelled)", type));
    return;
  }
  s.model.bulk_viscosity = BulkViscosity{c.real("Q1"), c.real("Q2")};
}

// ---------------------------------------------------------------------------------------------
// *DATABASE_*
void read_database_ascii(CardReader& r, DatabaseRequest& out) {
  static const CardSpec spec{F("DT").req().in(Range::positive()), I("BINARY"), I("LCUR"), I("IOOPT").def(1),
                             F("OPTION1"), F("OPTION2"), F("OPTION3"), F("OPTION4")};
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok() || reject_nonzero(r, c, "LCUR", "output times from a curve are not available")) return;
  out = DatabaseRequest{c.real("DT"), true};
}

void read_database_d3plot(CardReader& r, DeckState& s) {
  static const CardSpec spec{F("DT").in(Range::non_negative()), I("LCDT"), I("BEAM").in(Range::closed(0, 2)),
                             I("NPLTC").in(Range::non_negative()), I("PSETID")};
  static const CardSpec card2{I("IOOPT"), F("RATE"), F("CUTOFF"), F("WINDOW"), I("TYPE"), I("PSET")};
  const Card c = r.next(spec);
  r.next(card2, false);
  r.expect_end();
  if (!c.ok()) return;
  bool bad = reject_nonzero(r, c, "LCDT", "output times from a curve are not available");
  bad |= reject_nonzero(r, c, "PSETID", "part subsets of d3plot are not available");
  if (bad) return;
  if (c.real("DT") <= 0 && c.integer("NPLTC") <= 0) {
    r.error(c.where("DT"), "DT", "give DT > 0 or NPLTC > 0");
    return;
  }
  s.model.outputs.d3plot = DatabaseRequest{c.real("DT"), true};
  s.d3plot_npltc = c.integer("NPLTC");
  s.model.outputs.d3plot_beam = static_cast<int>(c.integer("BEAM"));
}

void read_history_nodes(CardReader& r, DeckState& s, bool is_set) {
  for (Ref& ref : read_id_rows(r)) {
    ref.field = is_set ? "NSID" : "NID";
    s.history_nodes.push_back(PendingHistoryNode{is_set, std::move(ref)});
  }
}

void read_history_solids(CardReader& r, DeckState& s) {
  for (Ref& ref : read_id_rows(r)) {
    ref.field = "EID";
    s.history_solids.push_back(std::move(ref));
  }
}

// ---------------------------------------------------------------------------------------------
void add_database(Registry& reg, const std::string& name, DatabaseRequest OutputRequests::*member) {
  reg[name] = [member](CardReader& r, DeckState& s) { read_database_ascii(r, s.model.outputs.*member); };
}

void read_history_discretes(CardReader& r, DeckState& s) {
  for (Ref& ref : read_id_rows(r)) {
    ref.field = "EID";
    s.history_discretes.push_back(std::move(ref));
  }
}

Registry build_registry() {
  Registry reg;
  reg["*KEYWORD"] = read_keyword;
  reg["*TITLE"] = read_title;
  reg["*PARAMETER"] = read_parameter;
  reg["*PARAMETER_NOECHO"] = read_parameter;
  reg["*PARAMETER_EXPRESSION"] = read_parameter_expression;
  reg["*PARAMETER_EXPRESSION_NOECHO"] = read_parameter_expression;
  reg["*NODE"] = read_node;
  reg["*PART"] = read_part;
  add_titled(reg, "*SECTION_SOLID", read_section_solid);
  add_titled(reg, "*HOURGLASS", read_hourglass);
  reg["*ELEMENT_SOLID"] = read_element_solid;
  add_titled(reg, "*MAT_ELASTIC", read_mat_elastic);
  add_titled(reg, "*MAT_001", read_mat_elastic);
  add_titled(reg, "*MAT_OGDEN_RUBBER", read_mat_ogden);
  add_titled(reg, "*MAT_077_O", read_mat_ogden);
  add_titled(reg, "*MAT_QUASILINEAR_VISCOELASTIC", read_mat_qlv);
  add_titled(reg, "*MAT_176", read_mat_qlv);
  add_titled(reg, "*DEFINE_CURVE", read_define_curve);
  for (const char* name : {"*SET_NODE_LIST", "*SET_NODE"})
    add_titled(reg, name, [](CardReader& r, DeckState& s, bool t) { read_set(r, s, t, true); });
  for (const char* name : {"*SET_PART_LIST", "*SET_PART"})
    add_titled(reg, name, [](CardReader& r, DeckState& s, bool t) { read_set(r, s, t, false); });
  reg["*BOUNDARY_SPC_NODE"] = [](CardReader& r, DeckState& s) { read_spc(r, s, false); };
  reg["*BOUNDARY_SPC_SET"] = [](CardReader& r, DeckState& s) { read_spc(r, s, true); };
  reg["*BOUNDARY_PRESCRIBED_MOTION_NODE"] = [](CardReader& r, DeckState& s) { read_prescribed_motion(r, s, false); };
  reg["*BOUNDARY_PRESCRIBED_MOTION_SET"] = [](CardReader& r, DeckState& s) { read_prescribed_motion(r, s, true); };
  reg["*INITIAL_VELOCITY"] = read_initial_velocity;
  reg["*INITIAL_VELOCITY_NODE"] = read_initial_velocity_node;
  reg["*LOAD_BODY_X"] = [](CardReader& r, DeckState& s) { read_load_body(r, s, 0); };
  reg["*LOAD_BODY_Y"] = [](CardReader& r, DeckState& s) { read_load_body(r, s, 1); };
  reg["*LOAD_BODY_Z"] = [](CardReader& r, DeckState& s) { read_load_body(r, s, 2); };
  reg["*CONTROL_TERMINATION"] = read_control_termination;
  reg["*CONTROL_TIMESTEP"] = read_control_timestep;
  reg["*CONTROL_HOURGLASS"] = read_control_hourglass;
  reg["*CONTROL_BULK_VISCOSITY"] = read_control_bulk_viscosity;
  add_database(reg, "*DATABASE_GLSTAT", &OutputRequests::glstat);
  add_database(reg, "*DATABASE_MATSUM", &OutputRequests::matsum);
  add_database(reg, "*DATABASE_NODOUT", &OutputRequests::nodout);
  add_database(reg, "*DATABASE_ELOUT", &OutputRequests::elout);
  add_database(reg, "*DATABASE_RBDOUT", &OutputRequests::rbdout);
  add_database(reg, "*DATABASE_DEFORC", &OutputRequests::deforc);
  add_database(reg, "*DATABASE_RCFORC", &OutputRequests::rcforc);
  add_database(reg, "*DATABASE_SLEOUT", &OutputRequests::sleout);
  reg["*DATABASE_BINARY_D3PLOT"] = read_database_d3plot;
  reg["*DATABASE_HISTORY_NODE"] = [](CardReader& r, DeckState& s) { read_history_nodes(r, s, false); };
  reg["*DATABASE_HISTORY_NODE_SET"] = [](CardReader& r, DeckState& s) { read_history_nodes(r, s, true); };
  reg["*DATABASE_HISTORY_SOLID"] = read_history_solids;
  reg["*DATABASE_HISTORY_DISCRETE"] = read_history_discretes;
  add_discrete_rigid_keywords(reg);
  add_joint_keywords(reg);
  add_contact_keywords(reg);
  add_implicit_keywords(reg);
  return reg;
}

const Registry& registry() {
  static const Registry r = build_registry();
  return r;
}

}  // namespace

bool handle_keyword(const KeywordBlock& block, DeckState& state) {
  const auto it = registry().find(block.name);
  if (it == registry().end()) return false;
  CardReader reader(block, state.long_default, state.params, state.diags);
  it->second(reader, state);
  return true;
}

}  // namespace neckdyn::deck

namespace neckdyn {

std::vector<std::string> registered_keywords() {
  std::vector<std::string> names;
  for (const auto& [name, handler] : deck::registry()) names.push_back(name);
  return names;
}

}  // namespace neckdyn
