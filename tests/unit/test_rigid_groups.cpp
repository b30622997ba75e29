// RigidGroups: which parts form one rigid body, worked out by hand for a small model.
#include <gtest/gtest.h>

#include "neckdyn/model/rigid_groups.hpp"

using neckdyn::Model;
using neckdyn::RigidGroups;

namespace {

// Parts 0..5 (ids 10, 20, ..., 60): 1 and 4 deformable (material 0, elastic), the others rigid
// (material 1). Merges in this order: (lead 3, constrained 5), (lead 2, constrained 3),
// (lead 0, constrained 4: a deformable part, left out), (lead 5, constrained 2: already one).
// Two nodal rigid bodies.
Model small_model() {
  Model m;
  m.materials.resize(2);
  m.materials[0].data = neckdyn::MatElastic{1000, 1e6, 0.3};
  m.materials[1].data = neckdyn::MatRigid{1000, 1e9, 0.3};
  for (int p = 0; p < 6; ++p) {
    neckdyn::Part part;
    part.id = 10 * (p + 1);
    part.material = (p == 1 || p == 4) ? 0 : 1;
    m.parts.push_back(part);
  }
  auto merge = [&](int lead, int constrained) {
    neckdyn::RigidMerge mg;
    mg.lead = lead;
    mg.constrained = constrained;
    m.rigid_merges.push_back(mg);
  };
  merge(3, 5);
  merge(2, 3);
  merge(0, 4);
  merge(5, 2);
  m.nodal_rigid_bodies.resize(2);
  return m;
}

}  // namespace

// Groups: {0}, {2, 3, 5} headed by 2 (3 took 5, then 2 took 3's group), deformable 1 and 4 alone.
// Bodies in the order of each group's first part: body 0 = {0}, body 1 = {2, 3, 5}; then the two
// nodal rigid bodies as bodies 2 and 3.
TEST(RigidGroups, MergesRigidPartsInModelOrder) {
  const Model m = small_model();
  const RigidGroups g(m);
  EXPECT_EQ(g.root(0), 0);
  EXPECT_EQ(g.root(2), 2);
  EXPECT_EQ(g.root(3), 2);
  EXPECT_EQ(g.root(5), 2);
  EXPECT_EQ(g.root(1), 1);
  EXPECT_EQ(g.root(4), 4);  // the merge with a deformable part is left out
  EXPECT_TRUE(g.same_group(3, 5));
  EXPECT_FALSE(g.same_group(0, 4));

  EXPECT_EQ(g.part_bodies(), 2);
  EXPECT_EQ(g.size(), 4);
  EXPECT_EQ(g.body_of_part(0), 0);
  EXPECT_EQ(g.body_of_part(1), -1);
  EXPECT_EQ(g.body_of_part(2), 1);
  EXPECT_EQ(g.body_of_part(3), 1);
  EXPECT_EQ(g.body_of_part(4), -1);
  EXPECT_EQ(g.body_of_part(5), 1);
  EXPECT_EQ(g.lead_part(0), 0);
  EXPECT_EQ(g.lead_part(1), 2);
  EXPECT_EQ(g.lead_part(2), -1);
  EXPECT_EQ(g.nodal_body(0), 2);
  EXPECT_EQ(g.nodal_body(1), 3);
}

// The head of a group is the lead of the merge that joined it last: merging (5, 0) after the
// others puts part 0 under 2, the root of 5.
TEST(RigidGroups, LaterMergeJoinsUnderTheLeadsRoot) {
  Model m = small_model();
  neckdyn::RigidMerge mg;
  mg.lead = 5;
  mg.constrained = 0;
  m.rigid_merges.push_back(mg);
  const RigidGroups g(m);
  EXPECT_EQ(g.root(0), 2);
  EXPECT_EQ(g.part_bodies(), 1);
  EXPECT_EQ(g.body_of_part(0), 0);
  EXPECT_EQ(g.body_of_part(5), 0);
  EXPECT_EQ(g.lead_part(0), 2);  // the body's first part is 0, its head is 2
}
