#pragma once
// Floating-point operations of the policy's matrix products, for reporting achieved rates.
#include <cstdint>

namespace cubeswarm::gnn {
class PolicyNetImpl;
}

namespace cubeswarm::ppo {

/// Multiply-adds ×2 of one forward pass over `num_nodes` cubes: for every layer
/// 2 · (blocks_out · num_nodes) · (groups · blocks_in · C_in) · C_out, plus the heads. A backward pass
/// costs about twice this (gradients of the weights and of the layer inputs).
double forward_flops(const gnn::PolicyNetImpl& net, std::int64_t num_nodes);

}  // namespace cubeswarm::ppo
