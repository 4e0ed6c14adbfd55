#pragma once
// A batch of E environments stepped together (EnvPool style) for PPO, of one target or of several sizes
// (each episode draws one of the targets). After reset() and every step() the buffers hold, per
// environment: the current ensemble, the global-check legal mask (uint8, environment e's 2·N_e entries
// at mask_offset(e), all environments back to back), reward (float [E]), terminated / truncated (uint8 [E]). Finished
// environments are reset automatically; the ensemble they ended in stays readable (final_ensemble) so
// PPO can bootstrap truncated episodes with V(final), and each finished episode leaves its statistics.
#include <cstdint>
#include <string>
#include <vector>

#include "env/environment.hpp"
#include "env/random.hpp"
#include "env/start_distribution.hpp"
#include "env/target.hpp"
#include "env/visited_configurations.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

/// What happens where an episode returns to a configuration it had (cube for cube).
enum class OnRevisit {
  kContinue,   ///< nothing: the episode goes on
  /// It ends there, truncated (training bootstraps the value past it): for environments stepped by an
  /// arg-max policy, which would repeat the cycle until S_max.
  kTruncate,
  /// It ends there as a failure, terminated (nothing is bootstrapped past it), as `eval --end-loops`
  /// counts it: training under the rule it is evaluated by.
  kTerminate,
};

struct EpisodeStats {
  int env = 0;          // which environment
  double return_ = 0;   // undiscounted sum of rewards
  int length = 0;       // steps
  bool success = false; // terminated (reached the target)
  bool looped = false;  // ended by returning to a configuration it had (set_on_revisit)
  int final_overlap = 0;
  int start_moves = 0;  // the start's perturbation m (0 = random growth)
};

class VecEnv {
 public:
  /// Environment e draws from its own stream Rng(derive_seed(seed, e)). `max_steps` <= 0: target's S_max.
  VecEnv(Target target, int num_envs, std::uint64_t seed, int max_steps = 0,
         StartDistribution start = StartDistribution::random_growth());
  /// Several targets (e.g. one shape at several sizes): every episode first draws one uniformly from its
  /// environment's stream (with one target nothing is drawn, so the streams equal the constructor above).
  /// `first_env` > 0: these are environments first_env, first_env + 1, … of a larger batch, drawing from
  /// streams derive_seed(seed, first_env + e) (one rank's share in data-parallel training).
  VecEnv(std::vector<Target> targets, int num_envs, std::uint64_t seed, int max_steps = 0,
         StartDistribution start = StartDistribution::random_growth(), int first_env = 0);

  /// Takes effect at each environment's next (auto-)reset; the curriculum hook.
  void set_start_distribution(StartDistribution start);
  const StartDistribution& start_distribution() const { return start_; }
  /// Potential-based reward shaping for every environment (env/reward.hpp), from now on; off by default.
  void set_shaping(RewardShaping shaping);
  /// Environment::set_full_budget_reward for every environment, from now on; off by default.
  void set_full_budget_reward(bool on);

  /// Not kContinue: an episode that returns to a configuration it had (cube for cube) ends there,
  /// truncated or terminated as the rule says, with loop_lengths() set for that step and the episode
  /// counted as looped (never as a success). Takes effect at each environment's next episode (set it
  /// before reset()). kContinue by default. `memory`: the policy reads the cubes' moved flags
  /// (Environment::moved), so a configuration repeats only with the same cubes moved.
  void set_on_revisit(OnRevisit rule, bool memory = false);
  /// The check the masks come from: global by default (SPEC §6's training masks); a local one as test
  /// time has it (SPEC §2) to train as the policy is evaluated. A local check can leave a state without
  /// a legal action, as it leaves evaluation stuck: such an episode ends there, terminated, a failure. A
  /// start without one gets the global mask until its first move. Set it before reset().
  void set_connectivity(Connectivity connectivity) { connectivity_ = connectivity; }
  /// Resets every environment; rewards/terminated/truncated are zeroed, masks filled.
  void reset();
  /// actions[e] in [0, 2·N_e) for every e. Steps all environments, auto-resets the finished ones and fills
  /// the buffers. Throws std::runtime_error naming the configuration if some state has no legal action.
  void step(const std::int64_t* actions);
  void step(const std::vector<std::int64_t>& actions);

