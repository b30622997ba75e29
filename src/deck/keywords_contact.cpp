// Keyword handlers for surfaces and contact: *SECTION_SHELL, *ELEMENT_SHELL(_THICKNESS),
// *MAT_NULL, *SET_SEGMENT, the *CONTACT_ interfaces and *DATABASE_RCFORC / *DATABASE_SLEOUT; and
// the resolution of their references (resolve_contact_references, after the parts and sets).
#include <cmath>

#include <fmt/format.h>

#include "handlers.hpp"
#include "ids.hpp"

namespace neckdyn::deck {

namespace {

const Range kFlag = Range::closed(0, 1);

// ---------------------------------------------------------------------------------------------
// *SECTION_SHELL
void read_section_shell(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec card1{I("SECID").req().in(Range::positive()), I("ELFORM").def(2), F("SHRF"), F("NIP"),
                              F("PROPT"), F("QR/IRID"), I("ICOMP"), I("SETYP")};
  static const CardSpec card2{F("T1").in(Range::non_negative()), F("T2").in(Range::non_negative()),
                              F("T3").in(Range::non_negative()), F("T4").in(Range::non_negative()), F("NLOC"),
                              F("MAREA"), F("IDOF"), F("EDGSET")};
  while (r.has_data()) {
    title_if(r, titled);
    const Card c = r.next(card1);
    const Card c2 = r.next(card2);
    if (!c.ok() || !c2.ok()) continue;
    bool bad = false;
    if (c.integer("ICOMP") != 0) {
      r.error(c.where("ICOMP"), "ICOMP",
              "ICOMP = 1 (composite layers with angle cards) is not supported; shells are rigid bodies or null "
              "contact skins here, give ICOMP = 0");
      bad = true;
    }
    bad |= reject_nonzero(r, c2, "NLOC", "reference-surface offsets are not available");
    bad |= reject_nonzero(r, c2, "MAREA", "non-structural mass is not available");
    if (bad || !s.section_ids.claim(c.integer("SECID"), c.where("SECID"), r, "SECID")) continue;
    SectionShell sec;
    sec.id = c.integer("SECID");
    sec.elform = static_cast<int>(c.integer("ELFORM"));
    const double t1 = c2.real("T1");
    sec.t = {t1, c2.blank("T2") || c2.real("T2") == 0.0 ? t1 : c2.real("T2"),
             c2.blank("T3") || c2.real("T3") == 0.0 ? t1 : c2.real("T3"),
             c2.blank("T4") || c2.real("T4") == 0.0 ? t1 : c2.real("T4")};
    sec.loc = loc_of(c);
    s.model.shell_sections.push_back(sec);
  }
}

// ---------------------------------------------------------------------------------------------
// *ELEMENT_SHELL, *ELEMENT_SHELL_THICKNESS
void read_element_shell(CardReader& r, DeckState& s, bool thickness) {
  static const CardSpec spec{I("EID", 8).req().in(Range::positive()), I("PID", 8).req().in(Range::positive()),
                             I("N1", 8).req().in(Range::positive()), I("N2", 8).req().in(Range::positive()),
                             I("N3", 8).req().in(Range::positive()), I("N4", 8).in(Range::non_negative()),
                             I("N5", 8).in(Range::non_negative()), I("N6", 8).in(Range::non_negative()),
                             I("N7", 8).in(Range::non_negative()), I("N8", 8).in(Range::non_negative())};
  static const CardSpec thick{F("THIC1", 16).in(Range::non_negative()), F("THIC2", 16).in(Range::non_negative()),
                              F("THIC3", 16).in(Range::non_negative()), F("THIC4", 16).in(Range::non_negative()),
                              F("BETA", 16)};
  while (r.skip_blank_lines()) {
    const Card c = r.next(spec);
    std::optional<Card> t;
    if (thickness) t = r.next(thick);
    if (!c.ok() || (t && !t->ok())) continue;
    const int64_t eid = c.integer("EID");
    bool bad = false;
    for (const char* f : {"N5", "N6", "N7", "N8"})
      if (c.integer(f) != 0) {
        r.error(c.where(f), f,
                fmt::format("element {}: {} (higher-order shells) is not supported; give 3 or 4 nodes", eid, f));
        bad = true;
        break;
      }
    if (bad || !s.shell_ids.claim(eid, c.where("EID"), r, "EID")) continue;
    ShellElement e;
    e.id = eid;
    e.loc = loc_of(c);
    if (t) e.thickness = {t->real("THIC1"), t->real("THIC2"), t->real("THIC3"), t->real("THIC4")};
    PendingShell p;
    p.part = ref_of(c, "PID", r);
    const bool tri = c.integer("N4") == 0;
    for (int k = 0; k < 4; ++k) p.nodes[k] = ref_of(c, fmt::format("N{}", tri && k == 3 ? 3 : k + 1), r);
    s.model.shells.push_back(e);
    s.shells.push_back(p);
  }
}

// ---------------------------------------------------------------------------------------------
// *MAT_NULL: on shells, a contact skin with mass and no stiffness
void read_mat_null(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec spec{I("MID").req().in(Range::positive()), F("RO").in(Range::non_negative()), F("PC"),
                             F("MU"), F("TEROD"), F("CEROD"), F("YM"), F("PR")};
  title_if(r, titled);
  const Card c = r.next(spec);
  r.expect_end();
  if (!c.ok()) return;
  bool bad = reject_nonzero(r, c, "PC", "pressure cutoff needs an equation of state, which is not available");
  if (c.real("PR") < 0.0 || c.real("PR") >= 0.5) {
    r.error(c.where("PR"), "PR", fmt::format("PR = {} must satisfy 0 <= PR < 0.5", c.text("PR")));
    bad = true;
  }
  if (!bad) add_material(r, s, c, "*MAT_NULL", MatNull{c.real("RO"), c.real("YM"), c.real("PR")});
}

// ---------------------------------------------------------------------------------------------
// *SET_SEGMENT
void read_set_segment(CardReader& r, DeckState& s, bool titled) {
  static const CardSpec head{I("SID").req().in(Range::positive()), F("DA1"), F("DA2"), F("DA3"), F("DA4"),
                             A("SOLVER")};
  static const CardSpec row{I("N1").req().in(Range::positive()), I("N2").req().in(Range::positive()),
                            I("N3").req().in(Range::positive()), I("N4").in(Range::non_negative()), F("A1"),
                            F("A2"), F("A3"), F("A4")};
  title_if(r, titled);
  const Card c = r.next(head);
  PendingSegmentSet pend;
  while (r.skip_blank_lines()) {
    const Card g = r.next(row);
    if (!g.ok()) continue;
    const bool tri = g.integer("N4") == 0;
    pend.segments.push_back({ref_of(g, "N1", r), ref_of(g, "N2", r), ref_of(g, "N3", r),
                             ref_of(g, tri ? "N3" : "N4", r)});
  }
  if (!c.ok() || !s.segment_set_ids.claim(c.integer("SID"), c.where("SID"), r, "SID")) return;
  s.model.segment_sets.push_back(SegmentSet{c.integer("SID"), {}, loc_of(c)});
  s.segment_sets.push_back(std::move(pend));
}

// ---------------------------------------------------------------------------------------------
// *CONTACT_...
// The set type codes each side accepts (LS-DYNA SSTYP/MSTYP): 0 segment set, 2 part set,
// 3 part, 4 node set.
bool check_set_type(CardReader& r, const Card& c, const std::string& field, bool node_set_ok) {
  const int64_t v = c.integer(field);
  if (v == 0 || v == 2 || v == 3 || (v == 4 && node_set_ok)) return true;
  r.error(c.where(field), field,
          fmt::format("{} {} is not supported here (supported: 0 segment set, 2 part set, 3 part{})", field, v,
                      node_set_ok ? ", 4 node set" : ""));
  return false;
}

void read_contact(CardReader& r, DeckState& s, ContactInterface::Type type, bool with_id) {
  static const CardSpec id_card{I("CID"), A("HEADING", 70)};
  static const CardSpec card1{I("SSID").in(Range::non_negative()), I("MSID").in(Range::non_negative()), I("SSTYP"),
                              I("MSTYP"), I("SBOXID"), I("MBOXID"), I("SPR"), I("MPR")};
  static const CardSpec card2{F("FS").in(Range::non_negative()), F("FD").in(Range::non_negative()),
                              F("DC").in(Range::non_negative()), F("VC").in(Range::non_negative()),
                              F("VDC").in(Range::closed(0, 100)), I("PENCHK"), F("BT"), F("DT")};
  static const CardSpec card3{F("SFS"), F("SFM"), F("SST"), F("MST"), F("SFST"), F("SFMT"), F("FSF"), F("VSF")};
  static const CardSpec card_a{I("SOFT"), F("SOFSCL").in(Range::non_negative()), I("LCIDAB"), F("MAXPAR"),
                               I("SBOPT"), I("DEPTH"), I("BSORT"), I("FRCFRQ")};
  static const CardSpec card_b{F("PENMAX"), I("THKOPT"), I("SHLTHK"), I("SNLOG"), I("ISYM"), I("I2D3D"),
                               F("SLDTHK"), F("SLDSTF")};
  static const CardSpec card_c{I("IGAP").def(1), I("IGNORE"), F("DPRFAC"), F("DTSTIF"), F("UNUSED5"), F("UNUSED6"),
                               F("FLANGL"), I("CID_RCF")};
  using T = ContactInterface::Type;
  const bool single = type == T::SingleSurface;
  // One interface per keyword block (as LS-DYNA reads it): the ID card, cards 1-3, then the
  // optional cards A, B, C while lines are left; a line after card C is an error.
  {
    ContactInterface ci;
    ci.type = type;
    ci.keyword = r.keyword();
    if (with_id) {
      const Card id = r.next(id_card);
      ci.id = id.integer("CID");
      ci.heading = id.text("HEADING");
    }
    const Card c1 = r.next(card1);
    const Card c2 = r.next(card2);
    const Card c3 = r.next(card3);
    // Optional cards A, B, C follow in this order while lines are left (LS-DYNA reads them
    // when present).
    std::optional<Card> ca, cb, cc;
    if (r.has_data()) ca = r.next(card_a);
    if (r.has_data()) cb = r.next(card_b);
    if (r.has_data()) cc = r.next(card_c);
    r.expect_end();
    bool bad = !c1.ok() || !c2.ok() || !c3.ok() || (ca && !ca->ok()) || (cb && !cb->ok()) || (cc && !cc->ok());
    if (!c1.ok()) return;
    const bool nodes_slave = type == T::NodesToSurface;
    bad |= !check_set_type(r, c1, "SSTYP", nodes_slave);
    if (!single) bad |= !check_set_type(r, c1, "MSTYP", false);
    if (c1.integer("SSID") == 0) {
      r.error(c1.where("SSID"), "SSID", "SSID = 0 (all parts) is not supported; name a part, part set, segment "
                                        "set or node set");
      bad = true;
    }
    if (!single && c1.integer("MSID") == 0) {
      r.error(c1.where("MSID"), "MSID", "MSID = 0 is not supported; name the master part, part set or segment set");
      bad = true;
    }
    bad |= reject_nonzero(r, c1, "SBOXID", "contact boxes are not available");
    bad |= reject_nonzero(r, c1, "MBOXID", "contact boxes are not available");
    if (c2.ok()) {
      if (c2.integer("PENCHK") != 0) {
        r.error(c2.where("PENCHK"), "PENCHK",
                fmt::format("PENCHK {} is not supported (supported: 0; automatic contacts release nodes beyond "
                            "the penetration limit of docs/keywords.md)", c2.integer("PENCHK")));
        bad = true;
      }
      if (c2.real("FD") > c2.real("FS") && c2.real("FS") > 0.0) {
        r.error(c2.where("FD"), "FD",
                fmt::format("FD = {} exceeds FS = {}; the dynamic friction coefficient must not exceed the static one",
                            c2.text("FD"), c2.text("FS")));
        bad = true;
      }
    }
    if (ca) {
      const int64_t soft = ca->integer("SOFT");
      if (soft != 0 && soft != 1) {
        r.error(ca->where("SOFT"), "SOFT",
                fmt::format("SOFT {} is not supported (supported: 0 penalty from the segment's stiffness, 1 from "
                            "the nodal mass and the time step)", soft));
        bad = true;
      }
      bad |= reject_nonzero(r, *ca, "LCIDAB", "airbag curves are not available");
      const int64_t frcfrq = ca->integer("FRCFRQ");
      if (frcfrq > 1) {
        r.error(ca->where("FRCFRQ"), "FRCFRQ",
                fmt::format("FRCFRQ {} is not supported (supported: 0 or 1, forces every cycle)", frcfrq));
        bad = true;
      }
      if (ca->integer("BSORT") < 0) {
        r.error(ca->where("BSORT"), "BSORT", "BSORT < 0 is not supported; give the number of cycles between searches");
        bad = true;
      }
    }
    if (cb) {
      for (const char* f : {"THKOPT", "SHLTHK", "SNLOG", "ISYM", "I2D3D"})
        bad |= reject_nonzero(r, *cb, f, "only the default treatment is available");
      bad |= reject_nonzero(r, *cb, "SLDSTF", "a solid contact stiffness other than SOFT = 0/1 is not available");
      if (cb->real("PENMAX") < 0.0) {
        r.error(cb->where("PENMAX"), "PENMAX", "PENMAX must be >= 0");
        bad = true;
      }
    }
    if (cc) {
      const int64_t ignore = cc->integer("IGNORE");
      if (ignore < 0 || ignore > 2) {
        r.error(cc->where("IGNORE"), "IGNORE",
                fmt::format("IGNORE {} is not supported (supported: 0 move initially penetrating nodes back, 1 "
                            "keep and track them, 2 as 1 with a report)", ignore));
        bad = true;
      }
      if (cc->integer("IGAP") < 0 || cc->integer("IGAP") > 2) {
        r.error(cc->where("IGAP"), "IGAP", fmt::format("IGAP {} is not valid (expected 0, 1 or 2)", cc->integer("IGAP")));
        bad = true;
      }
      bad |= reject_nonzero(r, *cc, "FLANGL", "flange angles are not available");
      bad |= reject_nonzero(r, *cc, "CID_RCF", "local systems for the resultants are not available");
    }
    if (bad) return;
    ci.fs = c2.real("FS");
    ci.fd = c2.real("FD");
    ci.dc = c2.real("DC");
    ci.vc = c2.real("VC");
    ci.vdc = c2.real("VDC");
    ci.bt = c2.real("BT");
    ci.dt = c2.real("DT") == 0.0 ? 1e20 : c2.real("DT");
    // LS-DYNA: a zero scale factor means the default 1.
    auto one_if_zero = [](double v) { return v == 0.0 ? 1.0 : v; };
    ci.sfs = one_if_zero(c3.real("SFS"));
    ci.sfm = one_if_zero(c3.real("SFM"));
    ci.sst = c3.real("SST");
    ci.mst = c3.real("MST");
    ci.sfst = one_if_zero(c3.real("SFST"));
    ci.sfmt = one_if_zero(c3.real("SFMT"));
    ci.fsf = one_if_zero(c3.real("FSF"));
    ci.vsf = one_if_zero(c3.real("VSF"));
    if (ca) {
      ci.soft = static_cast<int>(ca->integer("SOFT"));
      ci.sofscl = ca->real("SOFSCL") == 0.0 ? 0.1 : ca->real("SOFSCL");
      ci.bsort = static_cast<int>(ca->integer("BSORT"));
    }
    if (cb) ci.penmax = cb->real("PENMAX");
    if (cc) {
      ci.igap = static_cast<int>(cc->integer("IGAP"));
      ci.ignore = static_cast<int>(cc->integer("IGNORE"));
    }
    ci.loc = loc_of(c1);
    s.model.contacts.push_back(ci);
    PendingContact p;
    p.slave = ref_of(c1, "SSID", r);
    p.master = ref_of(c1, "MSID", r);
    p.sstyp = static_cast<int>(c1.integer("SSTYP"));
    p.mstyp = single ? -1 : static_cast<int>(c1.integer("MSTYP"));
    s.contacts.push_back(p);
  }
}

void add_contact(Registry& reg, const std::string& base, ContactInterface::Type type) {
  reg[base] = [type](CardReader& r, DeckState& s) { read_contact(r, s, type, false); };
  for (const char* opt : {"_ID", "_TITLE"})
    reg[base + opt] = [type](CardReader& r, DeckState& s) { read_contact(r, s, type, true); };
}

// ---------------------------------------------------------------------------------------------
// References

using Vec3 = std::array<double, 3>;

// Area of a quadrilateral (or triangle, n3 = n4) from its diagonals: |d13 x d24| / 2.
double quad_area(const Model& m, const std::array<int32_t, 4>& n) {
  const Vec3& a = m.node_x[n[0]];
  const Vec3& b = m.node_x[n[1]];
  const Vec3& c = m.node_x[n[2]];
  const Vec3& d = m.node_x[n[3]];
  const Vec3 p{c[0] - a[0], c[1] - a[1], c[2] - a[2]}, q{d[0] - b[0], d[1] - b[1], d[2] - b[2]};
  const Vec3 x{p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
  return 0.5 * std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
}

double diagonal_scale(const Model& m, const std::array<int32_t, 4>& n) {
  double d = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const Vec3& a = m.node_x[n[i]];
      const Vec3& b = m.node_x[n[j]];
      d = std::max(d, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    }
  return d;
}

class ContactResolver : Lookups {
 public:
  explicit ContactResolver(DeckState& s)
      : Lookups(s), parts_(index_by_id(m_.parts)), part_sets_(index_by_id(m_.part_sets)),
        node_sets_(index_by_id(m_.node_sets)), segment_sets_(index_by_id(m_.segment_sets)) {}

  void run() {
    shells();
    solids_in_shell_parts();
    segment_sets();
    contacts();
  }

 private:
  // A degenerate segment is one whose area is below 1e-12 of its squared size.
  bool zero_area(const std::array<int32_t, 4>& n) const {
    const double d = diagonal_scale(m_, n);
    return !(quad_area(m_, n) > 1e-12 * d * d);
  }

  void shells() {
    for (size_t i = 0; i < m_.shells.size(); ++i) {
      const PendingShell& p = s_.shells[i];
      ShellElement& e = m_.shells[i];
      e.part = find(p.part, parts_, m_.parts, "part");
      bool nodes_ok = true;
      for (int k = 0; k < 4; ++k) nodes_ok &= (e.nodes[k] = node(p.nodes[k])) >= 0;
      if (e.part < 0) continue;
      const Part& part = m_.parts[e.part];
      if (part.section_shell < 0) {
        if (part.section >= 0 || part.section_discrete >= 0 || part.section_beam >= 0)
          error(p.part, fmt::format("element {}: part {} has no *SECTION_SHELL; a shell element needs a part with a "
                                    "*SECTION_SHELL", e.id, part.id),
                "element kind");
        continue;
      }
      if (part.material >= 0) {
        const Material& mat = m_.materials[part.material];
        if (!std::holds_alternative<MatRigid>(mat.data) && !std::holds_alternative<MatNull>(mat.data)) {
          error(p.part, fmt::format("element {}: part {} has material {} ({}); deformable shells are not supported "
                                    "(supported shell materials: *MAT_RIGID, *MAT_NULL)",
                                    e.id, part.id, mat.id, mat.keyword),
                "shell material");
          continue;
        }
      }
      const SectionShell& sec = m_.shell_sections[part.section_shell];
      bool given = false;
      for (double t : e.thickness) given |= t > 0.0;
      if (!given) e.thickness = sec.t;
      if (nodes_ok && zero_area(e.nodes))
        error(p.nodes[0], fmt::format("element {}: the shell has zero area (its nodes are coincident or in a line)",
                                      e.id),
              "zero area");
    }
  }

  void solids_in_shell_parts() {
    for (size_t i = 0; i < m_.solids.size(); ++i) {
      const SolidElement& e = m_.solids[i];
      if (e.part < 0 || m_.parts[e.part].section_shell < 0) continue;
      error(s_.solids[i].part, fmt::format("element {}: part {} has the shell section {} (*SECTION_SHELL); a solid "
                                           "element needs a part with a *SECTION_SOLID",
                                           e.id, m_.parts[e.part].id,
                                           m_.shell_sections[m_.parts[e.part].section_shell].id),
            "element kind");
    }
    for (size_t p = 0; p < m_.parts.size(); ++p) {
      const Part& part = m_.parts[p];
      if (part.material < 0 || part.section_shell >= 0) continue;
      const Material& mat = m_.materials[part.material];
      if (std::holds_alternative<MatNull>(mat.data))
        error(s_.parts[p].material,
              fmt::format("part {}: *MAT_NULL {} is supported on shells only (contact skins); this part has no "
                          "*SECTION_SHELL", part.id, mat.id),
              "null material");
    }
  }

  void segment_sets() {
    for (size_t i = 0; i < m_.segment_sets.size(); ++i) {
      SegmentSet& set = m_.segment_sets[i];
      for (const auto& refs : s_.segment_sets[i].segments) {
        std::array<int32_t, 4> n{};
        bool ok = true;
        for (int k = 0; k < 4; ++k) ok &= (n[k] = node(refs[k])) >= 0;
        if (!ok) continue;
        if (zero_area(n)) {
          error(refs[0], fmt::format("segment set {}: the segment {} {} {} {} has zero area (coincident nodes or "
                                     "nodes in a line)", set.id, refs[0].id, refs[1].id, refs[2].id, refs[3].id),
                "zero area");
          continue;
        }
        set.segments.push_back(n);
      }
    }
  }

  ContactSide side(const Ref& r, int type) {
    ContactSide out;
    switch (type) {
      case 0:
        out.kind = ContactSide::Kind::SegmentSet;
        out.index = find(r, segment_sets_, m_.segment_sets, "segment set");
        break;
      case 2:
        out.kind = ContactSide::Kind::PartSet;
        out.index = find(r, part_sets_, m_.part_sets, "part set");
        break;
      case 3:
        out.kind = ContactSide::Kind::Part;
        out.index = find(r, parts_, m_.parts, "part");
        break;
      case 4:
        out.kind = ContactSide::Kind::NodeSet;
        out.index = find(r, node_sets_, m_.node_sets, "node set");
        break;
      default: break;
    }
    return out;
  }

  void contacts() {
    for (size_t i = 0; i < m_.contacts.size(); ++i) {
      const PendingContact& p = s_.contacts[i];
      ContactInterface& ci = m_.contacts[i];
      ci.slave = side(p.slave, p.sstyp);
      if (p.mstyp >= 0) ci.master = side(p.master, p.mstyp);
      // A part used as a surface must have elements with faces: solids or shells.
      for (const auto& [sd, ref] : {std::pair{ci.slave, p.slave}, std::pair{ci.master, p.master}}) {
        if (sd.kind != ContactSide::Kind::Part || sd.index < 0) continue;
        const Part& part = m_.parts[sd.index];
        if (part.section_discrete >= 0 || part.section_beam >= 0)
          error(ref, fmt::format("part {} has discrete or beam elements, which have no surface; a contact surface "
                                 "needs solid or shell elements", part.id),
                "contact surface");
      }
    }
  }

  IdMap parts_, part_sets_, node_sets_, segment_sets_;
};

}  // namespace

void resolve_contact_references(DeckState& state) { ContactResolver(state).run(); }

void add_contact_keywords(Registry& reg) {
  add_titled(reg, "*SECTION_SHELL", read_section_shell);
  reg["*ELEMENT_SHELL"] = [](CardReader& r, DeckState& s) { read_element_shell(r, s, false); };
  reg["*ELEMENT_SHELL_THICKNESS"] = [](CardReader& r, DeckState& s) { read_element_shell(r, s, true); };
  for (const char* n : {"*MAT_NULL", "*MAT_009"}) add_titled(reg, n, read_mat_null);
  add_titled(reg, "*SET_SEGMENT", read_set_segment);
  using T = ContactInterface::Type;
  add_contact(reg, "*CONTACT_AUTOMATIC_NODES_TO_SURFACE", T::NodesToSurface);
  add_contact(reg, "*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", T::SurfaceToSurface);
  add_contact(reg, "*CONTACT_AUTOMATIC_SINGLE_SURFACE", T::SingleSurface);
}

}  // namespace neckdyn::deck
