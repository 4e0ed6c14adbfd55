#include "env/lower_bound.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "env/initial.hpp"
#include "env/overlap.hpp"
#include "env/solver.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

TEST(LowerBound, ZeroOnEveryPlacementOfTheTarget) {
  for (const std::string& name : builtin_target_names()) {
    const Target target = builtin_target(name);
    MoveLowerBound bound(target.cells);
    for (int s = 0; s < graph::kNumSymmetries; ++s) {
      const std::vector<Cell> placed = bound.placed_cells({s, {5 - 3 * s, 2 * s - 7}});
      EXPECT_EQ(bound(placed).moves, 0) << name << " symmetry " << s;
    }
  }
}

// min over every placement in a window wide enough to hold all that matter, by brute force.
std::int64_t best_assignment_by_brute_force(MoveLowerBound& bound, const std::vector<Cell>& cells) {
  std::int64_t best = -1;
  for (int s = 0; s < graph::kNumSymmetries; ++s)
    for (int tx = -16; tx <= 16; ++tx)
      for (int ty = -16; ty <= 16; ++ty) {
        const std::int64_t cost = bound.assignment_cost(cells, {s, {tx, ty}});
        if (best < 0 || cost < best) best = cost;
      }
  return best;
}

TEST(LowerBound, ExactModeIsTheBestAssignmentOverAllPlacements) {
  Rng rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 6;
    const std::vector<Cell> target = normalised(random_growth_cells(n, rng));
    std::vector<Cell> cells = random_growth_cells(n, rng);
    for (Cell& c : cells) c = c + Cell{int(uniform_below(rng, 5)) - 2, int(uniform_below(rng, 5)) - 2};
    MoveLowerBound bound(target);
    const MoveBound b = bound(cells);
    ASSERT_TRUE(b.exact_assignment);
    EXPECT_EQ(b.moves, best_assignment_by_brute_force(bound, cells)) << "trial " << trial;
    EXPECT_EQ(b.moves, bound.assignment_cost(cells, b.placement)) << "the placement it names attains it";
  }
}

TEST(LowerBound, SeparableModeIsBelowExactAndAboveTheOverlapBound) {
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 20 + 5 * trial;
    const std::vector<Cell> target = normalised(random_growth_cells(n, rng));
    const std::vector<Cell> cells = random_growth_cells(n, rng);
    MoveLowerBound exact(target), separable(target, 0);
    const MoveBound e = exact(cells), s = separable(cells);
    EXPECT_TRUE(e.exact_assignment);
    EXPECT_FALSE(s.exact_assignment);
    EXPECT_LE(s.moves, e.moves);
    EXPECT_GE(s.moves, n - overlap(cells, target)) << "at least one move per cube off the best placement";
    EXPECT_GT(s.moves, 0);
  }
}

TEST(LowerBound, RefusesAWrongNumberOfCubes) {
  MoveLowerBound bound(builtin_target("line").cells);
  EXPECT_THROW(bound({{0, 0}, {1, 0}}), std::invalid_argument);
}

// The bound never exceeds the exact optimum, on every configuration of the 9- and 11-cube spaces.
TEST(LowerBound, NeverAboveTheOptimumOnTheNineAndElevenCubeSpaces) {
  for (const std::string& name : builtin_target_names()) {
    const Target target = builtin_target(name);
    const std::shared_ptr<const OptimalSolver> solver = cached_solver(target);
    MoveLowerBound bound(target.cells);
    long long states = 0, gap = 0, tight = 0;
    double ratio = 0;
    solver->for_each_state([&](std::uint64_t key, int distance) {
      const int b = bound(cells_of_key(key)).moves;
      ASSERT_LE(b, distance) << name << ": key " << key;
      ++states;
      gap += distance - b;
      tight += b == distance;
      if (distance > 0) ratio += double(b) / distance;
    });
    EXPECT_EQ(std::size_t(states), solver->num_states());
    std::cout << name << ": " << states << " states, mean optimum − bound " << double(gap) / states
              << " moves, mean bound / optimum " << ratio / (states - 1) << ", bound = optimum on "
              << 100.0 * tight / states << "%\n";
  }
}

}  // namespace
}  // namespace cubeswarm::env
