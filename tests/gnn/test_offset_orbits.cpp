#include <gtest/gtest.h>

#include <set>

#include "gnn/offset_orbits.hpp"
#include "graph/stencil.hpp"

namespace cubeswarm::gnn {
namespace {

int chiral_orbits(const OffsetOrbits& orbits) {
  int moved = 0;
  for (int t = 0; t < orbits.num_orbits(); ++t) moved += orbits.mirror_orbit[t] != t;
  return moved;
}

TEST(OffsetOrbits, CountsAndMirrorPermutation) {
  EXPECT_EQ(offset_orbits(1).num_orbits(), 1);
  EXPECT_EQ(offset_orbits(3).num_orbits(), 3);
  EXPECT_EQ(offset_orbits(5).num_orbits(), 7);
  EXPECT_EQ(offset_orbits(7).num_orbits(), 13);
  EXPECT_TRUE(offset_orbits(3).mirror_symmetric());
  EXPECT_EQ(chiral_orbits(offset_orbits(3)), 0);
  EXPECT_FALSE(offset_orbits(5).mirror_symmetric());
  EXPECT_EQ(chiral_orbits(offset_orbits(5)), 2);  // the (2,1) and (1,2) orbits swap
  EXPECT_THROW(offset_orbits(4), std::invalid_argument);
}

TEST(OffsetOrbits, OrbitsAreRotationClassesAndMirrorMapsOrbitsOntoOrbits) {
  for (const int k : {3, 5, 7}) {
    const OffsetOrbits orbits = offset_orbits(k);
    std::set<int> seen;
    for (int t = 0; t < orbits.num_orbits(); ++t) {
      for (const int o : orbits.members[t]) {
        EXPECT_TRUE(seen.insert(o).second);
        EXPECT_EQ(orbits.orbit_of_offset[o], t);
        const graph::Cell d = graph::stencil_offset(k, o);
        EXPECT_EQ(orbits.orbit_of_offset[graph::stencil_index(k, {-d.y, d.x})], t) << "rotation leaves orbit";
        EXPECT_EQ(orbits.orbit_of_offset[orbits.mirror_offset[o]], orbits.mirror_orbit[t]);
        EXPECT_EQ(graph::stencil_offset(k, orbits.mirror_offset[o]), (graph::Cell{-d.x, d.y}));
      }
      EXPECT_EQ(orbits.mirror_orbit[orbits.mirror_orbit[t]], t);
    }
    EXPECT_EQ(int(seen.size()), k * k);
  }
}

TEST(OffsetOrbits, SingletonGroups) {
  const OffsetOrbits groups = singleton_groups(3);
  EXPECT_EQ(groups.num_orbits(), 9);
  EXPECT_EQ(groups.mirror_orbit[0], 2);  // (-1, 1) <-> (1, 1)
}

}  // namespace
}  // namespace cubeswarm::gnn
