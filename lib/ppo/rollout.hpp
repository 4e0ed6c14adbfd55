#pragma once
// Rollout collection (sb3's collect_rollouts): n_steps steps of every environment with actions sampled
// from the masked policy, stored with their masks, rewards of truncated steps bootstrapped.
#include <cstdint>
#include <vector>

#include <ATen/core/Generator.h>

#include "env/solver.hpp"
#include "env/vec_env.hpp"
#include "ppo/actor_critic.hpp"
#include "ppo/communicator.hpp"
#include "ppo/rollout_buffer.hpp"

namespace cubeswarm::ppo {

struct RolloutResult {
  std::vector<float> last_values;  ///< V(state after the last step), per environment
  std::vector<float> last_dones;   ///< whether the last step ended the episode, per environment
  std::vector<float> greedy_last_values, greedy_last_dones;  ///< the same for the shadow (with greedy_advantages)
  std::vector<env::EpisodeStats> finished;  ///< episodes finished during the rollout, in order
  std::vector<int> finished_steps;  ///< the rollout step each of them finished in
  long long optimal_actions = 0;   ///< sampled actions that were optimal (with `labeller`)
  int greedy_episodes = 0;         ///< episodes of the greedy environments finished during the rollout
  double greedy_successes = 0;
  int greedy_loops = 0;            ///< of those, the ones ended by a return to an earlier configuration
  double env_seconds = 0, forward_seconds = 0, label_seconds = 0;
  long long forward_nodes = 0;     ///< cubes passed through the network (for flop counts)
};

/// Fills every sample of `buffer` (observation, mask, action, reward, value, log-probability, episode
/// start). A truncated (not terminated) step gets reward r + γ · V(final state) (SPEC §6).
/// `episode_start[e]`: whether env e's current observation starts an episode; updated for the next
/// rollout. Runs without gradients.
///
/// Demonstrations: with a `labeller`, every observation also gets the solver's optimal actions
/// (buffer.optimal; a state without any, which training never visits, gets its legal mask, so that its
/// imitation loss is 0). With `greedy_envs` (with or without a labeller), those environments step
/// alongside with the policy's arg-max actions (the deployed policy, SPEC §7) in the same forward passes,
/// and fill `greedy_buffer` [n_steps][greedy envs] with their states, masks, arg-max actions, episode
/// starts and loop lengths (labelled too with a labeller): where greedy evaluation would go, for the imitation and
/// reversal losses (DAgger on the deployed policy). They are not PPO samples. With `greedy_advantages`
/// the shadow's rewards (truncations bootstrapped as above), values and the log-probabilities of its
/// arg-max actions are stored too, and its last values and dones returned, for its own GAE
/// (TrainConfig::greedy_advantage_coef).
struct Demonstrations {
  const env::OptimalSolver* labeller = nullptr;
  env::VecEnv* greedy_envs = nullptr;
  RolloutBuffer* greedy_buffer = nullptr;
  bool greedy_advantages = false;
};
/// Data-parallel rollouts (ppo/communicator.hpp): `envs` are environments [share.first, share.first +
/// share.count) of share.total, and their actions are those one process stepping all of them would
/// sample (the generator in the same state on every rank). Without `ranks`: one process, all of `envs`.
struct RolloutRanks {
  Communicator* ranks = nullptr;
  EnvShare share;
};
RolloutResult collect_rollout(ActorCritic& policy, env::VecEnv& envs, RolloutBuffer& buffer,
                              std::vector<std::uint8_t>& episode_start, at::Generator& generator, float gamma,
                              const Demonstrations& demonstrations = {}, const RolloutRanks& ranks = {});

/// A state's demonstration labels (`width` bytes, 1 = a move to imitate) as the imitation loss reads them:
/// where they name no move, its legal mask instead, so that −log Σ over the labelled moves is 0 there.
/// Returns whether they named a move.
bool labels_or_legal_mask(std::uint8_t* labels, const std::uint8_t* legal, int width);

}  // namespace cubeswarm::ppo
