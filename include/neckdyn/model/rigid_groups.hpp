// Which parts form one rigid body: the *MAT_RIGID parts, merged by *CONSTRAINED_RIGID_BODIES,
// and the *CONSTRAINED_NODAL_RIGID_BODY sets. The one place that groups them; the deck reader
// (node claims, directives) and the solver's rigid-body set use it.
#pragma once

#include <cstdint>
#include <vector>

#include "neckdyn/model/model.hpp"

namespace neckdyn {

class RigidGroups {
 public:
  // The merges whose two parts are both *MAT_RIGID parts are applied in Model::rigid_merges
  // order (the lead's group takes the constrained part's group); others are left out (the reader
  // reports them). Bodies: one per group of rigid parts, in the order of each group's first part
  // (part index order), then one per nodal rigid body in model order.
  explicit RigidGroups(const Model& model);

  // The part that heads the group of part p (p itself when p is in no merge, rigid or not).
  int32_t root(int32_t part) const { return root_[part]; }
  bool same_group(int32_t a, int32_t b) const { return root_[a] == root_[b]; }
  // Body of part p, -1 when p is not a *MAT_RIGID part.
  int body_of_part(int32_t part) const { return body_of_part_[part]; }
  // Body of nodal rigid body i (index into Model::nodal_rigid_bodies).
  int nodal_body(int32_t i) const { return part_bodies() + i; }
  int part_bodies() const { return static_cast<int>(lead_.size()); }
  int size() const { return part_bodies() + nodal_; }
  // The part that heads body b (its root), -1 for a nodal rigid body.
  int32_t lead_part(int b) const { return b < part_bodies() ? lead_[b] : -1; }

  static bool is_rigid_part(const Model& model, int32_t part);

 private:
  std::vector<int32_t> root_;          // [part]
  std::vector<int> body_of_part_;      // [part]
  std::vector<int32_t> lead_;          // [part body] its root part
  int nodal_ = 0;
};

}  // namespace neckdyn
