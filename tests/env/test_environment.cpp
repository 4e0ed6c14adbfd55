#include "env/environment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "env/initial.hpp"
#include "env/lower_bound.hpp"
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

// What a cube remembers: set by its legal moves only, kept by a resumed episode, cleared by a reset.
TEST(Environment, MovedFlagsFollowLegalMovesOnly) {
  Environment env(builtin_target("line"), 10);
  env.reset(bent_line());
  EXPECT_EQ(env.moved(), std::vector<std::uint8_t>(9, 0));
  ASSERT_FALSE(env.legal_mask()[action_of(3, kClockwise)]);
  env.step(action_of(3, kClockwise));  // illegal: nothing moved
  EXPECT_EQ(env.moved_cubes(), 0);
  ASSERT_TRUE(env.legal_mask()[action_of(8, kClockwise)]);
  env.step(action_of(8, kClockwise));
  std::vector<std::uint8_t> expected(9, 0);
  expected[8] = 1;
  EXPECT_EQ(env.moved(), expected);
  EXPECT_EQ(env.moved_cubes(), 1);

  Environment resumed(builtin_target("line"), 10);
  resumed.resume(env.ensemble().positions(), env.steps(), 0, env.moved());
  EXPECT_EQ(resumed.moved(), expected);
  EXPECT_EQ(resumed.moved_cubes(), 1);
  EXPECT_THROW(resumed.resume(env.ensemble().positions(), 1, 0, std::vector<std::uint8_t>(8, 0)), std::invalid_argument);
  env.reset(bent_line());
  EXPECT_EQ(env.moved_cubes(), 0);
  EXPECT_EQ(env.moved(), std::vector<std::uint8_t>(9, 0));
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

// A shortened episode ends at its own limit either way; its per-step reward is scaled by that limit
// (SPEC §3 literally) or, with full_budget_reward, by the configured S_max.
TEST(Environment, FullBudgetRewardKeepsTheConfiguredScaleInAShortenedEpisode) {
  const Target target = resolve_targets("line:12").front();
  for (const bool full : {false, true}) {
    Environment env(target, 400);
    EXPECT_FALSE(env.full_budget_reward());
    env.set_full_budget_reward(full);
    Rng rng(8);
    env.reset_perturbed(6, rng);
    env.limit_episode(20);
    int rewarded = 0;
    while (!env.done()) {
      const std::vector<std::uint8_t> mask = env.legal_mask();
      const int action = int(std::find(mask.begin(), mask.end(), std::uint8_t(1)) - mask.begin());
      const int before = env.overlap();
      const StepResult r = env.step(action);
      if (r.terminated) break;
      ASSERT_DOUBLE_EQ(r.reward, reward(r.overlap, before, 12, full ? 400 : 20)) << "step " << env.steps();
      rewarded += r.reward != reward(r.overlap, before, 12, full ? 20 : 400);
    }
    EXPECT_TRUE(env.terminated() || env.steps() == 20);
    EXPECT_GT(rewarded, 0) << "the two scales must differ on the steps seen";
  }
}

// Shaping adds coef·(Φ(s') − Φ(s)), Φ = −LB/N, to SPEC §3's reward on every step (legal or not); an
// episode's shaping terms sum to coef·(Φ(s_T) − Φ(s_0)), and Φ is 0 at the target.
TEST(Environment, ShapingAddsTheBoundsPotentialDifference) {
  const Target target = resolve_targets("line:12").front();
  Environment env(target, 400);
  EXPECT_THROW(env.set_shaping({-1}), std::invalid_argument);
  const double coef = 0.5;
  env.set_shaping({coef});
  MoveLowerBound bound(target.cells);
  auto phi = [&](const graph::Ensemble& e) { return -double(bound(e.positions()).moves) / 12; };
  Rng rng(5);
  int episodes_with_moves_closer = 0, reached = 0;
  for (int episode = 0; episode < 6; ++episode) {
    env.reset_perturbed(2 + episode, rng);
    const double start = phi(env.ensemble());
    ASSERT_DOUBLE_EQ(env.potential(), start);
    double total = 0;
    bool closer = false;
    for (int t = 0; t < 30 && !env.done(); ++t) {
      const std::vector<std::uint8_t> mask = env.legal_mask();
      // Mostly the first legal move that lowers the bound, sometimes an illegal action.
      int action = -1;
      for (int a = 0; a < env.num_actions() && action < 0; ++a) {
        if (!mask[a]) continue;
        graph::Ensemble next = env.ensemble();
        apply(next, *env.swarm().legal_move(next, a, Connectivity::global()));
        if (phi(next) > phi(env.ensemble())) action = a;
      }
      if (action < 0 || t % 7 == 3) {
        action = int(std::find(mask.begin(), mask.end(), std::uint8_t(0)) - mask.begin());
        if (action == env.num_actions()) action = 0;
      }
      const double before = phi(env.ensemble());
      const int overlap_before = env.overlap();
      const StepResult r = env.step(action);
      const double after = phi(env.ensemble());
      closer = closer || after > before;
      const double shaping = coef * (after - before);
      ASSERT_NEAR(r.reward, reward(r.overlap, overlap_before, 12, 400) + shaping, 1e-12);
      total += shaping;
    }
    episodes_with_moves_closer += closer;
    ASSERT_NEAR(total, coef * (phi(env.ensemble()) - start), 1e-9);
    if (env.terminated()) {
      EXPECT_EQ(env.potential(), 0);
      ++reached;
    }
  }
  EXPECT_GT(episodes_with_moves_closer, 3) << "the test must see the bound fall";
  EXPECT_GT(reached, 0) << "the test must see the potential at the target";
  env.set_shaping({});
  env.reset_perturbed(3, rng);
  const int before = env.overlap();
  const StepResult plain = env.step(0);
  EXPECT_DOUBLE_EQ(plain.reward, reward(plain.overlap, before, 12, 400)) << "coef 0 is SPEC §3's reward";
  Environment slide(resolve_target("line", swarm_model("slide2d")));
  EXPECT_THROW(slide.set_shaping({1}), std::invalid_argument);
}

TEST(Environment, LocalMaskIsAvailableAndNoLooser) {
  Environment env(builtin_target("sunshield"));
  Rng rng(2);
  env.reset_random_growth(rng);
  const std::vector<std::uint8_t> global = env.legal_mask();
  const std::vector<std::uint8_t> local = env.legal_mask(Connectivity::local(1));
  for (std::size_t a = 0; a < global.size(); ++a) EXPECT_LE(local[a], global[a]);
}

// The local mask kept up to date move by move equals the mask computed afresh, for every radius the
// windows and surroundings can meet at (0 and 1 below the surrounding's 2) and every swarm model.
TEST(Environment, LocalMaskFollowsEachMoveAsIfComputedAfresh) {
  const std::vector<Target> targets = {resolve_target("line:30"), resolve_target("chair*2"),
                                       resolve_target("line:20", swarm_model("slide2d")),
                                       resolve_target("box:3x3x2", pivot3d())};
  for (const Target& target : targets) {
    for (int radius : {0, 1, 2, 3, 5, 8}) {
      SCOPED_TRACE(target.name + " radius " + std::to_string(radius));
      Environment env(target, 150);
      LegalMoves fresh(env.swarm());
      Rng rng(std::uint64_t(radius) + 31);
      env.reset_random_growth(rng);
      bool off_plane = false;
      while (!env.done()) {
        ASSERT_EQ(env.legal_mask(Connectivity::local(radius)),
                  fresh.compute(env.ensemble(), Connectivity::local(radius)));
        // Moves drawn from the global mask, which the local one may forbid, so that the ensembles grow
        // the long cycles where the two differ.
        const std::vector<std::uint8_t>& mask = env.legal_mask();
        std::vector<int> legal;
        for (int a = 0; a < env.num_actions(); ++a)
          if (mask[a]) legal.push_back(a);
        ASSERT_FALSE(legal.empty());
        env.step(legal[uniform_below(rng, legal.size())]);
        off_plane |= env.ensemble().spans_depth();
      }
      if (target.swarm == &pivot3d()) {
        EXPECT_TRUE(off_plane) << "the 3D episodes must leave the plane";
      }
    }
  }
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
