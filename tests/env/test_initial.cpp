#include "env/initial.hpp"

#include <gtest/gtest.h>

#include <set>

#include "env/overlap.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

TEST(Random, EngineAndRangeMappingArePinned) {
  Rng rng(1);
  // The first outputs of std::mt19937_64 seeded with 1 and our mapping of them; any change of engine or
  // mapping breaks reproducibility of seeded runs across machines.
  std::vector<std::uint64_t> got;
  for (int i = 0; i < 4; ++i) got.push_back(uniform_below(rng, 1000));
  Rng again(1);
  std::vector<std::uint64_t> expected;
  for (int i = 0; i < 4; ++i) expected.push_back(again() % 1000);  // 1000 is far from 2^64: no rejection
  EXPECT_EQ(got, expected);
  Rng standard;  // the C++ standard fixes the 10000th output of the default-seeded engine
  standard.discard(9999);
  EXPECT_EQ(standard(), 9981545732273789042ULL);
}

TEST(Random, UniformBelowCoversTheRangeEvenly) {
  Rng rng(9);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[uniform_below(rng, 7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  EXPECT_EQ(uniform_below(rng, 1), 0u);
}

TEST(Random, DerivedStreamsDiffer) {
  EXPECT_NE(derive_seed(1, 0), derive_seed(1, 1));
  EXPECT_NE(derive_seed(1, 0), derive_seed(2, 0));
  EXPECT_EQ(derive_seed(5, 3), derive_seed(5, 3));
}

TEST(Initial, RandomGrowthIsConnectedAndStartsAtTheOrigin) {
  Rng rng(4);
  for (int n : {1, 2, 9, 100, 1000}) {
    const std::vector<Cell> cells = random_growth_cells(n, rng);
    ASSERT_EQ(int(cells.size()), n);
    EXPECT_EQ(cells[0], (Cell{0, 0}));
    EXPECT_EQ(graph::validate_cells(cells, true), "");
    for (int i = 1; i < n; ++i) {  // each cube touches an earlier one
      bool touches = false;
      for (int j = 0; j < i; ++j) touches |= std::abs(cells[i].x - cells[j].x) + std::abs(cells[i].y - cells[j].y) == 1;
      ASSERT_TRUE(touches) << i;
    }
  }
}

// Pinned output for a fixed seed: the exact cells must not change between machines or versions. The
// expected cells come from an independent Python transcription of std::mt19937_64 and SPEC §3's growth.
TEST(Initial, RandomGrowthForSeed42IsPinned) {
  Rng rng(42);
  const std::vector<Cell> cells = random_growth_cells(6, rng);
  const std::vector<Cell> expected = {{0, 0}, {-1, 0}, {0, -1}, {1, -1}, {2, -1}, {0, 1}};
  EXPECT_EQ(cells, expected);
}

TEST(Initial, RandomGrowthIsReproducibleAndNeverTheTarget) {
  const Target chair = builtin_target("chair");
  Rng a(7), b(7), c(8);
  int differing = 0;
  for (int i = 0; i < 200; ++i) {
    const std::vector<Cell> x = random_growth(chair, a);
    EXPECT_EQ(x, random_growth(chair, b));
    differing += x != random_growth(chair, c);
    EXPECT_LT(overlap(x, chair.cells), chair.size());
  }
  EXPECT_GT(differing, 150);
}

TEST(Initial, TinyTargetsThatEveryGrowthEqualsAreRefused) {
  Rng rng(1);
  const Target domino = parse_ascii_target("##\n", "domino", "test");
  EXPECT_THROW(random_growth(domino, rng), std::runtime_error);
}

TEST(Initial, PerturbedTargetIsReproducibleAndMovesAway) {
  const Target line = builtin_target("line");
  Rng rng(3);
  EXPECT_EQ(perturbed_target(line, 0, rng), line.cells);
  int away = 0;
  for (int m : {1, 3, 10}) {
    for (int i = 0; i < 50; ++i) {
      Rng a(100 + i), b(100 + i);
      const std::vector<Cell> x = perturbed_target(line, m, a);
      EXPECT_EQ(x, perturbed_target(line, m, b));
      EXPECT_EQ(graph::validate_cells(x, true), "");
      away += overlap(x, line.cells) < line.size();
    }
  }
  EXPECT_GT(away, 100);
  Rng one(5);  // a single move from the line always leaves it (no move maps a line onto a line)
  EXPECT_EQ(overlap(perturbed_target(line, 1, one), line.cells), 8);
}

TEST(Initial, PerturbingASingleCubeFails) {
  Rng rng(1);
  EXPECT_THROW(perturbed_target(parse_ascii_target("#\n", "dot", "test"), 1, rng), std::runtime_error);
}

}  // namespace
}  // namespace cubeswarm::env
