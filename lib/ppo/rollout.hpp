#pragma once
// Rollout collection (sb3's collect_rollouts): n_steps steps of every environment with actions sampled
// from the masked policy, stored with their masks, rewards of truncated steps bootstrapped.
#include <cstdint>
#include <vector>

#include <ATen/core/Generator.h>

#include "env/solver.hpp"
#include "env/vec_env.hpp"
#include "ppo/actor_critic.hpp"
#include "ppo/rollout_buffer.hpp"

namespace cubeswarm::ppo {

struct RolloutResult {
  std::vector<float> last_values;  ///< V(state after the last step), per environment
  std::vector<float> last_dones;   ///< whether the last step ended the episode, per environment
  std::vector<env::EpisodeStats> finished;  ///< episodes finished during the rollout, in order
  int episodes = 0;                ///< finished.size()
  double return_sum = 0, length_sum = 0, successes = 0;
  long long optimal_actions = 0;   ///< sampled actions that were optimal (with `labeller`)
  double env_seconds = 0, forward_seconds = 0, label_seconds = 0;
  long long forward_nodes = 0;     ///< cubes passed through the network (for flop counts)
};

/// Fills every sample of `buffer` (observation, mask, action, reward, value, log-probability, episode
/// start). A truncated (not terminated) step gets reward r + γ · V(final state) (SPEC §6).
/// `episode_start[e]`: whether env e's current observation starts an episode; updated for the next
/// rollout. With a `labeller`, every observation also gets the solver's optimal actions
/// (buffer.optimal; a state without any, which training never visits, gets its legal mask, so that its
/// imitation loss is 0). Runs without gradients.
RolloutResult collect_rollout(ActorCritic& policy, env::VecEnv& envs, RolloutBuffer& buffer,
                              std::vector<std::uint8_t>& episode_start, at::Generator& generator, float gamma,
                              const env::OptimalSolver* labeller = nullptr);

}  // namespace cubeswarm::ppo
