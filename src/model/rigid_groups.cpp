#include "neckdyn/model/rigid_groups.hpp"

#include <numeric>
#include <variant>

namespace neckdyn {

namespace {

int32_t find_root(std::vector<int32_t>& parent, int32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

bool RigidGroups::is_rigid_part(const Model& model, int32_t part) {
  const int mat = model.parts[part].material;
  return mat >= 0 && std::holds_alternative<MatRigid>(model.materials[mat].data);
}

RigidGroups::RigidGroups(const Model& model) {
  const int32_t np = static_cast<int32_t>(model.parts.size());
  std::vector<int32_t> parent(np);
  std::iota(parent.begin(), parent.end(), 0);
  for (const RigidMerge& mg : model.rigid_merges) {
    if (mg.lead < 0 || mg.constrained < 0) continue;
    if (!is_rigid_part(model, mg.lead) || !is_rigid_part(model, mg.constrained)) continue;
    const int32_t a = find_root(parent, mg.lead), b = find_root(parent, mg.constrained);
    if (a != b) parent[b] = a;
  }
  root_.resize(np);
  for (int32_t p = 0; p < np; ++p) root_[p] = find_root(parent, p);

  body_of_part_.assign(np, -1);
  std::vector<int> body_of_root(np, -1);
  for (int32_t p = 0; p < np; ++p) {
    if (!is_rigid_part(model, p)) continue;
    const int32_t r = root_[p];
    if (body_of_root[r] < 0) {
      body_of_root[r] = static_cast<int>(lead_.size());
      lead_.push_back(r);
    }
    body_of_part_[p] = body_of_root[r];
  }
  nodal_ = static_cast<int>(model.nodal_rigid_bodies.size());
}

}  // namespace neckdyn
