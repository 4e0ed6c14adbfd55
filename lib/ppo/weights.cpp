#include "ppo/weights.hpp"

#include <stdexcept>

#include <torch/torch.h>

#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {

void copy_weights(const gnn::PolicyNetImpl& from, gnn::PolicyNetImpl& to) { blend_weights(from, to, 0); }

void blend_weights(const gnn::PolicyNetImpl& policy, gnn::PolicyNetImpl& average, double decay) {
  if (!(decay >= 0 && decay < 1)) throw std::invalid_argument("blend_weights: decay must be in [0, 1)");
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> source = policy.parameters(), destination = average.parameters();
  bool same = source.size() == destination.size();
  for (std::size_t i = 0; same && i < source.size(); ++i) same = source[i].sizes() == destination[i].sizes();
  if (!same) throw std::invalid_argument("blend_weights: the networks have different architectures");
  for (std::size_t i = 0; i < destination.size(); ++i) {
    if (decay == 0) {
      destination[i].copy_(source[i]);
    } else {
      destination[i].mul_(decay).add_(source[i], 1 - decay);
    }
  }
}

}  // namespace cubeswarm::ppo
