// Cross-references: ids named by parts, elements, sets, boundary conditions, loads and output
// requests become dense Model indices, each failure reported at the line that named the id.
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <variant>

#include <fmt/format.h>

#include "ids.hpp"
#include "state.hpp"

namespace neckdyn::deck {

namespace {

bool is_discrete_material(const MaterialData& d) {
  return std::holds_alternative<MatSpringElastic>(d) || std::holds_alternative<MatDamperViscous>(d) ||
         std::holds_alternative<MatSpringElastoplastic>(d) || std::holds_alternative<MatSpringNonlinearElastic>(d) ||
         std::holds_alternative<MatDamperNonlinearViscous>(d) || std::holds_alternative<MatSpringMuscle>(d);
}

std::string at_text(const SourceLoc& l) { return fmt::format("{}:{}", l.file, l.line); }

class Resolver : Lookups {
 public:
  explicit Resolver(DeckState& s)
      : Lookups(s), parts_(index_by_id(m_.parts)), sections_(index_by_id(m_.sections)),
        materials_(index_by_id(m_.materials)), hourglasses_(index_by_id(m_.hourglasses)),
        curves_(index_by_id(m_.curves)), node_sets_(index_by_id(m_.node_sets)),
        part_sets_(index_by_id(m_.part_sets)), solids_(index_by_id(m_.solids)),
        discrete_sections_(index_by_id(m_.discrete_sections)), discretes_(index_by_id(m_.discretes)),
        nodal_rigids_(index_by_id(m_.nodal_rigid_bodies)), beam_sections_(index_by_id(m_.beam_sections)),
        coordinate_systems_(index_by_id(m_.coordinate_systems)), shell_sections_(index_by_id(m_.shell_sections)) {}

  void run() {
    resolve_coordinate_systems();
    resolve_parts();
    resolve_solids();
    resolve_sets();
    resolve_discretes();
    resolve_beams();
    resolve_point_masses();
    resolve_material_curves();
    resolve_inertias();
    resolve_rigid_bodies();
    assign_rigid_nodes();
    resolve_rigid_loads();
    resolve_spcs();
    resolve_motions();
    resolve_velocities();
    resolve_body_loads();
    resolve_history();
  }

 private:
  const std::vector<int32_t>* node_set(const Ref& r) {
    const int32_t i = find(r, node_sets_, m_.node_sets, "node set");
    return i < 0 ? nullptr : &m_.node_sets[i].nodes;
  }

  // ---------------------------------------------------------------------------------------------
  // Parts, elements, materials
  void resolve_parts() {
    for (size_t i = 0; i < m_.parts.size(); ++i) {
      const PendingPart& p = s_.parts[i];
      Part& part = m_.parts[i];
      // Solid and discrete sections share one id space (a duplicate is reported when read).
      if (const auto it = sections_.find(p.section.id); it != sections_.end()) {
        part.section = it->second;
      } else if (const auto d = discrete_sections_.find(p.section.id); d != discrete_sections_.end()) {
        part.section_discrete = d->second;
      } else if (const auto b = beam_sections_.find(p.section.id); b != beam_sections_.end()) {
        part.section_beam = b->second;
      } else if (const auto sh = shell_sections_.find(p.section.id); sh != shell_sections_.end()) {
        part.section_shell = sh->second;
      } else {
        std::vector<int64_t> ids = ids_of(m_.sections);
        for (const SectionDiscrete& sd : m_.discrete_sections) ids.push_back(sd.id);
        for (const SectionBeam& sb : m_.beam_sections) ids.push_back(sb.id);
        for (const SectionShell& ss : m_.shell_sections) ids.push_back(ss.id);
        missing(p.section, "section", id_list(ids));
      }
      part.material = find(p.material, materials_, m_.materials, "material");
      if (p.hourglass.id != 0) part.hourglass = find(p.hourglass, hourglasses_, m_.hourglasses, "hourglass");
      check_part_material(p, part);
    }
  }

