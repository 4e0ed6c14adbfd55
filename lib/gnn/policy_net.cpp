#include "gnn/policy_net.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include <torch/torch.h>

#include "graph/straight_runs.hpp"

namespace cubeswarm::gnn {

std::vector<LayerSpec> layer_specs(const ModelConfig& config) {
  const Tying pair = config.variant == "paper" ? Tying::kMirrorPairPaper : Tying::kMirrorPair;
  std::vector<LayerSpec> specs;
  const int layers = int(config.channels.size()) - 1;
  for (int l = 0; l < layers; ++l) {
    Tying tying = Tying::kNone;
    if (config.family == "rot") tying = Tying::kRotation;
    if (config.family == "mr") tying = l == 0 ? Tying::kMirrorSplit : pair;
    specs.push_back({tying, l + 1 < layers ? config.kernel : 1, config.channels[l], config.channels[l + 1], &config.lattice()});
  }
  return specs;
}

torch::Tensor initial_features(const CubeInputs& inputs, const GraphBatch& batch, const torch::TensorOptions& options) {
  const std::int64_t n = batch.num_nodes();
  std::vector<torch::Tensor> columns{torch::ones({n, 1}, options)};
  if (inputs.moved) {
    if (!batch.moved.defined())
      throw std::invalid_argument("the network reads what each cube remembers (memory \"moved\"); the batch carries no memory");
    columns.push_back(batch.moved.to(options.dtype()).view({-1, 1}));
  }
  if (inputs.runs) {
    const int d = batch.dimension;
    const torch::Tensor neighbours = batch.neighbours.contiguous();
    const std::vector<std::int32_t> runs =
        graph::straight_runs(neighbours.data_ptr<std::int64_t>(), n, batch.kernel, batch.lattice());
    torch::Tensor fractions = torch::empty({n, d}, torch::kDouble);
    double* out = fractions.data_ptr<double>();
    for (std::int64_t g = 0; g < batch.num_graphs(); ++g)
      for (std::int64_t i = batch.graph_offsets[g]; i < batch.graph_offsets[g + 1]; ++i)
        graph::run_inputs(&runs[std::size_t(i * d)], d, batch.graph_size(g), out + i * d);
    columns.push_back(fractions.to(options.dtype()));
  }
  return columns.size() == 1 ? columns.front() : torch::cat(columns, 1);
}

torch::Tensor extract_features(const std::vector<StencilConv>& layers, const GraphBatch& batch,
                               const torch::TensorOptions& options, const CubeInputs& inputs) {
  if (layers.front()->spec().in_channels != inputs.channels(batch.dimension))
    throw std::invalid_argument("the first layer reads " + std::to_string(layers.front()->spec().in_channels) +
                                " inputs per cube, the inputs named give " + std::to_string(inputs.channels(batch.dimension)));
  std::map<std::pair<Tying, int>, GatherTable> tables;
  torch::Tensor h = initial_features(inputs, batch, options);
  for (const StencilConv& layer : layers) {
    const LayerSpec& spec = layer->spec();
    const auto key = std::make_pair(spec.tying, spec.kernel);
    if (!layer->plain_matmul() && !tables.count(key)) tables.emplace(key, make_gather_table(spec, batch));
    h = layer->forward(h, layer->plain_matmul() ? GatherTable{} : tables.at(key)).relu_();
  }
  return h;
}

PolicyNetImpl::PolicyNetImpl(const ModelConfig& config) : config_(config) {
  config_.validate();
  const std::vector<LayerSpec> specs = layer_specs(config_);
  for (std::size_t l = 0; l < specs.size(); ++l)
    layers_.push_back(register_module("layer" + std::to_string(l), StencilConv(specs[l])));
  const std::int64_t c = config_.channels.back();
  action_weight = register_parameter("action_weight", torch::zeros({c, std::int64_t(config_.actions)}));
  action_bias = register_parameter("action_bias", torch::zeros({mirror_blocks() ? 1 : std::int64_t(config_.actions)}));
  value_weight = register_parameter("value_weight", torch::zeros({c}));
  value_bias = register_parameter("value_bias", torch::zeros({1}));
}

std::int64_t PolicyNetImpl::parameter_count() const {
  std::int64_t count = 0;
  for (const auto& p : parameters()) count += p.numel();
  return count;
}

torch::Tensor graph_mean(const torch::Tensor& u, const GraphBatch& batch) {
  if (batch.uniform()) return u.view({batch.num_graphs(), -1}).mean(1);
  return torch::zeros({batch.num_graphs()}, u.options()).index_add(0, batch.node_graph, u) /
         batch.graph_sizes.to(u.scalar_type());
}

PolicyOutput PolicyNetImpl::forward(const GraphBatch& batch) {
  const std::int64_t n = batch.num_nodes();
  const torch::Tensor h = extract_features(layers_, batch, action_weight.options(), config_.inputs());
  PolicyOutput out;
  if (!mirror_blocks()) {
    out.logits = torch::addmm(action_bias, h, action_weight);
    out.value = graph_mean(torch::mv(h, value_weight), batch) + value_bias;
    return out;
  }
  const torch::Tensor scores = torch::mm(h, action_weight);  // [2N, 2]: (x or y)·R0, (x or y)·R1
  out.logits = 0.5 * (scores.slice(0, 0, n) + scores.slice(0, n).flip({1})) + action_bias;
  out.value = graph_mean(0.5 * torch::mv(h, value_weight).view({2, n}).sum(0), batch) + value_bias;
  return out;
}

}  // namespace cubeswarm::gnn
