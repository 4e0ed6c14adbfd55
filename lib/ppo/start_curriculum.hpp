#pragma once
// Adaptive start distribution (a reverse curriculum in the spirit of Florensa et al. 2017, "Reverse
// Curriculum Generation for Reinforcement Learning": train where success is neither ~0 nor ~1).
//
// Episodes start from the target perturbed by m random legal moves, m in the levels 1, 2, 4, … up to
// `max_moves`, or from random growth (SPEC §3, the evaluation's distribution). Every finished training
// episode is recorded with its level; p_k is the number of successes among the last `window` episodes
// of level k, divided by `window` (episodes not yet played count as failures, so that one lucky
// episode does not master a level). The next starts are drawn from
//
//   random growth with probability  ρ = 0                                  if L = 0 (nothing learned)
//                                   ρ = ρ_min + (ρ_max − ρ_min) · L         otherwise,  L = mean_k p_k
//   level k otherwise, with weight   w_k = ε + p_{k−1} · (1 − p_k)          (p_{−1} = 1)
//                      or, gated,    w_k = p_{k−1} · (ε + 1 − p_k)
//
// so the mass sits on the first level not yet mastered whose predecessor is (the frontier), moves on
// smoothly as p_k rises (no single jump), keeps ε on every level (mastered ones are replayed, harder
// ones probed), and random-growth starts are always in the mix once anything is learned, their share
// rising with success. Gated, a level is drawn only in proportion to its predecessor's success: with
// levels up to thousands of moves, ε on every level would put most environment steps into S_max-long
// episodes of levels nothing solves yet (at line:25 with 13 levels no episode finished for updates on
// end). A start perturbed by m moves ends after min(S_max, steps_per_move · m) steps:
// with one environment and S_max = 2000, a failed one-move start would otherwise fill a whole rollout.
// No torch here.
#include <string>
#include <vector>

#include "env/start_distribution.hpp"

namespace cubeswarm::ppo {

struct CurriculumSettings {
  int max_moves = 32;           ///< largest perturbation level (levels 1, 2, 4, …, max_moves)
  int window = 20;              ///< episodes per level in its success estimate
  double floor = 0.05;          ///< ε: weight every level keeps
  double random_min = 0.1;      ///< ρ_min: random-growth share once anything is learned
  double random_max = 0.9;      ///< ρ_max: random-growth share when every level is mastered
  int steps_per_move = 20;      ///< step limit of a perturbed start per move of perturbation (0: S_max)
  bool gated = false;           ///< w_k = p_{k−1} · (ε + 1 − p_k): no level before its predecessor has successes
};

class StartCurriculum {
 public:
  explicit StartCurriculum(const CurriculumSettings& settings);

  /// A finished training episode that started `start_moves` from the target (0 = random growth).
  /// Perturbations that are not a level (e.g. from another distribution) are ignored.
  void record(int start_moves, bool success);
  /// The start distribution of the next episodes, from the current estimates.
  env::StartDistribution distribution() const;

  const std::vector<int>& levels() const { return levels_; }
  double level_success(int k) const;     ///< p_k (0 before any episode)
  bool level_played(int k) const;        ///< whether any episode of level k has been recorded
  double random_growth_success() const;  ///< the same estimate for random-growth starts (NaN before any)

  /// Exact text form of the windows (checkpoints) and its inverse; load throws std::invalid_argument
  /// on malformed text or different levels.
  std::string save_state() const;
  void load_state(const std::string& text);

 private:
  struct Window {  // the last `window` outcomes of one level, as a ring
    std::vector<char> outcomes;
    int next = 0;
    double rate(int window) const;  // successes / window, NaN before any episode
  };
  void push(Window& w, bool success) const;

  CurriculumSettings settings_;
  std::vector<int> levels_;
  std::vector<Window> windows_;  // one per level
  Window random_growth_;
};

}  // namespace cubeswarm::ppo
