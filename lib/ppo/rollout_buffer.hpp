#pragma once
// Rollout storage preallocated for [n_steps][n_envs] samples of up to `max_cubes` cubes each:
// observations (cube positions and the cubes' moved flags; samples may differ in N), the legal masks they were acted on with, actions, rewards, values, log-probabilities, episode starts,
// and the advantages/returns computed from them (SPEC §6: masks are stored and reused in the update);
// with demonstrations, the solver's optimal actions of every observation.
#include <cstdint>
#include <vector>

#include "graph/cell.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::ppo {

class RolloutBuffer {
 public:
  /// `actions_per_cube`: the swarm's (the width of a cube's mask).
  RolloutBuffer(int n_steps, int n_envs, int max_cubes, int actions_per_cube);

  int n_steps() const { return n_steps_; }
  int n_envs() const { return n_envs_; }
  int size() const { return n_steps_ * n_envs_; }
  int actions_per_cube() const { return per_cube_; }

  /// Sample index of (step, env): step * n_envs + env.
  int index(int step, int env) const { return step * n_envs_ + env; }

  /// Samples are stored in index order, from 0 on in every rollout (each one placed after the previous).
  /// `moved`: the cubes' moved flags (env::Environment::moved); null: none has moved.
  void store_observation(int sample, const graph::Ensemble& ensemble, const std::uint8_t* mask, bool episode_start,
                         const std::uint8_t* moved = nullptr);
  int num_cubes(int sample) const { return cubes_[sample]; }
  const graph::Cell* positions(int sample) const { return &positions_[first_[sample]]; }
  const std::uint8_t* mask(int sample) const { return &masks_[per_cube_ * first_[sample]]; }
  const std::uint8_t* moved(int sample) const { return &moved_[first_[sample]]; }
  /// The A·N optimal-action labels of a sample (filled only when training with demonstrations).
  std::uint8_t* optimal(int sample) { return &optimal_[per_cube_ * first_[sample]]; }
  const std::uint8_t* optimal(int sample) const { return &optimal_[per_cube_ * first_[sample]]; }

  /// Flat [n_steps * n_envs] arrays, index(step, env).
  std::vector<std::int64_t> actions;
  std::vector<float> rewards, values, log_probs, episode_starts, advantages, returns;
  /// Where the action took the environment back to a configuration of its episode, which ended there
  /// (env::VecEnv::set_on_revisit; the greedy shadow's loops, however long): the loop's length, the
  /// moves since the episode had that configuration, this one included; 0 elsewhere.
  std::vector<int> loop_lengths;

 private:
  int n_steps_, n_envs_;
  std::size_t per_cube_;
  std::vector<std::size_t> first_;       // [size] the sample's first cube in positions_
  std::vector<int> cubes_;               // [size] its N
  std::vector<graph::Cell> positions_;   // Σ N over samples (capacity size · max_cubes)
  std::vector<std::uint8_t> masks_;      // Σ A·N
  std::vector<std::uint8_t> optimal_;    // Σ A·N
  std::vector<std::uint8_t> moved_;      // Σ N
};

}  // namespace cubeswarm::ppo
