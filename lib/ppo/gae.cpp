#include "ppo/gae.hpp"

namespace cubeswarm::ppo {

void compute_gae(int n_steps, int n_envs, const float* rewards, const float* values, const float* episode_starts,
                 const float* last_values, const float* last_dones, float gamma, float gae_lambda,
                 float* advantages, float* returns) {
  for (int e = 0; e < n_envs; ++e) {
    float last_gae = 0.f;
    for (int t = n_steps - 1; t >= 0; --t) {
      const int i = t * n_envs + e;
      const bool last = t == n_steps - 1;
      const float next_nonterminal = 1.f - (last ? last_dones[e] : episode_starts[i + n_envs]);
      const float next_value = last ? last_values[e] : values[i + n_envs];
      const float delta = rewards[i] + gamma * next_value * next_nonterminal - values[i];
      last_gae = delta + gamma * gae_lambda * next_nonterminal * last_gae;
      advantages[i] = last_gae;
      returns[i] = last_gae + values[i];
    }
  }
}

}  // namespace cubeswarm::ppo
