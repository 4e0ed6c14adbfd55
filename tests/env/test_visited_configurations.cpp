#include "env/visited_configurations.hpp"

#include <gtest/gtest.h>

namespace cubeswarm::env {
namespace {

// A configuration is a revisit only with the salt it was first seen with; salt 0 is the plain visit.
TEST(VisitedConfigurations, SaltIsPartOfWhatRepeats) {
  const graph::Ensemble a({{0, 0}, {1, 0}}), b({{0, 0}, {0, 1}});
  VisitedConfigurations visited;
  EXPECT_FALSE(visited.visit(a, 0).has_value());
  EXPECT_FALSE(visited.visit(b, 1, 7).has_value());
  EXPECT_FALSE(visited.visit(a, 2, 7).has_value()) << "another salt";
  EXPECT_EQ(visited.visit(a, 3), 0);
  EXPECT_EQ(visited.visit(b, 4, 7), 1);
  EXPECT_EQ(visited.visit(a, 5, 7), 2);
}

// The order hash tells apart exactly what the stale tie rule compares: which cube moved least recently,
// and which moved together.
TEST(MoveRecency, OrderHashFollowsTheOrderOfLastMoves) {
  MoveRecency fresh(4), one_then_two(4), two_then_one(4), together(4), together_reversed(4), later(4);
  one_then_two.moved(1, 0), one_then_two.moved(2, 1);
  two_then_one.moved(2, 0), two_then_one.moved(1, 1);
  together.moved(1, 0), together.moved(2, 0);
  together_reversed.moved(2, 3), together_reversed.moved(1, 3);
  later.moved(1, 5), later.moved(2, 9);
  EXPECT_EQ(one_then_two.last_moved(), (std::vector<int>{-1, 0, 1, -1}));
  EXPECT_NE(fresh.order_hash(), 0u);
  EXPECT_NE(one_then_two.order_hash(), two_then_one.order_hash());
  EXPECT_NE(one_then_two.order_hash(), together.order_hash());
  EXPECT_NE(fresh.order_hash(), one_then_two.order_hash());
  EXPECT_EQ(together.order_hash(), together_reversed.order_hash()) << "moves of one round, told in any order";
  EXPECT_EQ(one_then_two.order_hash(), later.order_hash()) << "only the order counts, not the move numbers";
  MoveRecency back(4);
  back.moved(1, 0), back.moved(0, 1), back.moved(1, 2);  // cube 1 moved again: now after cube 0
  MoveRecency direct(4);
  direct.moved(0, 0), direct.moved(1, 1);
  EXPECT_EQ(back.order_hash(), direct.order_hash());
}

// The look ahead finds exactly what visit() would report for the moved ensemble, salt included.
TEST(VisitedConfigurations, ContainsAfterLooksAheadOneMove) {
  const graph::Ensemble a({{0, 0}, {1, 0}, {2, 0}}), b({{0, 0}, {1, 0}, {1, 1}});
  VisitedConfigurations visited;
  visited.visit(a, 0, 5);
  EXPECT_TRUE(visited.contains_after(b, 2, {2, 0}, 5)) << "cube 2 back from (1, 1) to (2, 0) makes a";
  EXPECT_FALSE(visited.contains_after(b, 2, {2, 0}, 6)) << "another salt";
  EXPECT_FALSE(visited.contains_after(b, 1, {2, 0}, 5)) << "another cube at that cell";
  EXPECT_FALSE(visited.contains_after(a, 2, {2, 1}, 5));
  EXPECT_FALSE(visited.visit(b, 1, 5).has_value()) << "a look ahead records nothing";
  EXPECT_EQ(visited.visit(a, 2, 5), 0);
}

// order_hash_after(c) is order_hash() once c has made the next move alone, whatever the order was.
TEST(MoveRecency, OrderHashAfterIsTheHashOnceTheCubeMoved) {
  for (int cube = 0; cube < 4; ++cube) {
    MoveRecency recency(4);
    EXPECT_EQ(recency.order_hash_after(-1), recency.order_hash());
    for (int step = 0; step < 6; ++step) {
      MoveRecency next = recency;
      next.moved(cube, step);
      EXPECT_EQ(recency.order_hash_after(cube), next.order_hash()) << "cube " << cube << " at step " << step;
      recency.moved((cube + step) % 3, step);  // cubes 0-2 move in turn, cube 3 never
    }
  }
  MoveRecency together(4);
  together.moved(1, 0), together.moved(2, 0);
  MoveRecency next = together;
  next.moved(2, 1);
  EXPECT_EQ(together.order_hash_after(2), next.order_hash()) << "leaving a move it had shared";
}

// A walk is the last mover's run of consecutive moves: its cells, the start included, until another cube
// moves; the hash tells walkers and cell sets apart and not the order the cells were held in.
TEST(CubeWalk, HoldsTheLastMoversCellsUntilAnotherCubeMoves) {
  CubeWalk walk;
  EXPECT_EQ(walk.cube(), -1);
  EXPECT_EQ(walk.hash(), 0u);
  walk.moved(3, {0, 0}, {1, 0});
  walk.moved(3, {1, 0}, {1, 1});
  EXPECT_EQ(walk.cube(), 3);
  EXPECT_TRUE(walk.revisits(3, {0, 0}));
  EXPECT_TRUE(walk.revisits(3, {1, 0}));
  EXPECT_TRUE(walk.revisits(3, {1, 1}));
  EXPECT_FALSE(walk.revisits(3, {2, 1}));
  EXPECT_FALSE(walk.revisits(4, {0, 0})) << "only the walker's own cells";
  const std::uint64_t three = walk.hash();
  EXPECT_NE(three, 0u);
  CubeWalk reversed;
  reversed.moved(3, {1, 1}, {1, 0});
  reversed.moved(3, {1, 0}, {0, 0});
  EXPECT_EQ(reversed.hash(), three) << "the same cells";
  CubeWalk other;
  other.moved(4, {0, 0}, {1, 0});
  other.moved(4, {1, 0}, {1, 1});
  EXPECT_NE(other.hash(), three) << "another walker";
  walk.moved(4, {5, 5}, {5, 6});
  EXPECT_EQ(walk.cube(), 4);
  EXPECT_FALSE(walk.revisits(4, {0, 0})) << "a new walk";
  EXPECT_TRUE(walk.revisits(4, {5, 5}));
  EXPECT_FALSE(walk.revisits(3, {1, 0}));
  walk.clear();
  EXPECT_EQ(walk.cube(), -1);
  EXPECT_FALSE(walk.revisits(4, {5, 5}));
  EXPECT_EQ(walk.hash(), 0u);
}

}  // namespace
}  // namespace cubeswarm::env