  void check_part_material(const PendingPart& p, const Part& part) {
    if (part.material < 0) return;
    const Material& mat = m_.materials[part.material];
    const bool discrete = is_discrete_material(mat.data);
    if (part.section_discrete >= 0 && !discrete)
      error(p.material,
            fmt::format("part {}: material {} ({}) cannot be used with the discrete section {} (*SECTION_DISCRETE); "
                        "expected a discrete material: *MAT_SPRING_ELASTIC (S01), *MAT_DAMPER_VISCOUS (S02), "
                        "*MAT_SPRING_ELASTOPLASTIC (S03), *MAT_SPRING_NONLINEAR_ELASTIC (S04), "
                        "*MAT_DAMPER_NONLINEAR_VISCOUS (S05) or *MAT_SPRING_MUSCLE (S15)",
                        part.id, mat.id, mat.keyword, p.section.id));
    if (part.section >= 0 && discrete)
      error(p.material,
            fmt::format("part {}: material {} ({}) is a discrete-element material and cannot be used with the solid "
                        "section {} (*SECTION_SOLID); expected *MAT_ELASTIC, *MAT_OGDEN_RUBBER, "
                        "*MAT_QUASILINEAR_VISCOELASTIC or *MAT_RIGID",
                        part.id, mat.id, mat.keyword, p.section.id));
    const bool joint = std::holds_alternative<Mat119>(mat.data);
    if (part.section_beam >= 0 && !joint)
      error(p.material,
            fmt::format("part {}: material {} ({}) cannot be used with the discrete-beam section {} (*SECTION_BEAM "
                        "ELFORM 6); expected *MAT_GENERAL_NONLINEAR_6DOF_DISCRETE_BEAM (*MAT_119)",
                        part.id, mat.id, mat.keyword, p.section.id));
    if (joint && part.section_beam < 0 && (part.section >= 0 || part.section_discrete >= 0))
      error(p.material,
            fmt::format("part {}: material {} ({}) is a discrete-beam material and needs a *SECTION_BEAM with "
                        "ELFORM 6; section {} is a {}", part.id, mat.id, mat.keyword, p.section.id,
                        part.section >= 0 ? "*SECTION_SOLID" : "*SECTION_DISCRETE"));
    if (p.inertia >= 0 && !std::holds_alternative<MatRigid>(mat.data))
      error(p.material, fmt::format("part {}: *PART_INERTIA gives the mass of a rigid body and needs a *MAT_RIGID "
                                    "material; material {} is {}", part.id, mat.id, mat.keyword));
  }

  bool is_rigid_part(int32_t p) const { return p >= 0 && RigidGroups::is_rigid_part(m_, p); }

  // The part of `r` must be rigid: false after reporting (nothing when its material is unknown).
  bool require_rigid(const Ref& r, int32_t p, const std::string& why) {
    if (p < 0 || is_rigid_part(p)) return p >= 0;
    const Part& part = m_.parts[p];
    if (part.material < 0) return false;
    const Material& mat = m_.materials[part.material];
    error(r, fmt::format("part {} is not rigid (its material {} is {}); {}", part.id, mat.id, mat.keyword, why),
          "not rigid");
    return false;
  }

  enum class SectionKind { Solid, Discrete, Beam };

  // An element needs a part whose section is of its own kind. Reports a part with a section of
  // another kind (a part without any section is reported where the part is resolved) and returns
  // whether the part fits.
  template <class Ref>
  bool check_section_kind(const Ref& ref, int64_t element_id, int part, SectionKind wanted) {
    static constexpr const char* kName[] = {"solid", "discrete", "beam"};
    static constexpr const char* kKeyword[] = {"*SECTION_SOLID", "*SECTION_DISCRETE", "*SECTION_BEAM (ELFORM 6)"};
    const Part& pt = m_.parts[part];
    int have = -1;
    int64_t section_id = 0;
    if (pt.section >= 0) {
      have = 0;
      section_id = m_.sections[pt.section].id;
    } else if (pt.section_discrete >= 0) {
      have = 1;
      section_id = m_.discrete_sections[pt.section_discrete].id;
    } else if (pt.section_beam >= 0) {
      have = 2;
      section_id = m_.beam_sections[pt.section_beam].id;
    }
    const int want = static_cast<int>(wanted);
    if (have < 0) return false;
    if (have == want) return true;
    error(ref, fmt::format("element {}: part {} has the {} section {} ({}); a {} element needs a part with a {}",
                           element_id, pt.id, kName[have], section_id, kKeyword[have], kName[want], kKeyword[want]),
          "element kind");
    return false;
  }

