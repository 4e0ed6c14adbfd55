#include "ppo/gae.hpp"

#include <gtest/gtest.h>

namespace cubeswarm::ppo {
namespace {

// Two environments, three steps, γ = λ = 0.5, worked by hand:
// env 0: an episode starts at step 2, the rollout ends mid-episode (bootstrap from last_value 2).
// env 1: same rewards and values, but the last step ended its episode (no bootstrap).
TEST(Gae, HandComputedSequence) {
  const float rewards[] = {1, 1, 2, 2, 3, 3};  // [t][e]
  const float values[] = {0.5f, 0.5f, 1.0f, 1.0f, 1.5f, 1.5f};
  const float starts[] = {1, 1, 0, 0, 1, 1};
  const float last_values[] = {2, 2}, last_dones[] = {0, 1};
  float adv[6], ret[6];
  compute_gae(3, 2, rewards, values, starts, last_values, last_dones, 0.5f, 0.5f, adv, ret);
  // env 0: δ2 = 3 + .5·2 − 1.5 = 2.5;  δ1 = 2 − 1 = 1 (next obs starts an episode);  δ0 = 1 + .5·1 − .5 = 1
  //        A2 = 2.5, A1 = 1, A0 = 1 + .25·1 = 1.25
  EXPECT_FLOAT_EQ(adv[4], 2.5f);
  EXPECT_FLOAT_EQ(adv[2], 1.0f);
  EXPECT_FLOAT_EQ(adv[0], 1.25f);
  // env 1: δ2 = 3 − 1.5 = 1.5 (done), the rest as env 0.
  EXPECT_FLOAT_EQ(adv[5], 1.5f);
  EXPECT_FLOAT_EQ(adv[3], 1.0f);
  EXPECT_FLOAT_EQ(adv[1], 1.25f);
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(ret[i], adv[i] + values[i]);
}

TEST(Gae, LambdaOneIsDiscountedReturnMinusValue) {
  const int T = 5;
  float rewards[T] = {0.1f, -0.2f, 0.3f, 0.0f, 1.0f}, values[T] = {0.3f, 0.1f, -0.4f, 0.2f, 0.5f}, starts[T] = {};
  const float last_value = 0.7f, last_done = 0;
  float adv[T], ret[T];
  compute_gae(T, 1, rewards, values, starts, &last_value, &last_done, 0.9f, 1.0f, adv, ret);
  double g = last_value;
  for (int t = T - 1; t >= 0; --t) {
    g = rewards[t] + 0.9 * g;
    EXPECT_NEAR(ret[t], g, 1e-5);
    EXPECT_NEAR(adv[t], g - values[t], 1e-5);
  }
}

}  // namespace
}  // namespace cubeswarm::ppo
