#include "gnn/orthogonal_init.hpp"

#include <cmath>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "gnn/policy_net.hpp"

namespace cubeswarm::gnn {

void orthogonal_(at::Tensor matrix, double gain, at::Generator& generator) {
  torch::NoGradGuard no_grad;
  const std::int64_t rows = matrix.size(0), cols = matrix.size(1);
  const bool wide = rows < cols;
  at::Tensor draw = at::randn({rows, cols}, generator, at::TensorOptions().dtype(at::kDouble));
  if (wide) draw = draw.t();
  auto [q, r] = at::linalg_qr(draw);
  q = q * at::sign(r.diagonal());
  if (wide) q = q.t();
  matrix.copy_(q * gain);
}

void orthogonal_init(PolicyNetImpl& net, std::uint64_t seed) {
  torch::NoGradGuard no_grad;
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(seed);
  for (const StencilConv& layer : net.layers()) {
    orthogonal_(layer->weight.t(), std::sqrt(2.0), generator);
    layer->bias.zero_();
  }
  orthogonal_(net.action_weight.t(), 0.01, generator);
  orthogonal_(net.value_weight.view({1, -1}), 1.0, generator);
  net.action_bias.zero_();
  net.value_bias.zero_();
}

}  // namespace cubeswarm::gnn
