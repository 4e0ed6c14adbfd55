#include "env/vec_env.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "env/moves.hpp"

namespace cubeswarm::env {
namespace {

// Random legal actions from the batch's own masks.
std::vector<std::int64_t> random_legal_actions(const VecEnv& v, Rng& rng) {
  std::vector<std::int64_t> actions(v.num_envs());
  for (int e = 0; e < v.num_envs(); ++e) {
    std::vector<int> legal;
    for (int a = 0; a < v.num_actions(e); ++a)
      if (v.mask(e)[a]) legal.push_back(a);
    actions[e] = legal[uniform_below(rng, legal.size())];
  }
  return actions;
}

TEST(VecEnv, BuffersHoldMasksOfTheCurrentEnsembles) {
  VecEnv v(builtin_target("chair"), 6, 123);
  v.reset();
  Rng rng(1);
  LegalMoves legal;
  for (int t = 0; t < 50; ++t) {
    for (int e = 0; e < v.num_envs(); ++e) {
      const std::vector<std::uint8_t> expected = legal.compute(v.ensemble(e), Connectivity::global());
      ASSERT_EQ(std::vector<std::uint8_t>(v.mask(e), v.mask(e) + v.num_actions(e)), expected);
    }
    v.step(random_legal_actions(v, rng));
  }
}

TEST(VecEnv, SeededBatchesReproduceAndEnvironmentsDiffer) {
  VecEnv a(builtin_target("table"), 4, 99), b(builtin_target("table"), 4, 99);
  a.reset();
  b.reset();
  EXPECT_NE(a.ensemble(0).positions(), a.ensemble(1).positions());
  Rng ra(5), rb(5);
  for (int t = 0; t < 100; ++t) {
    a.step(random_legal_actions(a, ra));
    b.step(random_legal_actions(b, rb));
    for (int e = 0; e < 4; ++e) ASSERT_EQ(a.ensemble(e).positions(), b.ensemble(e).positions());
    ASSERT_EQ(std::vector<float>(a.rewards(), a.rewards() + 4), std::vector<float>(b.rewards(), b.rewards() + 4));
  }
}

TEST(VecEnv, TruncatedEpisodesAutoResetAndKeepTheFinalEnsemble) {
  const int max_steps = 7;
  VecEnv v(builtin_target("line"), 3, 4, max_steps);
  v.reset();
  Rng rng(3);
  int finished = 0;
  for (int t = 1; t <= 3 * max_steps; ++t) {
    std::vector<std::vector<graph::Cell>> before;
    for (int e = 0; e < 3; ++e) before.push_back(v.ensemble(e).positions());
    const std::vector<std::int64_t> actions = random_legal_actions(v, rng);
    v.step(actions);
    for (const EpisodeStats& s : v.finished_episodes()) {
      ++finished;
      const int e = s.env;
      EXPECT_TRUE(v.terminated()[e] || v.truncated()[e]);
      if (v.truncated()[e]) {
        EXPECT_EQ(s.length, max_steps);
        EXPECT_FALSE(s.success);
        // The final ensemble is the one the last action led to, not the new episode's start.
        graph::Ensemble expected(before[e]);
        apply(expected, move_of_legal_action(expected, int(actions[e])));
        EXPECT_EQ(v.final_ensemble(e).positions(), expected.positions());
      }
      EXPECT_EQ(v.environment(e).steps(), 0);
    }
  }
  EXPECT_GE(finished, 9);
}

TEST(VecEnv, PerturbedCurriculumTerminatesWithSuccessStats) {
  VecEnv v(builtin_target("line"), 2, 8);
  v.set_start_distribution(StartDistribution::perturbed(1));
  v.reset();
  for (int e = 0; e < 2; ++e) EXPECT_EQ(v.environment(e).overlap(), 8);
  // Undo the perturbation: the legal action that returns to the line.
  std::vector<std::int64_t> actions(2);
  for (int e = 0; e < 2; ++e)
    for (int a = 0; a < v.num_actions(e); ++a) {
      if (!v.mask(e)[a]) continue;
      Environment probe = v.environment(e);
      if (probe.step(a).terminated) actions[e] = a;
    }
  v.step(actions);
  ASSERT_EQ(v.finished_episodes().size(), 2u);
  for (const EpisodeStats& s : v.finished_episodes()) {
    EXPECT_TRUE(s.success);
    EXPECT_EQ(s.length, 1);
    EXPECT_EQ(s.final_overlap, 9);
    EXPECT_EQ(s.start_moves, 1);
    EXPECT_EQ(v.rewards()[s.env], 1.0f);
    EXPECT_TRUE(v.terminated()[s.env]);
    EXPECT_FALSE(v.truncated()[s.env]);
  }
}

// Several sizes: each episode draws its target; masks lie back to back at their offsets, the state
// round trip keeps each environment's size, and one target draws nothing (its streams are unchanged).
TEST(VecEnv, SeveralSizesDrawPerEpisodeAndRoundTrip) {
  const std::vector<Target> sizes = resolve_targets("line:4-7");
  ASSERT_EQ(sizes.size(), 4u);
  VecEnv v(sizes, 5, 77, 0, StartDistribution{0.5, {1, 2}, {1, 1}, 4});
  v.reset();
  Rng rng(3);
  LegalMoves legal;
  std::set<int> seen;
  for (int t = 0; t < 200; ++t) {
    std::size_t offset = 0;
    for (int e = 0; e < v.num_envs(); ++e) {
      seen.insert(v.num_cubes(e));
      EXPECT_EQ(v.environment(e).max_steps() <= v.environment(e).target().max_steps, true);
      ASSERT_EQ(v.mask_offset(e), offset);
      offset += std::size_t(v.num_actions(e));
      ASSERT_EQ(std::vector<std::uint8_t>(v.mask(e), v.mask(e) + v.num_actions(e)),
                legal.compute(v.ensemble(e), Connectivity::global()));
    }
    EXPECT_EQ(v.total_actions(), offset);
    v.step(random_legal_actions(v, rng));
  }
  EXPECT_EQ(seen, (std::set<int>{4, 5, 6, 7}));
  EXPECT_EQ(v.max_cubes(), 7);
  VecEnv copy(sizes, 5, 1);
  copy.load_state(v.save_state());
  for (int e = 0; e < v.num_envs(); ++e) EXPECT_EQ(copy.ensemble(e).positions(), v.ensemble(e).positions());
  const std::vector<std::int64_t> actions = random_legal_actions(v, rng);
  v.step(actions);
  copy.step(actions);
  for (int e = 0; e < v.num_envs(); ++e) EXPECT_EQ(copy.ensemble(e).positions(), v.ensemble(e).positions());
  VecEnv other_sizes(resolve_targets("line:4-6"), 5, 1);
  EXPECT_THROW(other_sizes.load_state(v.save_state()), std::invalid_argument);
}

// Shaping reaches every environment, also those rebuilt when an episode draws another size, and their
// rewards differ from the unshaped batch's on the same actions by exactly the potential differences.
TEST(VecEnv, ShapingReachesEveryEnvironmentAndSize) {
  const std::vector<Target> sizes = resolve_targets("line:5-7");
  VecEnv shaped(sizes, 3, 9), plain(sizes, 3, 9);
  shaped.set_shaping({1});
  shaped.set_full_budget_reward(true);
  shaped.reset();
  plain.reset();
  Rng rng(4);
  int differing = 0;
  for (int t = 0; t < 300; ++t) {
    std::vector<double> before(3);
    for (int e = 0; e < 3; ++e) {
      ASSERT_TRUE(shaped.environment(e).shaping().enabled());
      ASSERT_TRUE(shaped.environment(e).full_budget_reward());
      ASSERT_FALSE(plain.environment(e).full_budget_reward());
      before[e] = shaped.environment(e).potential();
    }
    const std::vector<std::int64_t> actions = random_legal_actions(shaped, rng);
    shaped.step(actions);
    plain.step(actions);
    for (int e = 0; e < 3; ++e) {
      ASSERT_EQ(shaped.ensemble(e).positions(), plain.ensemble(e).positions());
      if (shaped.terminated()[e] || shaped.truncated()[e]) continue;  // the potential is the next episode's
      const double f = shaped.environment(e).potential() - before[e];
      ASSERT_NEAR(shaped.rewards()[e] - plain.rewards()[e], f, 1e-5);
      differing += f != 0;
    }
  }
  EXPECT_GT(differing, 100);
  // A shaped batch restored from a checkpoint stays shaped in every environment, whatever its size.
  VecEnv restored(sizes, 3, 1);
  restored.set_shaping({1});
  restored.load_state(shaped.save_state());
  for (int t = 0; t < 50; ++t) {
    const std::vector<std::int64_t> actions = random_legal_actions(shaped, rng);
    shaped.step(actions);
    restored.step(actions);
    for (int e = 0; e < 3; ++e) {
      ASSERT_TRUE(restored.environment(e).shaping().enabled()) << "env " << e << " step " << t;
      ASSERT_EQ(restored.rewards()[e], shaped.rewards()[e]) << "env " << e << " step " << t;
    }
  }
}

// Steps a batch and its copy restored from a checkpoint with the same random legal actions for 200 steps:
// the same configurations, moved flags and loops. Returns how many loops ended episodes.
int expect_restored_batch_follows(VecEnv& v, VecEnv& restored, Rng& rng) {
  int loops = 0;
  for (int t = 0; t < 200; ++t) {
    const std::vector<std::int64_t> actions = random_legal_actions(v, rng);
    v.step(actions);
    restored.step(actions);
    for (int e = 0; e < v.num_envs(); ++e) {
      EXPECT_EQ(restored.loop_lengths()[e], v.loop_lengths()[e]) << "env " << e << " step " << t;
      EXPECT_EQ(restored.ensemble(e).positions(), v.ensemble(e).positions()) << "env " << e << " step " << t;
      EXPECT_EQ(restored.environment(e).moved(), v.environment(e).moved()) << "env " << e << " step " << t;
      loops += restored.loop_lengths()[e] > 0;
    }
  }
  return loops;
}

// With an OnRevisit rule, an episode ends exactly when it returns to a configuration of its own (cube for
// cube, checked against a map of every configuration the episode had to the move it came at), truncated
// or terminated as the rule says, with the loop's length and counted as looped, never as a success; a
// batch restored from a checkpoint mid-episode remembers the configurations.
void expect_episodes_end_at_their_first_return(OnRevisit rule) {
  const int envs = 3;
  VecEnv v(builtin_target("line"), envs, 21);
  v.set_on_revisit(rule);
  v.reset();
  std::vector<std::map<std::vector<graph::Cell>, int>> seen(envs);  // configuration -> move it came at
  std::vector<int> moves(envs, 0);
  for (int e = 0; e < envs; ++e) seen[e][v.ensemble(e).positions()] = 0;
  Rng rng(8);
  int loops = 0, longer_than_two = 0;
  for (int t = 0; t < 400; ++t) {
    std::vector<std::vector<graph::Cell>> next(envs);
    const std::vector<std::int64_t> actions = random_legal_actions(v, rng);
    for (int e = 0; e < envs; ++e) {
      graph::Ensemble after(v.ensemble(e).positions());
      apply(after, move_of_legal_action(after, int(actions[e])));
      next[e] = after.positions();
    }
    v.step(actions);
    for (int e = 0; e < envs; ++e) {
      ++moves[e];
      const auto earlier = seen[e].find(next[e]);
      const bool back = earlier != seen[e].end();  // never the target: reaching it ends the episode
      ASSERT_EQ(v.loop_lengths()[e], back ? moves[e] - earlier->second : 0) << "env " << e << " step " << t;
      if (back) {
        ASSERT_EQ(bool(v.truncated()[e]), rule == OnRevisit::kTruncate) << "env " << e << " step " << t;
        ASSERT_EQ(bool(v.terminated()[e]), rule == OnRevisit::kTerminate) << "env " << e << " step " << t;
        ASSERT_EQ(v.final_ensemble(e).positions(), next[e]);
        ++loops;
        longer_than_two += v.loop_lengths()[e] > 2;
      }
      if (v.terminated()[e] || v.truncated()[e]) seen[e].clear(), moves[e] = 0, next[e] = v.ensemble(e).positions();
      seen[e].emplace(next[e], moves[e]);
    }
    for (const EpisodeStats& s : v.finished_episodes()) {
      EXPECT_EQ(s.looped, v.loop_lengths()[s.env] > 0);
      if (s.looped) {
        EXPECT_FALSE(s.success);
      }
    }
  }
  EXPECT_GT(loops, 20) << "random walks on the line revisit often";
  EXPECT_GT(longer_than_two, 0);
  VecEnv restored(builtin_target("line"), envs, 1);
  restored.set_on_revisit(rule);
  restored.load_state(v.save_state());
  EXPECT_GT(expect_restored_batch_follows(v, restored, rng), 5);
  // kContinue (the default), the same walk never ends an episode early.
  VecEnv plain(builtin_target("line"), envs, 21);
  plain.reset();
  for (int t = 0; t < 400; ++t) {
    plain.step(random_legal_actions(plain, rng));
    for (int e = 0; e < envs; ++e) ASSERT_EQ(plain.loop_lengths()[e], 0);
  }
}

TEST(VecEnv, EndOnRevisitTruncatesEpisodesAtTheirFirstReturn) { expect_episodes_end_at_their_first_return(OnRevisit::kTruncate); }

TEST(VecEnv, EndOnRevisitTerminatesEpisodesAtTheirFirstReturn) { expect_episodes_end_at_their_first_return(OnRevisit::kTerminate); }

// With memory (a policy that reads which cubes have moved), an episode ends on a return to a
// configuration only when the same cubes have moved as then; the flags survive a checkpoint, and the
// flags an episode ended with stay readable.
TEST(VecEnv, LoopsWithMemoryRepeatTheMovedCubesToo) {
  const int envs = 3;
  VecEnv v(builtin_target("line"), envs, 21);
  v.set_on_revisit(OnRevisit::kTerminate, true);
  v.reset();
  using State = std::pair<std::vector<graph::Cell>, std::vector<std::uint8_t>>;
  std::vector<std::set<State>> seen(envs);
  std::vector<std::set<std::vector<graph::Cell>>> configurations(envs);
  for (int e = 0; e < envs; ++e) {
    seen[e].insert({v.ensemble(e).positions(), v.environment(e).moved()});
    configurations[e].insert(v.ensemble(e).positions());
  }
  Rng rng(8);
  int loops = 0, configuration_only = 0;
  for (int t = 0; t < 600; ++t) {
    const std::vector<std::int64_t> actions = random_legal_actions(v, rng);
    std::vector<State> next(envs);
    for (int e = 0; e < envs; ++e) {
      graph::Ensemble after(v.ensemble(e).positions());
      const Move move = move_of_legal_action(after, int(actions[e]));
      apply(after, move);
      next[e] = {after.positions(), v.environment(e).moved()};
      next[e].second[move.cube] = 1;
    }
    v.step(actions);
    for (int e = 0; e < envs; ++e) {
      const bool back = seen[e].count(next[e]) > 0;
      ASSERT_EQ(v.loop_lengths()[e] > 0, back) << "env " << e << " step " << t;
      if (back) {
        ++loops;
        ASSERT_TRUE(v.terminated()[e]);
        ASSERT_EQ(v.final_moved(e), next[e].second);
      }
      configuration_only += !back && configurations[e].count(next[e].first) > 0;
      if (v.terminated()[e] || v.truncated()[e]) {
        seen[e].clear(), configurations[e].clear();
        next[e] = {v.ensemble(e).positions(), v.environment(e).moved()};
        ASSERT_EQ(v.environment(e).moved_cubes(), 0);
      }
      seen[e].insert(next[e]);
      configurations[e].insert(next[e].first);
    }
  }
  EXPECT_GT(loops, 10);
  EXPECT_GT(configuration_only, 10) << "returns with other cubes moved are not loops";
  VecEnv restored(builtin_target("line"), envs, 1);
  restored.set_on_revisit(OnRevisit::kTerminate, true);
  restored.load_state(v.save_state());
  EXPECT_GT(expect_restored_batch_follows(v, restored, rng), 5);
}

// Masks from a local check: each is the local mask of the current ensemble (a start without a locally
// legal action gets the global one), and a step into a state without one ends its episode there,
// terminated and failed, as evaluation counts such an episode stuck.
TEST(VecEnv, LocalMasksEndEpisodesWhereNothingIsLocallyLegal) {
  // Radius 0: only a cube with one neighbour passes, so a configuration without such a leaf is stuck.
  const Connectivity local = Connectivity::local(0);
  VecEnv v(line_target(8), 4, 5);
  v.set_connectivity(local);
  v.reset();
  Rng rng(3);
  LegalMoves legal;
  int stuck = 0, global_starts = 0;
  auto none = [](const std::vector<std::uint8_t>& m) { return std::find(m.begin(), m.end(), 1) == m.end(); };
  for (int t = 0; t < 600; ++t) {
    std::vector<std::vector<std::uint8_t>> masks(std::size_t(v.num_envs()));
    for (int e = 0; e < v.num_envs(); ++e) {
      std::vector<std::uint8_t> expected = legal.compute(v.ensemble(e), local);
      const bool at_start = v.environment(e).steps() == 0;
      if (none(expected)) {
        ASSERT_TRUE(at_start) << "env " << e << " step " << t << ": only a start may lack a locally legal action";
        expected = legal.compute(v.ensemble(e), Connectivity::global());
        ++global_starts;
      }
      ASSERT_EQ(std::vector<std::uint8_t>(v.mask(e), v.mask(e) + v.num_actions(e)), expected) << "env " << e << " step " << t;
    }
    const std::vector<std::int64_t> actions = random_legal_actions(v, rng);
    std::vector<graph::Ensemble> next;
    for (int e = 0; e < v.num_envs(); ++e) {
      next.emplace_back(v.ensemble(e).positions());
      apply(next.back(), move_of_legal_action(next.back(), int(actions[std::size_t(e)])));
    }
    v.step(actions);
    for (int e = 0; e < v.num_envs(); ++e)
      if (none(legal.compute(next[std::size_t(e)], local)) && !v.truncated()[e]) {
        ++stuck;
        EXPECT_TRUE(v.terminated()[e]) << "env " << e << " step " << t;
        EXPECT_EQ(v.final_ensemble(e).positions(), next[std::size_t(e)].positions());
      }
    for (const EpisodeStats& s : v.finished_episodes())
      if (none(legal.compute(v.final_ensemble(s.env), local))) {
        EXPECT_FALSE(s.success);
      }
  }
  EXPECT_GT(stuck, 0) << "no random walk locked itself: the test shows nothing";
  EXPECT_GT(global_starts, 0);
}

TEST(VecEnv, WrongNumberOfActionsIsRejected) {
  VecEnv v(builtin_target("line"), 2, 1);
  v.reset();
  EXPECT_THROW(v.step(std::vector<std::int64_t>{0}), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::env
