// Shell elements, segment sets and contact interfaces as the deck gives them (plain data, ids
// resolved to dense indices by the reader). Part of the Model (model.hpp includes this header);
// the contact forces themselves are in src/contact.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "neckdyn/model/source_loc.hpp"

namespace neckdyn {

struct SectionShell {  // *SECTION_SHELL: the thickness of rigid and null shells
  int64_t id = 0;
  int elform = 2;
  std::array<double, 4> t{};  // T1..T4, nodal thicknesses (ELEMENT_SHELL THIC overrides)
  SourceLoc loc;
};

struct ShellElement {  // *ELEMENT_SHELL, 3 or 4 nodes (a triangle has N3 = N4)
  int64_t id = 0;
  int part = -1;                         // index into Model::parts
  std::array<int32_t, 4> nodes{};        // node indices; a triangle stores nodes[3] = nodes[2]
  std::array<double, 4> thickness{};     // nodal thicknesses: *ELEMENT_SHELL_THICKNESS or the section's
  bool triangle() const { return nodes[3] == nodes[2]; }
  SourceLoc loc;
};

// *SET_SEGMENT: quadrilaterals and triangles (N3 = N4) by node index.
struct SegmentSet {
  int64_t id = 0;
  std::vector<std::array<int32_t, 4>> segments;
  SourceLoc loc;
};

// One side of a contact interface: what SSID/SSTYP or MSID/MSTYP name.
struct ContactSide {
  enum class Kind : uint8_t { None, SegmentSet, PartSet, Part, NodeSet };
  Kind kind = Kind::None;
  int32_t index = -1;  // into Model::segment_sets, part_sets, parts or node_sets
};

// *CONTACT_...: the fields of LS-DYNA's cards 1-3 and optional cards A and C that neckdyn uses.
struct ContactInterface {
  enum class Type : uint8_t { NodesToSurface, SurfaceToSurface, SingleSurface };
  Type type = Type::NodesToSurface;
  std::string keyword;
  int64_t id = 0;       // CID of the _ID card, 0 when none
  std::string heading;
  ContactSide slave, master;
  double fs = 0, fd = 0, dc = 0, vc = 0, vdc = 0;
  double bt = 0, dt = 1e20;
  double sfs = 1, sfm = 1, sst = 0, mst = 0, sfst = 1, sfmt = 1, fsf = 1, vsf = 1;
  int soft = 0;
  double sofscl = 0.1;
  int bsort = 0;      // cycles between bucket sorts (0: automatic from the nodes' motion)
  double penmax = 0;  // penetration beyond which a node is released (0: the default limit)
  int igap = 1;    // read; no effect in an explicit run
  int ignore = 0;  // initial penetrations: 0 move the slave nodes back, 1 and 2 keep and track
  SourceLoc loc;
};

}  // namespace neckdyn
