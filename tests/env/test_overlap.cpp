#include "env/overlap.hpp"

#include <gtest/gtest.h>

#include <random>

#include "env/moves.hpp"
#include "env/target.hpp"
#include "graph/ensemble.hpp"
#include "support/random_cells.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

TEST(Overlap, TargetInAnySymmetryAndTranslationOverlapsFully) {
  for (const std::string& name : builtin_target_names()) {
    const Target t = builtin_target(name);
    for (int s = 0; s < graph::kNumSymmetries; ++s) {
      std::vector<Cell> image;
      for (Cell c : t.cells) image.push_back(graph::apply_symmetry(s, c) + Cell{-7, 13});
      EXPECT_EQ(overlap(image, t.cells), t.size()) << name << " symmetry " << s;
    }
  }
}

TEST(Overlap, SmallCasesByHand) {
  const std::vector<Cell> line = builtin_target("line").cells;
  EXPECT_EQ(overlap({{0, 0}, {0, 1}, {0, 2}, {1, 2}}, line), 3);  // an L: its long arm fits the line
  const std::vector<Cell> chair = builtin_target("chair").cells;
  EXPECT_EQ(overlap(line, chair), 5);  // the chair's back is 5 cubes long
}

TEST(Overlap, EqualsBruteForceOnRandomShapes) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<Cell> cells = testing::random_connected_cells(1 + int(rng() % 30), rng);
    const std::vector<Cell> target = normalised(testing::random_connected_cells(1 + int(rng() % 15), rng));
    ASSERT_EQ(overlap(cells, target), overlap_brute_force(cells, target)) << "trial " << trial;
  }
}

TEST(Overlap, IncrementalAfterMoveSequencesEqualsBruteForce) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + int(rng() % 20);
    const std::vector<Cell> target = normalised(testing::random_connected_cells(n, rng));
    graph::Ensemble ens(testing::random_connected_cells(n, rng));
    OverlapTracker tracker(target);
    tracker.reset(ens.positions());
    for (int step = 0; step < 60; ++step) {
      const std::vector<Move> moves = legal_moves(ens, Connectivity::global());
      ASSERT_FALSE(moves.empty());
      const Move m = moves[rng() % moves.size()];
      apply(ens, m);
      tracker.move(m.from, m.to);
      ASSERT_EQ(tracker.value(), overlap_brute_force(ens.positions(), target)) << "trial " << trial << " step " << step;
    }
  }
}

// Far jumps (not legal moves, but the tracker does not care) force its translation window to grow.
TEST(Overlap, WindowGrowsWhenCubesWanderFar) {
  std::mt19937_64 rng(21);
  const std::vector<Cell> target = builtin_target("chair").cells;
  std::vector<Cell> cells = testing::random_connected_cells(9, rng);
  OverlapTracker tracker(target);
  tracker.reset(cells);
  for (int step = 0; step < 200; ++step) {
    const int i = int(rng() % cells.size());
    const Cell to = {int(rng() % 80) - 40, int(rng() % 80) - 40};
    if (std::find(cells.begin(), cells.end(), to) != cells.end()) continue;
    tracker.move(cells[i], to);
    cells[i] = to;
    ASSERT_EQ(tracker.value(), overlap_brute_force(cells, target)) << "step " << step;
  }
}

// An ensemble that crawls away (here a line whose last cube keeps jumping to the front) must not leave
// the windows covering all the ground it has crossed: a 2000-step episode did that, 40 MB an episode.
TEST(Overlap, WindowFollowsACrawlingEnsemble) {
  const std::vector<Cell> target = builtin_target("sunshield").cells;
  std::vector<Cell> cells;
  for (int x = 0; x < 11; ++x) cells.push_back({x, 0});
  OverlapTracker tracker(target);
  tracker.reset(cells);
  const std::size_t start = tracker.window_cells();
  for (int step = 0; step < 2000; ++step) {
    const int last = step % 11;  // cells[last] is the rearmost cube
    const Cell to = {cells[last].x + 11, step / 400};
    tracker.move(cells[last], to);
    cells[last] = to;
    if (step % 97 == 0) {
      ASSERT_EQ(tracker.value(), overlap_brute_force(cells, target)) << "step " << step;
    }
  }
  EXPECT_LE(tracker.window_cells(), 4 * start) << "the windows grew with the distance crawled";
}

TEST(Overlap, BestPlacementCoversThatManyCubes) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Cell> cells = testing::random_connected_cells(12, rng);
    const std::vector<Cell> target = builtin_target("sunshield").cells;
    OverlapTracker tracker(target);
    tracker.reset(cells);
    const Placement p = tracker.best_placement();
    int covered = 0;
    for (Cell q : target)
      covered += int(std::count(cells.begin(), cells.end(), graph::apply_symmetry(p.symmetry, q) + p.translation));
    EXPECT_EQ(covered, tracker.value());
  }
}

}  // namespace
}  // namespace cubeswarm::env
