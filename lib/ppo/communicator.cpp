#include "ppo/communicator.hpp"

#include <algorithm>
#include <stdexcept>

#include <torch/torch.h>

namespace cubeswarm::ppo {

void sum_gradients(Communicator& ranks, const std::vector<at::Tensor>& parameters) {
  if (ranks.world_size() == 1) return;
  std::vector<torch::Tensor> flat;
  for (const torch::Tensor& p : parameters)
    flat.push_back(p.grad().defined() ? p.grad().reshape({-1}) : torch::zeros({p.numel()}, p.options()));
  torch::Tensor all = torch::cat(flat);
  ranks.sum(all);
  std::int64_t offset = 0;
  for (const torch::Tensor& p : parameters) {
    const torch::Tensor summed = all.narrow(0, offset, p.numel()).view_as(p);
    if (p.grad().defined())
      p.mutable_grad().copy_(summed);
    else
      p.mutable_grad() = summed.clone();
    offset += p.numel();
  }
}

EnvShare env_share(int total_envs, int rank, int world_size) {
  if (world_size < 1 || rank < 0 || rank >= world_size)
    throw std::invalid_argument("rank " + std::to_string(rank) + " of " + std::to_string(world_size) + " ranks");
  if (total_envs < world_size)
    throw std::invalid_argument(std::to_string(world_size) + " ranks need at least as many environments, got " +
                                std::to_string(total_envs) + " (num_envs)");
  const int base = total_envs / world_size, extra = total_envs % world_size;
  return {rank * base + std::min(rank, extra), base + (rank < extra ? 1 : 0), total_envs};
}

}  // namespace cubeswarm::ppo
