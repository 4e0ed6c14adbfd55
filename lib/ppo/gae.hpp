#pragma once
// Generalised advantage estimation over a rollout stored time-major as [n_steps][n_envs]
// (stable-baselines3's RolloutBuffer.compute_returns_and_advantage, which MaskablePPO uses).
#include <vector>

namespace cubeswarm::ppo {

/// For t = T-1 … 0, per environment e:
///   next_nonterminal = 1 - (t == T-1 ? last_dones[e] : episode_starts[t+1][e])
///   next_value       = t == T-1 ? last_values[e] : values[t+1][e]
///   delta_t          = r_t + γ · next_value · next_nonterminal − V_t
///   A_t              = delta_t + γ λ · next_nonterminal · A_{t+1}
///   R_t              = A_t + V_t
/// `episode_starts[t][e]` is 1 when observation t began a new episode. Truncation is handled before
/// this, by adding γ·V(final state) to the reward of the truncated step (SPEC §6).
/// All arrays are flat, index t * n_envs + e; advantages and returns are overwritten.
void compute_gae(int n_steps, int n_envs, const float* rewards, const float* values, const float* episode_starts,
                 const float* last_values, const float* last_dones, float gamma, float gae_lambda,
                 float* advantages, float* returns);

}  // namespace cubeswarm::ppo
