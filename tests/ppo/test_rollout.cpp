#include "ppo/rollout.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "env/environment.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "env/solver.hpp"
#include "gnn/masked_categorical.hpp"
#include "gnn/orthogonal_init.hpp"

namespace cubeswarm::ppo {
namespace {

ActorCritic small_policy() {
  ActorCritic policy{gnn::PolicyNet(gnn::ModelConfig{"cnn", 3, {1, 8, 8, 4}, "exact"}), false};
  gnn::orthogonal_init(*policy.net, 3);
  return policy;
}

// Replays every stored step on a fresh Environment: the stored reward must be the environment's reward,
// plus γ · V(final state) exactly when the step truncated the episode, and episode starts must follow.
TEST(CollectRollout, BootstrapsTruncatedStepsOnly) {
  const env::Target target = env::builtin_target("line");
  const int max_steps = 3, n_steps = 40, n_envs = 2;
  const float gamma = 0.9f;
  env::VecEnv envs(target, n_envs, 11, max_steps);
  envs.reset();
  ActorCritic policy = small_policy();
  RolloutBuffer buffer(n_steps, n_envs, target.size(), 2);
  std::vector<std::uint8_t> episode_start(n_envs, 1);
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(5);
  const RolloutResult result = collect_rollout(policy, envs, buffer, episode_start, generator, gamma);

  int truncations = 0;
  for (int e = 0; e < n_envs; ++e) {
    int steps_in_episode = 0;
    for (int t = 0; t < n_steps; ++t) {
      const int i = buffer.index(t, e);
      if (buffer.episode_starts[i]) steps_in_episode = 0;
      const std::vector<graph::Cell> cells(buffer.positions(i), buffer.positions(i) + target.size());
      env::Environment replay(target, max_steps);
      replay.resume(cells, steps_in_episode);
      // The stored mask is the global mask of the stored observation.
      const auto& mask = replay.legal_mask();
      ASSERT_TRUE(std::equal(mask.begin(), mask.end(), buffer.mask(i)));
      ASSERT_TRUE(buffer.mask(i)[buffer.actions[i]]) << "sampled a masked action";
      const env::StepResult step = replay.step(int(buffer.actions[i]));
      double expected = step.reward;
      if (step.truncated) {
        ++truncations;
        gnn::GraphBatch batch;
        torch::NoGradGuard no_grad;
        expected += gamma * policy.evaluate({&replay.ensemble()}, batch).value.item<double>();
      }
      ASSERT_NEAR(buffer.rewards[i], expected, 1e-5) << "step " << t << " env " << e;
      const bool ended = step.terminated || step.truncated;
      const bool next_start = t + 1 < n_steps ? buffer.episode_starts[buffer.index(t + 1, e)] : result.last_dones[e];
      ASSERT_EQ(ended, next_start);
      ++steps_in_episode;
    }
  }
  EXPECT_GT(truncations, 10);
  EXPECT_GE(int(result.finished.size()), truncations);  // finished episodes include the truncated ones
}

// The imitation targets of every stored state are the solver's optimal moves of that state, computed
// here from distances alone; the count of optimal sampled actions agrees with them.
TEST(CollectRollout, LabelsEveryStateWithTheSolversOptimalMoves) {
  const env::Target target = env::builtin_target("table");
  const std::shared_ptr<const env::OptimalSolver> solver = env::cached_solver(target);
  const int n_steps = 60, n_envs = 3;
  env::VecEnv envs(target, n_envs, 2, 40, env::StartDistribution{0.5, {1, 4}, {1, 1}});
  envs.reset();
  ActorCritic policy = small_policy();
  RolloutBuffer buffer(n_steps, n_envs, target.size(), 2);
  std::vector<std::uint8_t> episode_start(n_envs, 1);
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(9);
  env::VecEnv greedy(target, 1, 77, 40);
  greedy.reset();
  RolloutBuffer greedy_buffer(n_steps, 1, target.size(), 2);
  const RolloutResult result = collect_rollout(policy, envs, buffer, episode_start, generator, 0.99f,
                                               Demonstrations{solver.get(), &greedy, &greedy_buffer});

  long long optimal_sampled = 0;
  auto expect_labels = [&](const RolloutBuffer& buffer, int i) {
    const std::vector<graph::Cell> cells(buffer.positions(i), buffer.positions(i) + target.size());
    const int d = *solver->distance(cells);
    ASSERT_GT(d, 0) << "a stored observation is already on the target";
    const graph::Ensemble ensemble(cells);
    int optimal = 0;
    for (int a = 0; a < 2 * buffer.num_cubes(i); ++a) {
      bool expected = false;
      if (const auto move = env::legal_move(ensemble, a, env::Connectivity::global())) {
        std::vector<graph::Cell> next = cells;
        next[move->cube] = move->to;
        expected = solver->distance(next) == d - 1;
      }
      ASSERT_EQ(buffer.optimal(i)[a], expected) << "sample " << i << " action " << a;
      optimal += expected;
    }
    ASSERT_GT(optimal, 0);
  };
  for (int i = 0; i < buffer.size(); ++i) {
    expect_labels(buffer, i);
    optimal_sampled += buffer.optimal(i)[buffer.actions[i]];
  }
  EXPECT_EQ(result.optimal_actions, optimal_sampled);
  // The greedy environment's states: labelled likewise, and a chain of arg-max moves of the policy.
  for (int i = 0; i < greedy_buffer.size(); ++i) expect_labels(greedy_buffer, i);
  gnn::GraphBatch batch;
  torch::NoGradGuard no_grad;
  int breaks = 0;  // steps whose successor is not the arg-max move: only where a greedy episode ended
  for (int t = 0; t + 1 < n_steps; ++t) {
    const std::vector<graph::Cell> cells(greedy_buffer.positions(t), greedy_buffer.positions(t) + target.size());
    const graph::Ensemble ensemble(cells);
    const gnn::PolicyOutput out = policy.evaluate({&ensemble}, batch);
    const gnn::MaskedCategorical dist(out.logits, mask_tensor(greedy_buffer.mask(t), 1, 2 * greedy_buffer.num_cubes(t)), batch);
    graph::Ensemble next(cells);
    env::apply(next, env::move_of_legal_action(next, int(dist.mode().item<std::int64_t>())));
    const std::vector<graph::Cell> stored(greedy_buffer.positions(t + 1), greedy_buffer.positions(t + 1) + target.size());
    breaks += stored != next.positions();
  }
  EXPECT_LE(breaks, result.greedy_episodes);
  EXPECT_LE(breaks, n_steps / 40 + 1);
  EXPECT_GT(result.finished.size(), 0u);
  for (const env::EpisodeStats& episode : result.finished)
    EXPECT_TRUE(episode.start_moves == 0 || episode.start_moves == 1 || episode.start_moves == 4);
}

// Greedy shadow environments without a labeller (greedy_revisit_rows above the solver's sizes): every
// stored action is the policy's arg-max on the stored state, the next stored state is that move applied
// unless an episode starts there, and the episode starts are where the shadow's episodes ended.
TEST(CollectRollout, GreedyShadowWithoutLabellerStoresArgMaxMovesAndEpisodeStarts) {
  const env::Target target = env::builtin_target("line");
  const int n_steps = 50, n_envs = 2, n_greedy = 3, max_steps = 12;
  env::VecEnv envs(target, n_envs, 2, max_steps);
  envs.reset();
  ActorCritic policy = small_policy();
  RolloutBuffer buffer(n_steps, n_envs, target.size(), 2);
  std::vector<std::uint8_t> episode_start(n_envs, 1);
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(9);
  env::VecEnv greedy(target, n_greedy, 77, max_steps);
  greedy.reset();
  RolloutBuffer shadow(n_steps, n_greedy, target.size(), 2);
  const RolloutResult result = collect_rollout(policy, envs, buffer, episode_start, generator, 0.99f,
                                               Demonstrations{nullptr, &greedy, &shadow});

  gnn::GraphBatch batch;
  torch::NoGradGuard no_grad;
  int starts = 0;
  for (int g = 0; g < n_greedy; ++g) {
    EXPECT_EQ(shadow.episode_starts[shadow.index(0, g)], 1) << "the rollout's first step counts as a start";
    int length = 0;  // steps since this environment's episode began
    for (int t = 0; t < n_steps; ++t) {
      const int i = shadow.index(t, g);
      const std::vector<graph::Cell> cells(shadow.positions(i), shadow.positions(i) + target.size());
      const graph::Ensemble ensemble(cells);
      const gnn::PolicyOutput out = policy.evaluate({&ensemble}, batch);
      const gnn::MaskedCategorical dist(out.logits, mask_tensor(shadow.mask(i), 1, 2 * shadow.num_cubes(i)), batch);
      ASSERT_EQ(shadow.actions[i], dist.mode().item<std::int64_t>()) << "env " << g << " step " << t;
      ++length;
      if (t + 1 == n_steps) break;
      const int next = shadow.index(t + 1, g);
      const std::vector<graph::Cell> stored(shadow.positions(next), shadow.positions(next) + target.size());
      graph::Ensemble moved(cells);
      if (const auto move = env::legal_move(moved, int(shadow.actions[i]), env::Connectivity::global())) env::apply(moved, *move);
      if (shadow.episode_starts[next] != 0) {
        ++starts;
        EXPECT_TRUE(length == max_steps || env::overlap(moved.positions(), target.cells) == target.size())
            << "an episode ends at the step limit or on the target";
        length = 0;
        continue;
      }
      EXPECT_EQ(stored, moved.positions()) << "env " << g << " step " << t;
      EXPECT_LT(length, max_steps) << "an episode at its step limit must end";
    }
  }
  EXPECT_GE(starts, n_greedy * ((n_steps - 1) / max_steps) - n_greedy) << "episodes of at most 12 steps end";
  EXPECT_LE(starts, result.greedy_episodes);
  EXPECT_LE(result.greedy_episodes, starts + n_greedy);
}

// With greedy_advantages the shadow also stores what its GAE needs: replayed on a fresh shaped
// Environment, every stored reward is the step's (plus γ · V(final state) where it truncated), every
// value the critic's and every log-probability that of the arg-max move; the last values and dones are
// those after the rollout's last step. The rollout's own samples are those of a run without it.
TEST(CollectRollout, GreedyAdvantagesStoreTheShadowsRewardsValuesAndLogProbs) {
  const env::Target target = env::builtin_target("line");
  const int n_steps = 40, n_envs = 2, n_greedy = 2, max_steps = 7;
  const float gamma = 0.9f;
  const env::RewardShaping shaping{1.0};
  struct Run {
    RolloutBuffer buffer, shadow;
    RolloutResult result;
  };
  auto run = [&](bool greedy_advantages) {
    env::VecEnv envs(target, n_envs, 4, max_steps);
    envs.reset();
    env::VecEnv greedy(target, n_greedy, 31, max_steps);
    greedy.set_shaping(shaping);
    greedy.reset();
    ActorCritic policy = small_policy();
    Run r{RolloutBuffer(n_steps, n_envs, target.size(), 2), RolloutBuffer(n_steps, n_greedy, target.size(), 2), {}};
    std::vector<std::uint8_t> episode_start(n_envs, 1);
    at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(6);
    r.result = collect_rollout(policy, envs, r.buffer, episode_start, generator, gamma,
                               Demonstrations{nullptr, &greedy, &r.shadow, greedy_advantages});
    return r;
  };
  const Run plain = run(false), with = run(true);
  EXPECT_EQ(plain.buffer.actions, with.buffer.actions);
  EXPECT_EQ(plain.buffer.rewards, with.buffer.rewards);
  EXPECT_EQ(plain.buffer.values, with.buffer.values);
  EXPECT_EQ(plain.shadow.actions, with.shadow.actions);
  EXPECT_TRUE(plain.result.greedy_last_values.empty());
  ASSERT_EQ(with.result.greedy_last_values.size(), std::size_t(n_greedy));

  ActorCritic policy = small_policy();
  gnn::GraphBatch batch;
  torch::NoGradGuard no_grad;
  auto value_of = [&](const graph::Ensemble& e) { return policy.evaluate({&e}, batch).value.item<double>(); };
  const RolloutBuffer& shadow = with.shadow;
  int truncations = 0, successes = 0;
  for (int g = 0; g < n_greedy; ++g) {
    int steps_in_episode = 0;
    env::Environment replay(target, max_steps);
    replay.set_shaping(shaping);
    for (int t = 0; t < n_steps; ++t) {
      const int i = shadow.index(t, g);
      if (shadow.episode_starts[i]) steps_in_episode = 0;
      const std::vector<graph::Cell> cells(shadow.positions(i), shadow.positions(i) + target.size());
      replay.resume(cells, steps_in_episode);
      const graph::Ensemble ensemble(cells);
      const gnn::PolicyOutput out = policy.evaluate({&ensemble}, batch);
      const gnn::MaskedCategorical dist(out.logits, mask_tensor(shadow.mask(i), 1, 2 * shadow.num_cubes(i)), batch);
      ASSERT_NEAR(shadow.values[i], out.value.item<double>(), 1e-5) << "env " << g << " step " << t;
      ASSERT_NEAR(shadow.log_probs[i], dist.log_probs().max().item<double>(), 1e-5) << "env " << g << " step " << t;
      const env::StepResult step = replay.step(int(shadow.actions[i]));
      double expected = step.reward;
      if (step.truncated) ++truncations, expected += gamma * value_of(replay.ensemble());
      successes += step.terminated;
      ASSERT_NEAR(shadow.rewards[i], expected, 1e-5) << "env " << g << " step " << t;
      ++steps_in_episode;
      if (t + 1 == n_steps) {
        EXPECT_EQ(with.result.greedy_last_dones[g], step.terminated || step.truncated);
        if (!(step.terminated || step.truncated)) {
          EXPECT_NEAR(with.result.greedy_last_values[g], value_of(replay.ensemble()), 1e-5);
        }
      }
    }
  }
  EXPECT_GT(truncations + successes, 0) << "episodes of at most 7 steps end within 40";
}

}  // namespace
}  // namespace cubeswarm::ppo
