#pragma once
// Copies and running averages of a policy's weights: model selection keeps the best validated policy
// (a copy) and, with TrainConfig::select_average, the exponential moving average it validates beside it.
namespace cubeswarm::gnn {
class PolicyNetImpl;
}

namespace cubeswarm::ppo {

/// to ← from, parameter for parameter (the two of the same architecture).
void copy_weights(const gnn::PolicyNetImpl& from, gnn::PolicyNetImpl& to);

/// θ̄ ← d·θ̄ + (1 − d)·θ for every parameter tensor: θ the parameters of `policy`, θ̄ those of `average` (same
/// architecture), d = decay in [0, 1); d = 0 copies θ exactly. Called after every update with d = 0 at
/// the first, θ̄ after update t is Σ_{s ≤ t} w_s θ_s with w_s = (1 − d)·d^{t−s} for s > 1 and d^{t−1} for s = 1:
/// the last ~1/(1 − d) updates' policies. The policy networks have no buffers, so nothing else is averaged.
void blend_weights(const gnn::PolicyNetImpl& policy, gnn::PolicyNetImpl& average, double decay);

}  // namespace cubeswarm::ppo
