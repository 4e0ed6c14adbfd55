#pragma once
// The policy as PPO sees it: per-cube logits and per-ensemble values for a batch of ensembles, on the
// graph path (message passing) or the dense conv2d reference, both over the same parameters.
#include <cstdint>
#include <vector>

#include <torch/types.h>

#include "gnn/dense_reference.hpp"
#include "gnn/graph_batch.hpp"
#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {

struct ActorCritic {
  gnn::PolicyNet net;
  bool dense = false;

  /// Fills `batch` (needed for the masked distribution) and returns logits [num_cubes, 2], value [B].
  /// `memory`: the cubes' moved flags, one entry per ensemble; read only by a network with memory.
  gnn::PolicyOutput evaluate(const std::vector<const graph::Ensemble*>& ensembles, gnn::GraphBatch& batch,
                             const gnn::CubeMemory& memory = {}) {
    static const gnn::CubeMemory none;
    const gnn::CubeMemory& read = net->config().reads_memory() ? memory : none;
    batch = gnn::make_batch(ensembles, net->config().kernel, net->config().lattice(), read);
    return dense ? gnn::dense_forward(*net, ensembles, {}, read) : net->forward(batch);
  }
};

/// Legal masks stored as uint8 [rows][width] (or graphs of different sizes back to back: rows = 1) as the
/// bool tensor MaskedCategorical takes (a copy).
inline torch::Tensor mask_tensor(const std::uint8_t* masks, std::int64_t rows, std::int64_t width) {
  return torch::from_blob(const_cast<std::uint8_t*>(masks), {rows, width}, torch::kUInt8).to(torch::kBool);
}

}  // namespace cubeswarm::ppo
