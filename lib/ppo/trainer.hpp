#pragma once
// Masked PPO (SPEC §6, the semantics of sb3-contrib's MaskablePPO) training a graph-native policy on a
// batch of pivoting-cube environments. The whole loop is train() in trainer.cpp, top to bottom.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ppo/config.hpp"

namespace cubeswarm::ppo {

class Communicator;

/// Perturbation levels logged in metrics.csv: m = 1, 2, 4, …, kMaxCurriculumLevel (curriculum_max's bound).
constexpr int levels_up_to(int max_moves) { return max_moves > 1 ? 1 + levels_up_to(max_moves / 2) : 1; }
inline constexpr int kLoggedLevels = levels_up_to(kMaxCurriculumLevel);

/// One row of metrics.csv, logged after every update.
struct UpdateLog {
  int update = 0;
  long long steps = 0;     ///< environment steps so far
  double seconds = 0;      ///< wall time so far
  double policy_loss = 0, value_loss = 0, entropy_loss = 0;
  double approx_kl = 0;    ///< mean of (r − 1) − log r over minibatches (sb3's estimator)
  double clip_fraction = 0;
  double first_ratio_error = 0;   ///< max |ratio − 1| in the first minibatch (parameters unchanged: 0)
  int minibatch_steps = 0;        ///< optimizer steps taken: n_epochs · ceil(rollout / batch_size) unless target_kl stopped the update
  double explained_variance = 0;  ///< 1 − Var(returns − values) / Var(returns) over the rollout
  int episodes = 0;        ///< episodes finished during this update's rollout
  double episode_return = 0, episode_length = 0, success_rate = 0;  ///< means over those episodes (NaN if none)
  double loop_rate = 0;    ///< the share of them that a loop ended (end_loops; NaN: off or none)
  double steps_per_second = 0;
  // The start distribution this update's rollout drew from (shares of episodes) and the curriculum's
  // success estimates after it (NaN for levels not in the curriculum or not yet measured; logged also
  // without the curriculum, where every start is random growth).
  double start_random_share = 1;                 ///< random-growth starts
  std::array<double, kLoggedLevels> start_share{};  ///< starts perturbed by m = 2^k moves
  std::array<double, kLoggedLevels> level_success{};
  double random_growth_success = 0;
  // Demonstrations (imitation_coef > 0).
  double imitation_loss = 0;           ///< mean −log Σ_{a optimal} π(a|s) over the minibatches
  double optimal_action_share = 0;     ///< share of the rollout's sampled actions that were optimal; with the
                                       ///< planner's labels, of the labelled shadow states whose arg-max action was its (NaN: off)
  long long labelled_states = 0;       ///< labelled states so far (training cost beside the steps)
  double greedy_success_rate = 0;      ///< episodes of the greedy shadow environment that succeeded (NaN: none)
  double greedy_loop_rate = 0;         ///< those ended by a loop (greedy_end_loops; NaN: none finished)
  // Reversals (ppo/reversals.hpp).
  double reversal_share = 0;           ///< share of the rollout's steps that moved a cube straight back
  double greedy_revisit_share = 0;     ///< share of the shadow's arg-max steps that went back to a recent configuration (NaN: no greedy_revisit_rows)
  double reversal_loss = 0;            ///< mean −log(1 − π(reverse | s)) over the minibatches (0: off)
  double greedy_policy_loss = 0;       ///< mean clipped objective on the shadow rows' arg-max moves (NaN: no greedy_advantage_coef)
  // Self-imitation (self_imitation_coef).
  double self_imitation_loss = 0;      ///< mean loss of the replay rows over the minibatches (NaN: off)
  double self_imitation_positive = 0;  ///< share of those rows with R > V(s), the rows that pull (NaN: off)
  int self_imitation_states = 0;       ///< states in the replay after this update's rollout
  // Model selection (select_every).
  double validation_success = 0;       ///< greedy success on the validation starts (NaN: not evaluated this update)
  double validation_average_success = 0;  ///< the same for the weight average (NaN: not evaluated, or no select_average)
  double validation_seconds = 0;       ///< the time those evaluations took (included in seconds)
  // Where the time went (seconds, this update).
  double env_seconds = 0, label_seconds = 0, rollout_forward_seconds = 0, update_forward_seconds = 0,
         backward_seconds = 0, optimizer_seconds = 0;
  double flops = 0;          ///< matrix-product floating-point operations of this update (forward + backward)
};

struct TrainOptions {
  std::string out_dir;   ///< model/, config.json, metrics.csv, checkpoints/
  bool resume = false;   ///< continue from the latest checkpoint in out_dir (none there: start from the beginning)
  bool progress = true;  ///< progress line on stderr
  std::function<void(const UpdateLog&)> on_update;  ///< called after every update (tests, tools)
  /// Data-parallel training (ppo/communicator.hpp): this process is one rank of ranks->world_size(),
  /// stepping its share of the environments; every rank takes the same steps on the same model and
  /// rank 0 alone writes files and progress. nullptr: this process alone.
  Communicator* ranks = nullptr;
};

struct TrainSummary {
  std::vector<UpdateLog> log;
  int selected_update = 0;       ///< model selection: the update whose policy is out_dir/model (0: off)
  double selected_success = 0;   ///< its validation success
  bool selected_average = false; ///< out_dir/model is the weight average of that update (select_average), not its policy
  long long steps = 0;
  double seconds = 0;
  double flops = 0;
};

/// Trains as configured; writes out_dir/{model/, config.json, metrics.csv} and checkpoints (with model
/// selection also out_dir/{last-model/, selection.json})
/// (`cubeswarm figures --curve` draws the training curve from metrics.csv). The same config (seed, threads) gives the same result, also across a resume.
/// Throws std::invalid_argument for a bad config and std::runtime_error on I/O failure.
/// With several ranks: the same result as one process up to float rounding (the gradients of each
/// minibatch are summed in a different order); not supported, with an error saying so: resuming,
/// checkpoints (none are written) and imitation_greedy_rows.
TrainSummary train(TrainConfig config, const TrainOptions& options);

}  // namespace cubeswarm::ppo