  int num_envs() const { return int(envs_.size()); }
  int num_cubes(int e) const { return envs_[e].num_cubes(); }
  int num_actions(int e) const { return envs_[e].num_actions(); }
  int max_cubes() const;                 ///< the largest target's N
  std::size_t total_actions() const { return mask_offset_.back(); }  ///< Σ_e 2·N_e
  const std::vector<Target>& targets() const { return targets_; }
  const Target& target() const { return targets_.front(); }  ///< the first (with one target: the target)

  /// The current ensemble (after an auto-reset: the new episode's first state).
  const graph::Ensemble& ensemble(int e) const { return envs_[e].ensemble(); }
  /// The ensemble an episode ended in; valid for e whose terminated or truncated flag is set.
  const graph::Ensemble& final_ensemble(int e) const { return finals_[e]; }
  /// Its cubes' moved flags then (Environment::moved).
  const std::vector<std::uint8_t>& final_moved(int e) const { return final_moved_[e]; }
  const Environment& environment(int e) const { return envs_[e]; }

  const std::uint8_t* masks() const { return masks_.data(); }  // all environments' masks, in order
  const std::uint8_t* mask(int e) const { return masks_.data() + mask_offset_[e]; }
  std::size_t mask_offset(int e) const { return mask_offset_[e]; }
  const float* rewards() const { return rewards_.data(); }
  const std::uint8_t* terminated() const { return terminated_.data(); }
  const std::uint8_t* truncated() const { return truncated_.data(); }
  /// Where the last step returned to a configuration of the episode and ended it (set_on_revisit):
  /// the moves since the episode first had it, the loop's length; 0 elsewhere.
  const int* loop_lengths() const { return loop_lengths_.data(); }
  /// Everything the next step depends on (configurations mid-episode, their moved flags, step counters, returns, random
  /// streams, start distribution, each episode's start perturbation and target) as text, and its inverse
  /// for a VecEnv of the same targets and size; load_state throws std::invalid_argument on a mismatch or
  /// malformed text (it reads the formats v2, one target, v3, no visited configurations, and v4, no
  /// moved flags, of earlier checkpoints too).
  std::string save_state() const;
  void load_state(const std::string& text);

  /// Episodes that ended during the last step() (in environment order).
  const std::vector<EpisodeStats>& finished_episodes() const { return finished_; }

 private:
  void start_episode(int e);
  void use_target(int e, int k);  // environment e on target k from now on, with this VecEnv's reward settings
  void write_masks();  // lays the masks out again when a size changed, then copies every environment's

  std::vector<Target> targets_;
  int max_steps_;
  std::vector<int> target_of_;  // which target each environment's episode is on
  std::vector<std::size_t> mask_offset_;
  StartDistribution start_;
  RewardShaping shaping_;
  bool full_budget_reward_ = false;
  std::vector<Environment> envs_;
  std::vector<Rng> rngs_;
  std::vector<graph::Ensemble> finals_;
  std::vector<std::vector<std::uint8_t>> final_moved_;
  std::vector<double> returns_;
  std::vector<int> start_moves_;
  OnRevisit on_revisit_ = OnRevisit::kContinue;
  Connectivity connectivity_ = Connectivity::global();
  bool loops_see_memory_ = false;
  std::uint64_t loop_salt(int e) const;  // what besides the configuration must repeat
  std::vector<VisitedConfigurations> visited_;  // per environment, its episode's (unless kContinue)
  std::vector<std::uint8_t> masks_, terminated_, truncated_;
  std::vector<int> loop_lengths_;
  std::vector<float> rewards_;
  std::vector<EpisodeStats> finished_;
};

}  // namespace cubeswarm::env
