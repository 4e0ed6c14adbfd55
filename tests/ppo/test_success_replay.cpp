#include "ppo/success_replay.hpp"

#include <gtest/gtest.h>

namespace cubeswarm::ppo {
namespace {

constexpr int kPerCube = 4;

// A rollout of `n_steps` steps of two environments; sample (step, env) has cubes at x = 10·step + env and
// x + 1, action 10·step + env and reward step + 1 (+ 0.5 for env 1).
RolloutBuffer rollout(int n_steps, int first_step) {
  RolloutBuffer buffer(n_steps, 2, 2, kPerCube);
  for (int step = 0; step < n_steps; ++step)
    for (int e = 0; e < 2; ++e) {
      const int i = buffer.index(step, e), x = 10 * (first_step + step) + e;
      const std::uint8_t mask[2 * kPerCube] = {1, 0, 0, 0, 0, 0, 1, 1};
      const std::uint8_t moved[2] = {0, 1};
      buffer.store_observation(i, graph::Ensemble({{x, 0}, {x + 1, 0}}), mask, false, moved);
      buffer.actions[i] = 10 * (first_step + step) + e;
      buffer.rewards[i] = float(first_step + step + 1) + 0.5f * float(e);
    }
  return buffer;
}

env::EpisodeStats ended(int env, bool success) {
  env::EpisodeStats e;
  e.env = env, e.success = success;
  return e;
}

// Env 0 reaches the target at step 1 and again at step 0 of the next rollout (an episode across two
// rollouts); env 1 fails at step 2 and its next episode stays open.
TEST(SuccessReplay, KeepsSuccessfulEpisodesWithTheirDiscountedReturns) {
  const float gamma = 0.5f;
  SuccessReplay replay(2, 100, gamma);
  replay.record(rollout(3, 0), {ended(0, true), ended(1, false)}, {1, 2});
  ASSERT_EQ(replay.size(), 2);
  EXPECT_EQ(replay[0].action, 0);
  EXPECT_FLOAT_EQ(replay[0].return_, 1 + gamma * 2);
  EXPECT_EQ(replay[1].action, 10);
  EXPECT_FLOAT_EQ(replay[1].return_, 2);
  EXPECT_EQ(replay[1].positions, (std::vector<graph::Cell>{{10, 0}, {11, 0}}));
  EXPECT_EQ(replay[1].moved, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(replay[1].mask, (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 1, 1}));

  replay.record(rollout(2, 3), {ended(0, true)}, {0});
  ASSERT_EQ(replay.size(), 4);
  EXPECT_EQ(replay[2].action, 20);  // step 2 of the first rollout
  EXPECT_FLOAT_EQ(replay[2].return_, 3 + gamma * 4);
  EXPECT_EQ(replay[3].action, 30);
  EXPECT_FLOAT_EQ(replay[3].return_, 4);
  for (int i = 0; i < replay.size(); ++i) EXPECT_EQ(replay[i].action % 10, 0) << "env 1 never succeeded";
}

TEST(SuccessReplay, DropsTheOldestStatesPastItsCapacity) {
  SuccessReplay replay(2, 3, 1.f);
  replay.record(rollout(4, 0), {ended(0, true), ended(1, true)}, {1, 3});
  ASSERT_EQ(replay.size(), 3);  // env 0's two states, then env 1's four: the first three go
  EXPECT_EQ(replay[0].action, 11);
  EXPECT_EQ(replay[2].action, 31);
  EXPECT_FLOAT_EQ(replay[0].return_, 2.5f + 3.5f + 4.5f);
}

// Saved mid-episode and loaded into a fresh replay, the next rollout gives the same replay as without.
TEST(SuccessReplay, ASavedStateContinuesExactly) {
  SuccessReplay straight(2, 100, 0.9f), restored(2, 100, 0.9f);
  straight.record(rollout(3, 0), {ended(0, true)}, {1});
  restored.load_state(straight.save_state());
  EXPECT_EQ(restored.save_state(), straight.save_state());
  for (SuccessReplay* r : {&straight, &restored}) r->record(rollout(2, 3), {ended(1, true), ended(0, true)}, {0, 1});
  ASSERT_EQ(restored.size(), straight.size());
  EXPECT_EQ(restored.save_state(), straight.save_state());
  EXPECT_EQ(straight.size(), 2 + 4 + 3);

  restored.load_state("");
  EXPECT_EQ(restored.size(), 0);
  const std::string bytes = straight.save_state();
  EXPECT_THROW(restored.load_state(bytes.substr(0, bytes.size() - 3)), std::runtime_error);
  EXPECT_THROW(restored.load_state(bytes + "x"), std::runtime_error);
  SuccessReplay three(3, 100, 0.9f);
  EXPECT_THROW(three.load_state(bytes), std::runtime_error);
}

}  // namespace
}  // namespace cubeswarm::ppo
