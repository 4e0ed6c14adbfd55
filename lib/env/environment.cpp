#include "env/environment.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "env/initial.hpp"

namespace cubeswarm::env {

Environment::Environment(Target target, int max_steps)
    : target_(std::move(target)),
      step_limit_(max_steps > 0 ? max_steps : target_.max_steps),
      max_steps_(step_limit_),
      ensemble_(target_.cells),
      overlap_(target_.cells, target_.swarm->lattice()),
      legal_(*target_.swarm) {
  if (step_limit_ <= 0) throw std::invalid_argument("episode step limit must be positive");
  reset(target_.cells);
}

void Environment::reset(const std::vector<graph::Cell>& cells) {
  if (int(cells.size()) != target_.size())
    throw std::invalid_argument("configuration has " + std::to_string(cells.size()) + " cubes, target '" +
                                target_.name + "' has " + std::to_string(target_.size()));
  if (std::string err = graph::validate_cells(cells, true); !err.empty()) throw std::invalid_argument(err);
  ensemble_ = graph::Ensemble(cells);
  overlap_.reset(cells);
  moved_.assign(cells.size(), 0);
  moved_cubes_ = 0;
  steps_ = 0;
  max_steps_ = step_limit_;
  global_mask_valid_ = false;
  local_mask_radius_ = -1;
  potential_ = compute_potential();
}

void Environment::set_shaping(RewardShaping shaping) {
  if (shaping.coef < 0) throw std::invalid_argument("reward shaping coefficient must be non-negative");
  if (shaping.enabled() && swarm().name() != "pivot2d")
    throw std::invalid_argument("reward shaping needs the pivot2d move bound; swarm " + swarm().name() +
                                " has none");
  shaping_ = shaping;
  if (shaping_.enabled() && !bound_) bound_.emplace(target_.cells);
  potential_ = compute_potential();
}

double Environment::compute_potential() {
  if (!shaping_.enabled()) return 0;
  return -double((*bound_)(ensemble_.positions()).moves) / num_cubes();
}

void Environment::limit_episode(int max_steps) {
  if (max_steps <= 0) throw std::invalid_argument("episode step limit must be positive");
  max_steps_ = std::min(max_steps, step_limit_);
}

void Environment::resume(const std::vector<graph::Cell>& cells, int steps, int max_steps,
                         const std::vector<std::uint8_t>& moved) {
  reset(cells);
  if (!moved.empty()) {
    if (moved.size() != cells.size())
      throw std::invalid_argument("cannot resume an episode of " + std::to_string(cells.size()) + " cubes with " +
                                  std::to_string(moved.size()) + " moved flags");
    for (std::size_t i = 0; i < moved.size(); ++i) {
      if (moved[i] > 1) throw std::invalid_argument("moved flag " + std::to_string(i) + " must be 0 or 1");
      moved_[i] = moved[i];
      moved_cubes_ += moved[i];
    }
  }
  if (max_steps > 0) limit_episode(max_steps);
  if (steps < 0 || steps >= max_steps_)
    throw std::invalid_argument("cannot resume an episode at step " + std::to_string(steps) + " of " +
                                std::to_string(max_steps_));
  steps_ = steps;
}

void Environment::reset_random_growth(Rng& rng) { reset(random_growth(target_, rng)); }

void Environment::reset_perturbed(int moves, Rng& rng) { reset(perturbed_target(target_, moves, rng)); }

const std::vector<std::uint8_t>& Environment::legal_mask(Connectivity connectivity) {
  std::vector<std::uint8_t>& mask = connectivity.is_global() ? global_mask_ : local_mask_;
  if (connectivity.is_global() ? global_mask_valid_ : local_mask_radius_ == connectivity.radius) return mask;
  mask.resize(num_actions());
  legal_.compute(ensemble_, connectivity, mask.data());
  if (connectivity.is_global()) global_mask_valid_ = true;
  else local_mask_radius_ = connectivity.radius;
  return mask;
}

StepResult Environment::step(int action) {
  if (done()) throw std::logic_error("step after the end of the episode (reset first)");
  if (action < 0 || action >= num_actions())
    throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                std::to_string(num_actions()) + ")");
  StepResult result;
  const int previous = overlap();
  // One action's check (O(1) in the usual case) unless the whole mask is at hand.
  const std::optional<Move> move = global_mask_valid_
                                       ? (global_mask_[action] ? std::optional(swarm().move_of_legal_action(ensemble_, action)) : std::nullopt)
                                       : swarm().legal_move(ensemble_, action, Connectivity::global());
  result.legal = move.has_value();
  if (result.legal) {
    apply(ensemble_, *move);
    overlap_.move(move->from, move->to);
    moved_cubes_ += 1 - moved_[move->cube];
    moved_[move->cube] = 1;
    global_mask_valid_ = false;
    // Only the cubes near the move can change their local entries.
    if (local_mask_radius_ >= 0)
      legal_.update_local(ensemble_, Connectivity::local(local_mask_radius_), local_mask_.data(), move->from, move->to);
  }
  ++steps_;
  result.overlap = overlap();
  result.reward = reward(result.overlap, previous, num_cubes(), full_budget_reward_ ? step_limit_ : max_steps_);
  if (shaping_.enabled()) {
    const double next = result.legal ? compute_potential() : potential_;
    result.reward += shaping_.coef * (next - potential_);
    potential_ = next;
  }
  result.terminated = terminated();
  result.truncated = truncated();
  return result;
}

}  // namespace cubeswarm::env
