#pragma once
// Reward, termination and truncation of SPEC §3.
namespace cubeswarm::env {

inline constexpr double kAlpha0 = 0.7, kAlpha1 = 0.7, kGamma0 = 1.2, kGamma1 = 1.2;

/// Reward at step t for overlap `overlap` (O(t)) after `previous` (O(t-1)), N cubes, step limit S_max:
/// 1 if O(t) = N; else +α0/S_max·(O(t)/N)^γ0 if O(t) >= O(t-1); else −α1/S_max·(O(t)/N)^γ1.
double reward(int overlap, int previous, int num_cubes, int max_steps);

/// The episode terminates when the target is reached: O(t) = N.
constexpr bool terminates(int overlap, int num_cubes) { return overlap == num_cubes; }
/// It is truncated (not terminated) when `steps` reaches S_max without reaching the target.
constexpr bool truncates(int overlap, int num_cubes, int steps, int max_steps) {
  return !terminates(overlap, num_cubes) && steps >= max_steps;
}

}  // namespace cubeswarm::env
