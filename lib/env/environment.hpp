#pragma once
// One episode of the reconfiguration task (SPEC §3) for the target's swarm model: the ensemble, its overlap with the target, the
// step counter, reward, termination (O = N) and truncation (S_max steps).
#include <cstdint>
#include <optional>
#include <vector>

#include "env/lower_bound.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "env/random.hpp"
#include "env/reward.hpp"
#include "env/target.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

struct StepResult {
  double reward = 0;
  bool terminated = false;  // O(t) = N
  bool truncated = false;   // S_max steps without reaching the target
  int overlap = 0;          // O(t)
  bool legal = false;       // false: the action was illegal (global check) and changed nothing
};

class Environment {
 public:
  /// `max_steps` <= 0 takes the target's S_max. Until the first reset the ensemble is the target itself
  /// (an episode that is already over).
  explicit Environment(Target target, int max_steps = 0);

  /// Starts an episode from `cells` (as many cubes as the target, distinct, face-connected); throws
  /// std::invalid_argument saying what is wrong.
  void reset(const std::vector<graph::Cell>& cells);
  void reset_random_growth(Rng& rng);            // SPEC §3 random growth
  void reset_perturbed(int moves, Rng& rng);     // the target after `moves` random legal moves
  /// This episode ends after min(max_steps, the configured S_max) steps (a reset restores S_max); the
  /// reward's S_max is this limit unless set_full_budget_reward. For curriculum starts close to the target.
  void limit_episode(int max_steps);
  /// On: the per-step reward keeps the configured S_max when limit_episode shortens an episode, so that a
  /// state's reward does not depend on how far from the target its episode started (env/reward.hpp). Off
  /// (default): SPEC §3 read literally, S_max the episode's limit.
  void set_full_budget_reward(bool on) { full_budget_reward_ = on; }
  bool full_budget_reward() const { return full_budget_reward_; }
  /// Continues an episode saved after `steps` steps in configuration `cells` (checkpoints), with its
  /// limit `max_steps` (0: the configured S_max) and its cubes' moved flags (empty: none has moved).
  void resume(const std::vector<graph::Cell>& cells, int steps, int max_steps = 0,
              const std::vector<std::uint8_t>& moved = {});

  /// Adds the bound's shaping to every later step's reward (env/reward.hpp); the potential of the
  /// current configuration is computed now. Throws std::invalid_argument for a swarm other than pivot2d
  /// (the bound is proved for SPEC §2's pivots) or a negative coefficient.
  void set_shaping(RewardShaping shaping);
  const RewardShaping& shaping() const { return shaping_; }
  /// Φ(s) = −LB(s)/N of the current configuration (0 without shaping).
  double potential() const { return potential_; }

  /// Action a in [0, A·N) (A: the swarm model's actions per cube). Legal (global check): the move is made. Illegal: nothing changes, but it still
  /// counts as a step and is rewarded with O(t) = O(t-1). Throws std::logic_error after the episode
  /// ended and std::invalid_argument for an out-of-range action.
  StepResult step(int action);

  /// Legal-action mask over A·N actions: the global one cached until the next move, the local one of
  /// the radius last asked for kept up to date by each move (LegalMoves::update_local).
  const std::vector<std::uint8_t>& legal_mask(Connectivity connectivity = Connectivity::global());

  const graph::Ensemble& ensemble() const { return ensemble_; }
  const Target& target() const { return target_; }
  int num_cubes() const { return target_.size(); }
  int num_actions() const { return swarm().num_actions(target_.size()); }
  const SwarmModel& swarm() const { return *target_.swarm; }
  int overlap() const { return overlap_.value(); }
  int steps() const { return steps_; }
  /// Per cube, 1 once it has moved in this episode (the memory of networks with memory "moved",
  /// gnn::ModelConfig), and how many have. The set only grows within an episode, so the count tells
  /// two moments of one episode apart exactly when the sets differ (the loop checks use it).
  const std::vector<std::uint8_t>& moved() const { return moved_; }
  int moved_cubes() const { return moved_cubes_; }
  /// The salt of VisitedConfigurations::visit for a policy that reads the moved flags: equal exactly
  /// when the moved sets of two moments of this episode are. With `mover` ≥ 0: once that cube has moved.
  std::uint64_t moved_salt(int mover = -1) const {
    return 0x9E3779B97F4A7C15ull * std::uint64_t(moved_cubes_ + (mover >= 0 && !moved_[std::size_t(mover)]));
  }
  int max_steps() const { return max_steps_; }  ///< this episode's step limit
  bool terminated() const { return env::terminates(overlap(), num_cubes()); }
  bool truncated() const { return env::truncates(overlap(), num_cubes(), steps_, max_steps_); }
  bool done() const { return terminated() || truncated(); }
  /// A placement of the target reaching the current overlap (for drawing its outline).
  Placement best_placement() const { return overlap_.best_placement(); }

 private:
  Target target_;
  int step_limit_;  // the configured S_max
  int max_steps_;   // this episode's limit
  graph::Ensemble ensemble_;
  OverlapTracker overlap_;
  int steps_ = 0;
  std::vector<std::uint8_t> moved_;
  int moved_cubes_ = 0;
  LegalMoves legal_;
  std::vector<std::uint8_t> global_mask_, local_mask_;
  bool global_mask_valid_ = false;
  int local_mask_radius_ = -1;  // the radius local_mask_ holds; −1: none
  RewardShaping shaping_;
  bool full_budget_reward_ = false;
  std::optional<MoveLowerBound> bound_;  // only with shaping
  double potential_ = 0;
  double compute_potential();
};

}  // namespace cubeswarm::env
