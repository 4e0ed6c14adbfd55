#pragma once
// Rollout storage preallocated for [n_steps][n_envs] samples: observations (cube positions), the
// legal masks they were acted on with, actions, rewards, values, log-probabilities, episode starts,
// and the advantages/returns computed from them (SPEC §6: masks are stored and reused in the update);
// with demonstrations, the solver's optimal actions of every observation.
#include <cstdint>
#include <vector>

#include "graph/cell.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::ppo {

class RolloutBuffer {
 public:
  RolloutBuffer(int n_steps, int n_envs, int num_cubes);

  int n_steps() const { return n_steps_; }
  int n_envs() const { return n_envs_; }
  int size() const { return n_steps_ * n_envs_; }
  int num_cubes() const { return num_cubes_; }
  int num_actions() const { return 2 * num_cubes_; }

  /// Sample index of (step, env): step * n_envs + env.
  int index(int step, int env) const { return step * n_envs_ + env; }

  void store_observation(int sample, const graph::Ensemble& ensemble, const std::uint8_t* mask, bool episode_start);
  const graph::Cell* positions(int sample) const { return &positions_[std::size_t(sample) * num_cubes_]; }
  const std::uint8_t* mask(int sample) const { return &masks_[std::size_t(sample) * num_actions()]; }
  /// [2N] optimal-action labels of a sample (filled only when training with demonstrations).
  std::uint8_t* optimal(int sample) { return &optimal_[std::size_t(sample) * num_actions()]; }
  const std::uint8_t* optimal(int sample) const { return &optimal_[std::size_t(sample) * num_actions()]; }

  /// Flat [n_steps * n_envs] arrays, index(step, env).
  std::vector<std::int64_t> actions;
  std::vector<float> rewards, values, log_probs, episode_starts, advantages, returns;

 private:
  int n_steps_, n_envs_, num_cubes_;
  std::vector<graph::Cell> positions_;   // [size][N]
  std::vector<std::uint8_t> masks_;      // [size][2N]
  std::vector<std::uint8_t> optimal_;    // [size][2N]
};

}  // namespace cubeswarm::ppo