  void resolve_solids() {
    for (size_t i = 0; i < m_.solids.size(); ++i) {
      const PendingSolid& p = s_.solids[i];
      SolidElement& e = m_.solids[i];
      e.part = find(p.part, parts_, m_.parts, "part");
      for (size_t k = 0; k < p.nodes.size(); ++k) e.nodes[k] = node(p.nodes[k]);
      if (e.part >= 0) check_section_kind(p.part, e.id, e.part, SectionKind::Solid);
    }
  }

  void resolve_discretes() {
    for (size_t i = 0; i < m_.discretes.size(); ++i) {
      const PendingDiscrete& p = s_.discretes[i];
      DiscreteElement& e = m_.discretes[i];
      e.part = find(p.part, parts_, m_.parts, "part");
      e.n1 = node(p.n1);
      e.n2 = node(p.n2);
      if (e.part >= 0) check_section_kind(p.part, e.id, e.part, SectionKind::Discrete);
      if (e.n1 >= 0 && e.n2 >= 0 && m_.node_x[e.n1] == m_.node_x[e.n2])
        error(p.n2, fmt::format("element {}: nodes {} and {} are at the same position; with VID = 0 the element "
                                "acts along N1-N2, which needs two distinct positions", e.id, p.n1.id, p.n2.id),
              "coincident nodes");
    }
  }

  // ---------------------------------------------------------------------------------------------
  // Coordinate systems and 6-DOF discrete beams (joints)
  using Vec3 = std::array<double, 3>;
  static Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
  static Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
  static Vec3 unit(const Vec3& a) {
    const double n = norm(a);
    return {a[0] / n, a[1] / n, a[2] / n};
  }
  // A direction is degenerate when it is zero or below 1e-9 of the lengths it was made from.
  static bool degenerate(const Vec3& v, double scale) { return !(norm(v) > 1e-9 * scale); }

  void resolve_coordinate_systems() {
    for (size_t i = 0; i < m_.beam_sections.size(); ++i) {
      const Ref& r = s_.beam_sections[i].cid;
      if (r.id != 0) m_.beam_sections[i].cid = find(r, coordinate_systems_, m_.coordinate_systems, "coordinate system");
    }
    for (const PendingCoordinateNodes& p : s_.coordinate_nodes) {
      const int32_t a = node(p.n1), b = node(p.n2), c = node(p.n3);
      if (a < 0 || b < 0 || c < 0) continue;
      CoordinateSystem& cs = m_.coordinate_systems[p.system];
      const Vec3 d = sub(m_.node_x[b], m_.node_x[a]), e = sub(m_.node_x[c], m_.node_x[a]);
      if (degenerate(d, 1.0)) {
        error(p.n2, fmt::format("coordinate system {}: nodes {} and {} are at the same position; N1 -> N2 gives the "
                                "{} axis", cs.id, p.n1.id, p.n2.id, p.dir));
        continue;
      }
      const Vec3 normal = cross(d, e);  // normal of the plane of N1 N2 N3
      if (degenerate(normal, norm(d) * norm(e))) {
        error(p.n3, fmt::format("coordinate system {}: node {} lies on the line through nodes {} and {}; it must "
                                "fix the plane of the axes", cs.id, p.n3.id, p.n1.id, p.n2.id));
        continue;
      }
      // DIR X: x = N1->N2, N3 in the x-y plane; Y: y = N1->N2, N3 in y-z; Z: z = N1->N2, N3 in z-x.
      const int k = p.dir == 'Y' ? 1 : p.dir == 'Z' ? 2 : 0;
      const Vec3 along = unit(d), third = unit(normal);
      cs.axes[k] = along;
      cs.axes[(k + 2) % 3] = third;
      cs.axes[(k + 1) % 3] = cross(third, along);
      cs.origin = m_.node_x[a];
    }
  }

