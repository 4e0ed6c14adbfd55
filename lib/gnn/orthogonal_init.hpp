#pragma once
// Deterministic orthogonal initialisation of a policy network (SPEC §6, as stable-baselines3).
#include <cstdint>

#include <ATen/core/Tensor.h>
#include <ATen/core/Generator.h>

namespace cubeswarm::gnn {

class PolicyNetImpl;

/// Fills `matrix` ([rows, cols]) with gain * Q, Q having orthonormal rows (rows <= cols) or columns,
/// from QR of a standard normal draw with the signs of R's diagonal folded in (torch.nn.init.orthogonal_).
void orthogonal_(at::Tensor matrix, double gain, at::Generator& generator);

/// Every weight viewed as [C_out, fan_in] (the layout of torch's conv weight [out, in*k*k], here in tied
/// coefficients: fan_in = T * blocks * C_in) gets orthogonal_ with gain √2 in the extractor, 0.01 on the
/// action head ([2, C]: rows ccw, cw or R0, R1) and 1 on the value head ([1, C]); biases 0. The same
/// seed gives the same parameters (on one machine; LAPACK's QR may differ in the last bits elsewhere).
void orthogonal_init(PolicyNetImpl& net, std::uint64_t seed);

}  // namespace cubeswarm::gnn
