#include "ppo/rollout_buffer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace cubeswarm::ppo {

RolloutBuffer::RolloutBuffer(int n_steps, int n_envs, int max_cubes, int actions_per_cube)
    : actions(std::size_t(n_steps) * n_envs),
      rewards(actions.size()),
      values(actions.size()),
      log_probs(actions.size()),
      episode_starts(actions.size()),
      advantages(actions.size()),
      returns(actions.size()),
      loop_lengths(actions.size()),
      n_steps_(n_steps),
      n_envs_(n_envs),
      per_cube_(std::size_t(actions_per_cube)),
      first_(actions.size() + 1, 0),
      cubes_(actions.size(), 0),
      positions_(actions.size() * max_cubes),
      masks_(actions.size() * per_cube_ * max_cubes),
      optimal_(masks_.size()),
      moved_(positions_.size()) {}

void RolloutBuffer::store_observation(int sample, const graph::Ensemble& ensemble, const std::uint8_t* mask,
                                      bool episode_start, const std::uint8_t* moved) {
  const int n = ensemble.size();
  if (std::size_t(sample) >= cubes_.size() || first_[sample] + n > positions_.size())
    throw std::out_of_range("RolloutBuffer: sample " + std::to_string(sample) + " of " + std::to_string(n) +
                            " cubes does not fit");
  cubes_[sample] = n;
  first_[sample + 1] = first_[sample] + n;  // where the next sample goes
  std::copy(ensemble.positions().begin(), ensemble.positions().end(), positions_.begin() + std::ptrdiff_t(first_[sample]));
  std::copy(mask, mask + per_cube_ * n, masks_.begin() + std::ptrdiff_t(per_cube_ * first_[sample]));
  if (moved) std::copy(moved, moved + n, moved_.begin() + std::ptrdiff_t(first_[sample]));
  else std::fill_n(moved_.begin() + std::ptrdiff_t(first_[sample]), n, std::uint8_t(0));
  episode_starts[sample] = episode_start ? 1.f : 0.f;
}

}  // namespace cubeswarm::ppo