  void resolve_beams() {
    for (size_t i = 0; i < m_.beams.size(); ++i) {
      const PendingBeam& p = s_.beams[i];
      BeamElement& e = m_.beams[i];
      e.part = find(p.part, parts_, m_.parts, "part");
      e.n1 = node(p.n1);
      e.n2 = node(p.n2);
      if (p.n3.id != 0) e.n3 = node(p.n3);
      if (e.part < 0) continue;
      const Part& part = m_.parts[e.part];
      if (!check_section_kind(p.part, e.id, e.part, SectionKind::Beam)) continue;
      if (e.n1 < 0 || e.n2 < 0 || (p.n3.id != 0 && e.n3 < 0)) continue;
      const SectionBeam& sec = m_.beam_sections[part.section_beam];
      if (sec.cid >= 0) {
        e.axes0 = m_.coordinate_systems[sec.cid].axes;
        continue;
      }
      const Vec3 d = sub(m_.node_x[e.n2], m_.node_x[e.n1]);
      const double length = norm(d);
      const bool zero_length = degenerate(d, 1.0);
      if (zero_length) {
        error(p.n2, fmt::format("element {}: nodes {} and {} are at the same position and section {} has CID = 0; the "
                                "local axes are undefined (give CID on *SECTION_BEAM card 2)", e.id, p.n1.id, p.n2.id,
                                sec.id),
              "undefined orientation");
        continue;
      }
      const Vec3 r = unit(d);
      Vec3 s{};
      if (e.n3 >= 0) {
        const Vec3 q = sub(m_.node_x[e.n3], m_.node_x[e.n1]);
        const Vec3 t = cross(d, q);
        if (degenerate(t, length * norm(q))) {
          error(p.n3, fmt::format("element {}: orientation node {} lies on the line through nodes {} and {}; it must "
                                  "fix the r-s plane", e.id, p.n3.id, p.n1.id, p.n2.id),
                "undefined orientation");
          continue;
        }
        s = cross(unit(t), r);
      } else {
        // No CID, no N3: s from the global axis least aligned with r (the first one on a tie).
        int k = 0;
        for (int j = 1; j < 3; ++j)
          if (std::abs(r[j]) < std::abs(r[k])) k = j;
        Vec3 g{0, 0, 0};
        g[k] = 1.0;
        s = unit(Vec3{g[0] - r[k] * r[0], g[1] - r[k] * r[1], g[2] - r[k] * r[2]});
      }
      e.axes0 = {r, s, cross(r, s)};
    }
  }

  void resolve_point_masses() {
    for (size_t i = 0; i < m_.point_masses.size(); ++i) {
      const PendingPointMass& p = s_.point_masses[i];
      m_.point_masses[i].node = node(p.node);
      if (p.part.id != 0) m_.point_masses[i].part = find(p.part, parts_, m_.parts, "part");
    }
  }

  void resolve_material_curves() {
    for (const PendingCurveUse& u : s_.curve_uses)
      if (const int32_t c = find(u.curve, curves_, m_.curves, "curve"); c >= 0) u.set(m_, c);
  }

  void resolve_inertias() {
    for (size_t i = 0; i < m_.part_inertias.size(); ++i) {
      const Ref& r = s_.inertias[i].node;
      if (r.id == 0) continue;
      PartInertia& in = m_.part_inertias[i];
      in.node = node(r);
      if (in.node < 0) continue;
      in.xc = m_.node_x[in.node][0];
      in.yc = m_.node_x[in.node][1];
      in.zc = m_.node_x[in.node][2];
    }
  }

  // ---------------------------------------------------------------------------------------------
  // Rigid bodies. Body keys: a part index, or parts.size() + a nodal rigid body index; merged
  // parts are one body (RigidGroups).
  int32_t body_root(int32_t k) const {
    const int32_t np = static_cast<int32_t>(m_.parts.size());
    return k < np ? s_.rigid_groups->root(k) : k;
  }

  std::string body_name(int32_t k) const {
    const int32_t np = static_cast<int32_t>(m_.parts.size());
    if (k < np) return fmt::format("rigid part {}", m_.parts[k].id);
    return fmt::format("nodal rigid body {}", m_.nodal_rigid_bodies[k - np].id);
  }

