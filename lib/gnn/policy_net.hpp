#pragma once
// The policy network of SPEC §5 on the graph path: extractor, action head, value head.
#include <cstdint>
#include <vector>

#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>

#include "gnn/graph_batch.hpp"
#include "gnn/model_config.hpp"
#include "gnn/stencil_conv.hpp"

namespace cubeswarm::gnn {

struct PolicyOutput {
  torch::Tensor logits;  // [num_nodes, A]: the cube's actions (pivot2d: ccw, cw), batch node order
  torch::Tensor value;   // [num_graphs]
};

/// Extractor: L k×k StencilConv layers and one 1×1 layer, each followed by ReLU:
///   h^0 = 1 ([N, 1]; with memory "moved" [1, m] ([N, 2]), m_i = 1 once cube i has moved; with runs the
///         straight runs through cube i, longest first, over N: [1, (m,) r_1/N, …, r_d/N]),  h^{l+1} = ReLU(layer_l(h^l)),  h = h^{L+1}: [N, C] (mr: [2N, C], rows [x; y]).
/// Heads (A: action_weight [C, K] for the swarm's K actions per cube (pivot2d: 2), a: action_bias,
/// v: value_weight [C], c: value_bias [1]):
///   cnn/rot: logits_i = h_i A + a (a: [K], column 0 = ccw);      value_g = c + mean_{i in g} v·h_i
///   mr:      A = [R0 R1], a: [1],  ccw_i = ½(x_i·R0 + y_i·R1) + a, cw_i = ½(x_i·R1 + y_i·R0) + a,
///            value_g = c + mean_{i in g} v·½(x_i + y_i)
/// Tyings per family: cnn kNone; rot kRotation; mr kMirrorSplit first, then kMirrorPair (variant
/// "paper": kMirrorPairPaper) for the later k×k layers and the 1×1 layer.
/// Works in float and double (convert with ->to(torch::kDouble)).
class PolicyNetImpl : public torch::nn::Module {
 public:
  explicit PolicyNetImpl(const ModelConfig& config);  // validates; parameters zero until initialised

  /// `batch.kernel` must be at least the model's kernel, on the model's lattice.
  PolicyOutput forward(const GraphBatch& batch);

  int receptive_radius() const { return config_.receptive_radius(); }
  std::int64_t parameter_count() const;
  const ModelConfig& config() const { return config_; }
  /// Extractor layers in order: the k×k layers, then the 1×1 layer.
  const std::vector<StencilConv>& layers() const { return layers_; }
  bool mirror_blocks() const { return config_.family == "mr"; }

  torch::Tensor action_weight, action_bias, value_weight, value_bias;

 private:
  ModelConfig config_;
  std::vector<StencilConv> layers_;
};
TORCH_MODULE(PolicyNet);

/// The layers of the extractor of `config`, in order (tyings as above, on the config's lattice).
std::vector<LayerSpec> layer_specs(const ModelConfig& config);

/// h^0 [N, inputs.channels(d)]: per cube 1 (presence); with inputs.moved its flag m (batch.moved; throws
/// std::invalid_argument when the batch has none); with inputs.runs its straight runs along the d axes
/// (graph::straight_runs on batch.neighbours, so the batch's kernel must be >= 3), sorted longest first
/// and divided by its ensemble's size N.
torch::Tensor initial_features(const CubeInputs& inputs, const GraphBatch& batch, const torch::TensorOptions& options);

/// The extractor: h^0 = initial_features, h^{l+1} = ReLU(layer_l(h^l)); returns h^{L+1} ([N or 2N, C]).
/// Layers of equal (tying, kernel) gather along one table. `options` gives h's dtype. Throws
/// std::invalid_argument when the first layer does not read inputs.channels(d) channels.
torch::Tensor extract_features(const std::vector<StencilConv>& layers, const GraphBatch& batch,
                               const torch::TensorOptions& options, const CubeInputs& inputs = {});

/// Mean of per-node values per graph: out[g] = mean_{i in g} u[i]   (u: [num_nodes] -> [num_graphs]).
torch::Tensor graph_mean(const torch::Tensor& u, const GraphBatch& batch);

}  // namespace cubeswarm::gnn
