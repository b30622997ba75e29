// What the keyword handlers build: the Model plus the references still to resolve (ids with
// the place that made the reference), checked after every keyword has been read.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "cards.hpp"
#include "diagnostics.hpp"
#include "neckdyn/model/model.hpp"
#include "neckdyn/model/rigid_groups.hpp"

namespace neckdyn::deck {

// An id that names another entity, with the field that holds it.
struct Ref {
  int64_t id = 0;
  Where where;
  std::string keyword, field;
};

struct PendingPart {
  Ref section, material, hourglass;
  int inertia = -1;  // *PART_INERTIA: index into Model::part_inertias; -1 for a *PART
};

struct PendingSolid {
  Ref part;
  std::vector<Ref> nodes;  // in Model order (8 for Hex8, 6 for Wedge6)
};

struct PendingSet {
  std::vector<Ref> members;
};

struct PendingSpc {
  bool is_set = false;
  Ref target;
  std::array<bool, 3> dof{};
  bool rotational = false;  // DOFRX/DOFRY/DOFRZ given (only checked against rigid bodies)
};

struct PendingMotion {
  bool is_set = false;
  Ref target, curve;
  PrescribedMotionNode motion;
};

struct PendingVelocity {
  bool all_nodes = false;  // *INITIAL_VELOCITY with NSID = 0
  bool single_node = false;
  Ref target;              // node (single_node) or node set
  Ref exempt;              // NSIDEX, id 0 when none
  std::array<double, 3> v{}, v_exempt{};
};

struct PendingBodyLoad {
  Ref curve;
};

struct PendingHistoryNode {
  bool is_set = false;
  Ref target;
};

struct PendingDiscrete {  // parallel to model.discretes
  Ref part, n1, n2;
};

struct PendingPointMass {  // parallel to model.point_masses; part id 0 when none
  Ref node, part;
};

struct PendingInertia {  // parallel to model.part_inertias; NODEID id 0 when none
  Ref node;
};

// A curve named by a material field: `set` stores the curve index into the material.
struct PendingCurveUse {
  Ref curve;
  std::function<void(Model&, int32_t)> set;
};

struct PendingMerge {  // parallel to model.rigid_merges
  Ref lead, constrained;
};

struct PendingExtraNodes {  // parallel to model.extra_nodes
  bool is_set = false;
  Ref part, target;  // target: a node (NID) or a node set (NSID)
};

struct PendingNodalRigid {  // parallel to model.nodal_rigid_bodies
  Ref id, set, pnode;  // pnode id 0 when none
};

struct PendingRigidMotion {  // parallel to model.prescribed_rigid
  Ref rigid, curve;
};

struct PendingBeamSection {  // parallel to model.beam_sections; cid id 0 when none
  Ref cid;
};

struct PendingBeam {  // parallel to model.beams; n3 id 0 when none
  Ref part, n1, n2, n3;
};

struct PendingCoordinateNodes {  // *DEFINE_COORDINATE_NODES, parallel entries: system index
  int32_t system = -1;           // index into model.coordinate_systems
  Ref n1, n2, n3;
  char dir = 'X';
};

// Shells, segment sets and contacts (keywords_contact.cpp), parallel to their Model vectors.
struct PendingShell {
  Ref part;
  std::array<Ref, 4> nodes;
};
struct PendingSegmentSet {
  std::vector<std::array<Ref, 4>> segments;
};
struct PendingContact {
  Ref slave, master;  // SSID, MSID (id 0 for none)
  int sstyp = 0, mstyp = 0;
};

// First definitions of ids of one kind, for duplicate checks.
class IdBook {
 public:
  explicit IdBook(std::string what) : what_(std::move(what)) {}
  // True when `id` is new; otherwise reports the duplicate and returns false.
  bool claim(int64_t id, const Where& where, CardReader& reader, const std::string& field);

 private:
  std::string what_;
  std::unordered_map<int64_t, Where> first_;
};

struct DeckState {
  DeckState(const ReadOptions& options, Diagnostics& d) : params(options.parameter_overrides), diags(d) {}

  Model model;
  ParameterTable params;
  Diagnostics& diags;
  bool long_default = false;

  IdBook node_ids{"node"}, solid_ids{"element"}, part_ids{"part"}, material_ids{"material"},
      section_ids{"section"}, hourglass_ids{"hourglass"}, curve_ids{"curve"},
      node_set_ids{"node set"}, part_set_ids{"part set"}, discrete_ids{"discrete element"},
      mass_ids{"mass element"}, nodal_rigid_ids{"nodal rigid body"}, beam_ids{"beam element"},
      coordinate_ids{"coordinate system"}, shell_ids{"shell element"}, segment_set_ids{"segment set"};

  std::vector<PendingPart> parts;          // parallel to model.parts
  std::vector<PendingSolid> solids;        // parallel to model.solids
  std::vector<PendingSet> node_sets;       // parallel to model.node_sets
  std::vector<PendingSet> part_sets;       // parallel to model.part_sets
  std::vector<PendingSpc> spcs;
  std::vector<PendingMotion> motions;
  std::vector<PendingVelocity> velocities;  // in deck order: later ones override
  std::vector<PendingBodyLoad> body_loads;  // parallel to model.body_loads
  std::vector<PendingHistoryNode> history_nodes;
  std::vector<Ref> history_solids;
  std::vector<std::array<bool, 3>> node_tc;  // *NODE TC constraints, parallel to model nodes
  std::unordered_map<int32_t, Ref> node_constraint_where;  // nodes with TC or RC != 0: that field
  std::vector<PendingDiscrete> discretes;
  std::vector<PendingPointMass> point_masses;
  std::vector<PendingInertia> inertias;
  std::vector<PendingCurveUse> curve_uses;
  std::vector<PendingMerge> merges;
  // Which parts form one rigid body: made once the merges are resolved (resolve.cpp), used by
  // the node claims and the directives.
  std::optional<RigidGroups> rigid_groups;
  std::vector<PendingExtraNodes> extra_nodes;
  std::vector<PendingNodalRigid> nodal_rigids;
  std::vector<PendingRigidMotion> rigid_motions;
  std::vector<Ref> rigid_velocities;  // parallel to model.initial_velocities_rigid
  std::vector<Ref> history_discretes;
  std::vector<PendingBeamSection> beam_sections;
  std::vector<PendingBeam> beams;
  std::vector<PendingCoordinateNodes> coordinate_nodes;
  std::vector<PendingShell> shells;
  std::vector<PendingSegmentSet> segment_sets;
  std::vector<PendingContact> contacts;
  int64_t d3plot_npltc = 0;
};

// Reads one keyword block into the state; false when the keyword is not supported.
bool handle_keyword(const KeywordBlock& block, DeckState& state);

// Resolves every pending reference into Model indices and runs the whole-deck checks.
void resolve_references(DeckState& state, const std::string& deck_path);
// The shells', segment sets' and contacts' references (keywords_contact.cpp), after the parts
// and sets are resolved.
void resolve_contact_references(DeckState& state);

}  // namespace neckdyn::deck