  void resolve_rigid_bodies() {
    const std::string merge_why = "*CONSTRAINED_RIGID_BODIES merges *MAT_RIGID parts";
    for (size_t i = 0; i < m_.rigid_merges.size(); ++i) {
      const PendingMerge& p = s_.merges[i];
      RigidMerge& mg = m_.rigid_merges[i];
      mg.lead = find(p.lead, parts_, m_.parts, "part");
      mg.constrained = find(p.constrained, parts_, m_.parts, "part");
      require_rigid(p.lead, mg.lead, merge_why);
      require_rigid(p.constrained, mg.constrained, merge_why);
    }
    s_.rigid_groups.emplace(m_);  // the merges of two rigid parts

    for (size_t i = 0; i < m_.extra_nodes.size(); ++i) {
      const PendingExtraNodes& p = s_.extra_nodes[i];
      ExtraNodes& e = m_.extra_nodes[i];
      e.part = find(p.part, parts_, m_.parts, "part");
      require_rigid(p.part, e.part, "extra nodes can only be added to a *MAT_RIGID part");
      e.nodes = targets(p.is_set, p.target);
    }

    for (size_t i = 0; i < m_.nodal_rigid_bodies.size(); ++i) {
      const PendingNodalRigid& p = s_.nodal_rigids[i];
      NodalRigidBody& b = m_.nodal_rigid_bodies[i];
      if (const auto it = parts_.find(b.id); it != parts_.end())
        error(p.id, fmt::format("nodal rigid body id {} is also the id of the part defined at {}; the PID of a nodal "
                                "rigid body must differ from every *PART id", b.id, at_text(m_.parts[it->second].loc)));
      if (const auto* nodes = node_set(p.set)) {
        b.nodes = *nodes;
        if (b.nodes.empty())
          error(p.set, fmt::format("node set {} has no nodes; a nodal rigid body needs at least one node", p.set.id));
      }
      if (p.pnode.id != 0) b.pnode = node(p.pnode);
    }
  }

  struct Claim {
    int32_t body = -1;
    std::string source;  // e.g. "*ELEMENT_SOLID 3 at box.k:20"
  };

  // Records that node `n` belongs to `body` through `claim` (an index into claims_); reports a
  // node already in another body.
  void claim_node(int32_t n, size_t claim, const Ref& where) {
    if (n < 0) return;
    if (rigid_claim_[n] < 0) {
      rigid_claim_[n] = static_cast<int32_t>(claim);
      return;
    }
    const Claim& first = claims_[rigid_claim_[n]];
    const Claim& now = claims_[claim];
    if (body_root(first.body) == body_root(now.body)) return;
    error(where, fmt::format("node {} belongs to two rigid bodies: {} ({}) and {} ({}); a node may belong to one "
                             "rigid body only (merge rigid parts with *CONSTRAINED_RIGID_BODIES)",
                             m_.node_ids[n], body_name(now.body), now.source, body_name(first.body), first.source),
          "node in two rigid bodies");
  }

  void assign_rigid_nodes() {
    rigid_claim_.assign(m_.node_ids.size(), -1);
    for (size_t i = 0; i < m_.solids.size(); ++i) {
      const SolidElement& e = m_.solids[i];
      if (!is_rigid_part(e.part)) continue;
      claims_.push_back(Claim{e.part, fmt::format("its *ELEMENT_SOLID {} at {}", e.id, at_text(e.loc))});
      const PendingSolid& p = s_.solids[i];
      for (size_t k = 0; k < p.nodes.size(); ++k) claim_node(e.nodes[k], claims_.size() - 1, p.nodes[k]);
    }
    for (size_t i = 0; i < m_.extra_nodes.size(); ++i) {
      const ExtraNodes& e = m_.extra_nodes[i];
      if (!is_rigid_part(e.part)) continue;
      claims_.push_back(Claim{e.part, fmt::format("{} at {}", s_.extra_nodes[i].target.keyword, at_text(e.loc))});
      for (int32_t n : e.nodes) claim_node(n, claims_.size() - 1, s_.extra_nodes[i].target);
    }
    const int32_t np = static_cast<int32_t>(m_.parts.size());
    for (size_t i = 0; i < m_.nodal_rigid_bodies.size(); ++i) {
      const NodalRigidBody& b = m_.nodal_rigid_bodies[i];
      claims_.push_back(Claim{np + static_cast<int32_t>(i),
                              fmt::format("{} at {}", s_.nodal_rigids[i].set.keyword, at_text(b.loc))});
      for (int32_t n : b.nodes) claim_node(n, claims_.size() - 1, s_.nodal_rigids[i].set);
      claim_node(b.pnode, claims_.size() - 1, s_.nodal_rigids[i].pnode);
    }
  }

  // The body that node n belongs to (a body key), -1 when none.
  int32_t rigid_body_of(int32_t n) const { return rigid_claim_[n] < 0 ? -1 : claims_[rigid_claim_[n]].body; }

