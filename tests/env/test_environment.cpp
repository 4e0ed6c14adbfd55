#include "env/environment.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "env/initial.hpp"
#include "env/reward.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

TEST(Reward, FollowsSpecSection3) {
  EXPECT_DOUBLE_EQ(reward(9, 8, 9, 300), 1.0);
  EXPECT_DOUBLE_EQ(reward(5, 5, 9, 300), 0.7 / 300 * std::pow(5.0 / 9, 1.2));
  EXPECT_DOUBLE_EQ(reward(6, 5, 9, 800), 0.7 / 800 * std::pow(6.0 / 9, 1.2));
  EXPECT_DOUBLE_EQ(reward(4, 5, 9, 800), -0.7 / 800 * std::pow(4.0 / 9, 1.2));
  EXPECT_TRUE(terminates(9, 9));
  EXPECT_FALSE(terminates(8, 9));
  EXPECT_TRUE(truncates(8, 9, 300, 300));
  EXPECT_FALSE(truncates(9, 9, 300, 300));
  EXPECT_FALSE(truncates(8, 9, 299, 300));
}

// The line with its right end pivoted down (one move away from the line).
std::vector<Cell> bent_line() {
  std::vector<Cell> cells;
  for (int x = 0; x < 8; ++x) cells.push_back({x, 0});
  cells.push_back({7, -1});
  return cells;
}

TEST(Environment, LegalStepMovesAndReachesTheTarget) {
  Environment env(builtin_target("line"));
  env.reset(bent_line());
  EXPECT_EQ(env.overlap(), 8);
  EXPECT_FALSE(env.done());
  // Cube 8 at (7, -1) below cube 7: pivoting it ccw back up to (8, 0) restores the line.
  const std::vector<std::uint8_t>& mask = env.legal_mask();
  ASSERT_TRUE(mask[action_of(8, kCounterClockwise)]);
  const StepResult r = env.step(action_of(8, kCounterClockwise));
  EXPECT_TRUE(r.legal);
  EXPECT_EQ(env.ensemble().position(8), (Cell{8, 0}));
  EXPECT_EQ(r.overlap, 9);
  EXPECT_DOUBLE_EQ(r.reward, 1.0);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_THROW(env.step(0), std::logic_error);
}

TEST(Environment, IllegalActionChangesNothingButCountsAsAStep) {
  Environment env(builtin_target("line"));
  env.reset(bent_line());
  const std::vector<Cell> before = env.ensemble().positions();
  ASSERT_FALSE(env.legal_mask()[action_of(3, kClockwise)]);  // a cut vertex
  const StepResult r = env.step(action_of(3, kClockwise));
  EXPECT_FALSE(r.legal);
  EXPECT_EQ(env.ensemble().positions(), before);
  EXPECT_EQ(env.steps(), 1);
  EXPECT_EQ(r.overlap, 8);
  EXPECT_DOUBLE_EQ(r.reward, 0.7 / 300 * std::pow(8.0 / 9, 1.2));  // O(t) = O(t-1): the positive branch
}

TEST(Environment, TruncatesAfterMaxSteps) {
  Environment env(builtin_target("line"), 3);
  env.reset(bent_line());
  for (int t = 1; t <= 3; ++t) {
    const StepResult r = env.step(action_of(3, kClockwise));
    EXPECT_EQ(r.truncated, t == 3);
    EXPECT_FALSE(r.terminated);
  }
  EXPECT_TRUE(env.done());
}

TEST(Environment, OverlapStaysExactOverRandomEpisodes) {
  Environment env(builtin_target("chair"));
  Rng rng(12);
  for (int episode = 0; episode < 20; ++episode) {
    env.reset_random_growth(rng);
    while (!env.done()) {
      const std::vector<std::uint8_t>& mask = env.legal_mask();
      std::vector<int> legal;
      for (int a = 0; a < env.num_actions(); ++a)
        if (mask[a]) legal.push_back(a);
      ASSERT_FALSE(legal.empty());
      const int before = env.overlap();
      const StepResult r = env.step(legal[uniform_below(rng, legal.size())]);
      ASSERT_EQ(r.overlap, overlap_brute_force(env.ensemble().positions(), env.target().cells));
      ASSERT_DOUBLE_EQ(r.reward, reward(r.overlap, before, 9, 800));
    }
  }
}

TEST(Environment, LocalMaskIsAvailableAndNoLooser) {
  Environment env(builtin_target("sunshield"));
  Rng rng(2);
  env.reset_random_growth(rng);
  const std::vector<std::uint8_t> global = env.legal_mask();
  const std::vector<std::uint8_t> local = env.legal_mask(Connectivity::local(1));
  for (std::size_t a = 0; a < global.size(); ++a) EXPECT_LE(local[a], global[a]);
}

TEST(Environment, ResetRejectsBadConfigurations) {
  Environment env(builtin_target("line"));
  EXPECT_THROW(env.reset({{0, 0}, {1, 0}}), std::invalid_argument);  // wrong number of cubes
  std::vector<Cell> gap = bent_line();
  gap[8] = {20, 20};
  EXPECT_THROW(env.reset(gap), std::invalid_argument);  // disconnected
  EXPECT_THROW(env.step(-1), std::logic_error);         // still at the target: episode over
}

}  // namespace
}  // namespace cubeswarm::env
