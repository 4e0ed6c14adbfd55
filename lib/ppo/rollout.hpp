#pragma once
// Rollout collection (sb3's collect_rollouts): n_steps steps of every environment with actions sampled
// from the masked policy, stored with their masks, rewards of truncated steps bootstrapped.
#include <cstdint>
#include <vector>

#include <ATen/core/Generator.h>

#include "env/vec_env.hpp"
#include "ppo/actor_critic.hpp"
#include "ppo/rollout_buffer.hpp"

namespace cubeswarm::ppo {

struct RolloutResult {
  std::vector<float> last_values;  ///< V(state after the last step), per environment
  std::vector<float> last_dones;   ///< whether the last step ended the episode, per environment
  int episodes = 0;                ///< episodes finished during the rollout
  double return_sum = 0, length_sum = 0, successes = 0;
  double env_seconds = 0, forward_seconds = 0;
  long long forward_nodes = 0;     ///< cubes passed through the network (for flop counts)
};

/// Fills every sample of `buffer` (observation, mask, action, reward, value, log-probability, episode
/// start). A truncated (not terminated) step gets reward r + γ · V(final state) (SPEC §6).
/// `episode_start[e]`: whether env e's current observation starts an episode; updated for the next
/// rollout. Runs without gradients.
RolloutResult collect_rollout(ActorCritic& policy, env::VecEnv& envs, RolloutBuffer& buffer,
                              std::vector<std::uint8_t>& episode_start, at::Generator& generator, float gamma);

}  // namespace cubeswarm::ppo