  // A PID naming a rigid body: the rigid part's index, or -1 for a nodal rigid body (ok stays
  // true) or after an error (ok becomes false).
  int32_t rigid_target(const Ref& r, bool& ok) {
    ok = true;
    if (const auto it = parts_.find(r.id); it != parts_.end()) {
      ok = require_rigid(r, it->second, fmt::format("{} needs a *MAT_RIGID part or a nodal rigid body", r.keyword));
      return it->second;
    }
    if (nodal_rigids_.count(r.id)) return -1;
    std::vector<int64_t> rigid;
    for (size_t p = 0; p < m_.parts.size(); ++p)
      if (is_rigid_part(static_cast<int32_t>(p))) rigid.push_back(m_.parts[p].id);
    error(r, fmt::format("{} {} is neither a part nor a nodal rigid body (rigid parts: {}; nodal rigid bodies: {})",
                         r.field, r.id, id_list(rigid), defined_list(m_.nodal_rigid_bodies)),
          "undefined rigid body");
    ok = false;
    return -1;
  }

  void resolve_rigid_loads() {
    bool ok = true;
    for (size_t i = 0; i < m_.prescribed_rigid.size(); ++i) {
      const PendingRigidMotion& p = s_.rigid_motions[i];
      m_.prescribed_rigid[i].part = rigid_target(p.rigid, ok);
      m_.prescribed_rigid[i].curve = find(p.curve, curves_, m_.curves, "curve");
    }
    for (const Ref& r : s_.rigid_velocities) rigid_target(r, ok);
  }

  // Reports nodal constraints (SPC, prescribed motion) on nodes of rigid bodies, once per line.
  void reject_rigid_nodes(const Ref& r, const std::vector<int32_t>& nodes, const std::string& what,
                          const std::string& instead) {
    int32_t first = -1;
    size_t count = 0;
    for (int32_t n : nodes) {
      if (rigid_body_of(n) < 0) continue;
      if (first < 0) first = n;
      ++count;
    }
    if (first < 0) return;
    const std::string more = count > 1 ? fmt::format(" ({} of its nodes are in rigid bodies)", count) : "";
    error(r, fmt::format("node {} belongs to {}: {} on a node of a rigid body is not supported{}; {}",
                         m_.node_ids[first], body_name(rigid_body_of(first)), what, more, instead),
          "rigid node constrained");
  }

  void resolve_sets() {
    for (size_t i = 0; i < m_.node_sets.size(); ++i)
      for (const Ref& r : s_.node_sets[i].members)
        if (const int32_t n = node(r); n >= 0) m_.node_sets[i].nodes.push_back(n);
    for (size_t i = 0; i < m_.part_sets.size(); ++i)
      for (const Ref& r : s_.part_sets[i].members)
        if (const int32_t p = find(r, parts_, m_.parts, "part"); p >= 0) m_.part_sets[i].parts.push_back(p);
  }

  std::vector<int32_t> targets(bool is_set, const Ref& r) {
    if (!is_set) {
      const int32_t n = node(r);
      return n < 0 ? std::vector<int32_t>{} : std::vector<int32_t>{n};
    }
    const auto* nodes = node_set(r);
    return nodes ? *nodes : std::vector<int32_t>{};
  }

  void constrain(int32_t n, const std::array<bool, 3>& dof) {
    if (!dof[0] && !dof[1] && !dof[2]) return;
    auto [it, inserted] = spc_of_node_.emplace(n, m_.spcs.size());
    if (inserted) m_.spcs.push_back(Spc{n, {false, false, false}});
    Spc& spc = m_.spcs[it->second];
    for (int d = 0; d < 3; ++d) spc.dof[d] = spc.dof[d] || dof[d];
  }

  void resolve_spcs() {
    const std::string instead =
        "constrain the body instead (*MAT_RIGID CMO = 1 with CON1/CON2, or *BOUNDARY_PRESCRIBED_MOTION_RIGID)";
    for (size_t n = 0; n < s_.node_tc.size(); ++n) constrain(static_cast<int32_t>(n), s_.node_tc[n]);
    for (const auto& [n, ref] : s_.node_constraint_where)
      reject_rigid_nodes(ref, {n}, "a *NODE constraint (TC/RC)", instead);
    for (const PendingSpc& p : s_.spcs) {
      const std::vector<int32_t> nodes = targets(p.is_set, p.target);
      if (p.dof[0] || p.dof[1] || p.dof[2] || p.rotational) reject_rigid_nodes(p.target, nodes, "an SPC", instead);
      for (int32_t n : nodes) constrain(n, p.dof);
    }
  }

