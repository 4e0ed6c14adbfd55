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

}  // namespace
}  // namespace cubeswarm::env
