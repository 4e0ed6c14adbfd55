#pragma once
// Reward, termination and truncation of SPEC §3.
namespace cubeswarm::env {

inline constexpr double kAlpha0 = 0.7, kAlpha1 = 0.7, kGamma0 = 1.2, kGamma1 = 1.2;

/// Reward at step t for overlap `overlap` (O(t)) after `previous` (O(t-1)), N cubes, step limit S_max:
/// 1 if O(t) = N; else +α0/S_max·(O(t)/N)^γ0 if O(t) >= O(t-1); else −α1/S_max·(O(t)/N)^γ1.
/// Which S_max when the curriculum shortens an episode (20 steps per move of perturbation): scaled by
/// the short limit, a state one move from a 25-cube line earned 125× random growth's per-step reward
/// (2500/20), and a truncated episode bootstraps from the critic, so staying next to the target was worth
/// ~0.033/(1 − γ) ≈ 3 against 1 for reaching it; the sampled policy solved 25–60% of one-move starts
/// while it solved every random-growth start (docs/SCALING.md). Environment::set_full_budget_reward
/// scales by the configured S_max instead.
double reward(int overlap, int previous, int num_cubes, int max_steps);

/// The episode terminates when the target is reached: O(t) = N.
constexpr bool terminates(int overlap, int num_cubes) { return overlap == num_cubes; }
/// It is truncated (not terminated) when `steps` reaches S_max without reaching the target.
constexpr bool truncates(int overlap, int num_cubes, int steps, int max_steps) {
  return !terminates(overlap, num_cubes) && steps >= max_steps;
}

/// Optional shaping by the move bound, off in SPEC §3's reward: every step gains
/// F = coef · (Φ(s') − Φ(s)) = coef · (LB(s) − LB(s'))/N, LB the admissible bound of env/lower_bound.hpp
/// (Φ = −LB/N), so a move that brings the bound one closer earns coef/N and one that takes it back away
/// costs as much. Why: above ~25 cubes the success reward is hundreds of moves away (γ^T fades it) and
/// O(t) stays flat while a cube walks, so nothing else rewards progress. Why not Ng et al.'s γ·Φ(s') − Φ(s):
/// that form leaves every advantage unchanged once the critic has learned Φ, and ours did within 7
/// updates (explained variance 0.97 on line:25, no faster learning; docs/SCALING.md). Under discount γ,
/// F = (γΦ(s') − Φ(s)) + (1 − γ)Φ(s'): potential-based shaping plus a cost (1 − γ)·coef·LB(s')/N per
/// step, which keeps rewarding progress and biases towards moves that bring cubes closer early.
/// Undiscounted, an episode's F sums to coef·(LB(s_0) − LB(s_T))/N. coef = 0: SPEC §3's reward.
struct RewardShaping {
  double coef = 0;
  bool enabled() const { return coef > 0; }
};

}  // namespace cubeswarm::env