  void resolve_motions() {
    for (const PendingMotion& p : s_.motions) {
      const int32_t curve = find(p.curve, curves_, m_.curves, "curve");
      const std::vector<int32_t> nodes = targets(p.is_set, p.target);
      reject_rigid_nodes(p.target, nodes, "a prescribed nodal motion",
                         "prescribe the motion of the body with *BOUNDARY_PRESCRIBED_MOTION_RIGID");
      for (int32_t n : nodes) {
        PrescribedMotionNode pm = p.motion;
        pm.node = n;
        pm.curve = curve;
        m_.prescribed.push_back(pm);
      }
    }
  }

  void set_velocity(int32_t n, const std::array<double, 3>& v) {
    auto [it, inserted] = velocity_of_node_.emplace(n, m_.initial_velocities.size());
    if (inserted) m_.initial_velocities.push_back(InitialVelocity{n, {0, 0, 0}});
    InitialVelocity& iv = m_.initial_velocities[it->second];
    for (int d = 0; d < 3; ++d) iv.v[d] = v[d];
  }

  void resolve_velocities() {
    for (const PendingVelocity& p : s_.velocities) {
      std::vector<int32_t> nodes;
      if (p.all_nodes) {
        for (size_t n = 0; n < m_.node_ids.size(); ++n) nodes.push_back(static_cast<int32_t>(n));
      } else {
        nodes = targets(!p.single_node, p.target);
      }
      std::vector<int32_t> exempt;
      if (p.exempt.id != 0)
        if (const auto* ex = node_set(p.exempt)) exempt = *ex;
      std::sort(exempt.begin(), exempt.end());
      for (int32_t n : nodes)
        set_velocity(n, std::binary_search(exempt.begin(), exempt.end(), n) ? p.v_exempt : p.v);
    }
  }

  void resolve_body_loads() {
    for (size_t i = 0; i < m_.body_loads.size(); ++i)
      m_.body_loads[i].curve = find(s_.body_loads[i].curve, curves_, m_.curves, "curve");
  }

  void resolve_history() {
    for (const PendingHistoryNode& h : s_.history_nodes)
      for (int32_t n : targets(h.is_set, h.target)) m_.outputs.history_nodes.push_back(n);
    for (const Ref& r : s_.history_solids)
      if (const int32_t e = find(r, solids_, m_.solids, "element"); e >= 0)
        m_.outputs.history_solids.push_back(e);
    for (const Ref& r : s_.history_discretes)
      if (const int32_t e = find(r, discretes_, m_.discretes, "discrete element"); e >= 0)
        m_.outputs.history_discretes.push_back(e);
  }

  IdMap parts_, sections_, materials_, hourglasses_, curves_, node_sets_, part_sets_, solids_,
      discrete_sections_, discretes_, nodal_rigids_, beam_sections_, coordinate_systems_, shell_sections_;
  std::unordered_map<int32_t, size_t> spc_of_node_, velocity_of_node_;
  std::vector<Claim> claims_;
  std::vector<int32_t> rigid_claim_;  // per node: index into claims_, -1 when in no rigid body
};

void whole_deck_checks(DeckState& s, const std::string& deck_path) {
  const Where deck{deck_path, 0, 0};
  for (const std::string& name : s.params.unused_overrides())
    s.diags.error(deck, "", "", fmt::format("--set {}: the deck defines no *PARAMETER named {}", name, name));
  if (!s.model.termination.given)
    s.diags.error(deck, "*CONTROL_TERMINATION", "",
                  "missing *CONTROL_TERMINATION (ENDTIM, the end time of the run, is mandatory)");
  if (s.model.node_ids.empty()) s.diags.error(deck, "*NODE", "", "the deck defines no nodes");
}

}  // namespace

void resolve_references(DeckState& state, const std::string& deck_path) {
  Resolver(state).run();
  resolve_contact_references(state);
  whole_deck_checks(state, deck_path);
  Model& m = state.model;
  if (state.d3plot_npltc > 0 && m.termination.given)
    m.outputs.d3plot.dt = m.termination.endtim / static_cast<double>(state.d3plot_npltc);
  m.parameters = state.params.in_force();
  m.deck_path = deck_path;
}

}  // namespace neckdyn::deck
