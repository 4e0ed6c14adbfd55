#include "ppo/rollout_buffer.hpp"

#include <algorithm>

namespace cubeswarm::ppo {

RolloutBuffer::RolloutBuffer(int n_steps, int n_envs, int num_cubes)
    : actions(std::size_t(n_steps) * n_envs),
      rewards(actions.size()),
      values(actions.size()),
      log_probs(actions.size()),
      episode_starts(actions.size()),
      advantages(actions.size()),
      returns(actions.size()),
      n_steps_(n_steps),
      n_envs_(n_envs),
      num_cubes_(num_cubes),
      positions_(actions.size() * num_cubes),
      masks_(actions.size() * 2 * num_cubes),
      optimal_(masks_.size()) {}

void RolloutBuffer::store_observation(int sample, const graph::Ensemble& ensemble, const std::uint8_t* mask,
                                      bool episode_start) {
  std::copy(ensemble.positions().begin(), ensemble.positions().end(), positions_.begin() + std::size_t(sample) * num_cubes_);
  std::copy(mask, mask + num_actions(), masks_.begin() + std::size_t(sample) * num_actions());
  episode_starts[sample] = episode_start ? 1.f : 0.f;
}

}  // namespace cubeswarm::ppo
