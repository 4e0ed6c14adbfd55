#pragma once
// Self-imitation's replay (Oh et al. 2018, "Self-Imitation Learning", ICML; TrainConfig::self_imitation_coef):
// the states of the training episodes that reached the target, each with the action taken there and the
// discounted return that followed it, R_t = Σ_k γ^k r_{t+k} (exact: the episode terminated). Episodes
// span rollouts, so each environment's open episode is kept until it ends; one that ends without
// reaching the target is dropped. Past `capacity` states the oldest go first.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "env/vec_env.hpp"
#include "graph/cell.hpp"
#include "ppo/rollout_buffer.hpp"

namespace cubeswarm::ppo {

class SuccessReplay {
 public:
  struct State {
    std::vector<graph::Cell> positions;
    std::vector<std::uint8_t> moved, mask;  ///< the cubes' moved flags; the legal mask the action was taken on
    std::int64_t action = 0;
    float return_ = 0;  ///< R_t (while the episode is open: the step's reward r_t)
  };

  SuccessReplay(int num_envs, int capacity, float gamma);

  /// Appends the rollout's samples (buffer [n_steps][num_envs]) to their environments' open episodes, step
  /// by step; `finished[k]` ended in rollout step `finished_steps[k]` (RolloutResult::finished) and joins
  /// the replay when it reached the target.
  void record(const RolloutBuffer& buffer, const std::vector<env::EpisodeStats>& finished,
              const std::vector<int>& finished_steps);

  int size() const { return int(states_.size()); }
  const State& operator[](int i) const { return states_[std::size_t(i)]; }

  /// The open episodes and the replay, for checkpoints; load_state("") empties both.
  std::string save_state() const;
  void load_state(const std::string& bytes);

 private:
  int capacity_;
  float gamma_;
  std::vector<std::vector<State>> open_;  // per environment: its current episode so far
  std::deque<State> states_;
};

}  // namespace cubeswarm::ppo
