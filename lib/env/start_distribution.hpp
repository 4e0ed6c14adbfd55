#pragma once
// Where episodes start (SPEC §3 and the adaptive curriculum): random growth with probability
// `random_growth_share`, otherwise the target perturbed by m random legal moves, m = moves[k] drawn with
// probability weights[k] / Σ weights. Shared by the training environments and the evaluation.
#include <string>
#include <vector>

#include "env/environment.hpp"
#include "env/random.hpp"

namespace cubeswarm::env {

struct StartDistribution {
  double random_growth_share = 1;  ///< in [0, 1]
  std::vector<int> moves;          ///< perturbation levels m ≥ 1
  std::vector<double> weights;     ///< relative weights of `moves` (≥ 0, not all 0 when share < 1)
  /// > 0: an episode perturbed by m moves ends after min(S_max, steps_per_move · m) steps, so that a
  /// failed easy start costs little; 0: S_max for every start.
  int steps_per_move = 0;

  static StartDistribution random_growth() { return {}; }
  static StartDistribution perturbed(int m) { return {0, {m}, {1}, 0}; }

  /// m of the next start (0 = random growth). Consumes random numbers only where there is a choice,
  /// so the single-component distributions draw exactly as plain random growth / perturbation does.
  int draw(Rng& rng) const;
  /// The only perturbation when the distribution is a single level, else 0.
  int single_perturbation() const;
  /// Throws std::invalid_argument saying what is wrong.
  void validate() const;
  /// Exact text form (hexfloat weights) for checkpoints, and its inverse.
  std::string to_text() const;
  static StartDistribution from_text(const std::string& text);

  bool operator==(const StartDistribution& o) const {
    return random_growth_share == o.random_growth_share && moves == o.moves && weights == o.weights &&
           steps_per_move == o.steps_per_move;
  }
};

/// Starts an episode of `episode` drawn from `start`; a perturbation that leads back onto the target
/// has no step to take and is redrawn (std::runtime_error after 1000 such draws). Applies the start's
/// step limit (steps_per_move). With `redraw_frozen` (training, where SPEC §6 makes a state without a
/// legal action an error), a start without any legal move (global check) is drawn again too; evaluation
/// keeps such starts and counts them. Above 11 cubes only: every 9- and 11-cube state has a legal move.
/// Returns m (0 = random growth).
int start_episode(Environment& episode, const StartDistribution& start, Rng& rng, bool redraw_frozen);

}  // namespace cubeswarm::env
