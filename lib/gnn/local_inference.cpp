#include "gnn/local_inference.hpp"

#include <algorithm>
#include <stdexcept>

#include <torch/torch.h>

#include "gnn/dense_reference.hpp"
#include "gnn/policy_net.hpp"
#include "graph/stencil.hpp"
#include "graph/straight_runs.hpp"

namespace cubeswarm::gnn {
namespace {

std::vector<float> to_floats(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace

LocalInference::LocalInference(const PolicyNetImpl& net)
    : reads_memory_(net.config().reads_memory()), reads_runs_(net.config().runs) {
  if (net.config().dimension != 2) throw std::invalid_argument("LocalInference: square-lattice networks only");
  torch::NoGradGuard no_grad;
  const StackedModel model = stacked_model(dense_model(net));
  for (const auto& [kernel, bias] : model.layers) {
    Layer layer;
    layer.outputs = int(kernel.size(0)), layer.inputs = int(kernel.size(1)), layer.kernel = int(kernel.size(2));
    layer.weight = to_floats(kernel.permute({2, 3, 1, 0}));  // [r][c][in][out]
    layer.bias = to_floats(bias);
    layers_.push_back(std::move(layer));
  }
  head_weight_ = to_floats(model.head_weight);
  head_bias_ = to_floats(model.head_bias);
  value_weight_ = to_floats(model.value_weight);
  value_bias_ = to_floats(model.value_bias)[0];
}

void LocalInference::evaluate(const graph::Ensemble& ensemble, std::size_t l, const std::vector<int>& cubes) {
  const Layer& layer = layers_[l];
  const int half = layer.kernel / 2, width = layer.kernel * layer.kernel * layer.inputs;
  const std::int64_t rows = std::int64_t(cubes.size());
  gathered_.assign(std::size_t(rows) * width, 0.0f);
  for (std::int64_t k = 0; k < rows; ++k) {
    const graph::Cell at = ensemble.position(cubes[k]);
    float* row = &gathered_[std::size_t(k) * width];
    for (int r = 0; r < layer.kernel; ++r)
      for (int c = 0; c < layer.kernel; ++c) {
        const int other = ensemble.cube_at({at.x + c - half, at.y + half - r});
        if (other == graph::kNoCube) continue;
        const std::vector<float>& in = l == 0 ? inputs_ : activations_[l - 1];
        std::copy_n(&in[std::size_t(other) * layer.inputs], layer.inputs, row + std::size_t(r * layer.kernel + c) * layer.inputs);
      }
  }
  const torch::Tensor in = torch::from_blob(gathered_.data(), {rows, width});
  const torch::Tensor weight = torch::from_blob(const_cast<float*>(layer.weight.data()), {width, layer.outputs});
  const torch::Tensor bias = torch::from_blob(const_cast<float*>(layer.bias.data()), {layer.outputs});
  const torch::Tensor out = torch::addmm(bias, in, weight).relu_().contiguous();
  const float* o = out.data_ptr<float>();
  for (std::int64_t k = 0; k < rows; ++k)
    std::copy_n(o + k * layer.outputs, layer.outputs, &activations_[l][std::size_t(cubes[k]) * layer.outputs]);
  evaluations_ += rows;
}

void LocalInference::evaluate_heads(int cube) {
  const int channels = layers_.back().outputs;
  const float* h = &activations_.back()[std::size_t(cube) * channels];
  const int actions = int(head_bias_.size());
  for (int k = 0; k < actions; ++k) {
    float sum = head_bias_[k];
    for (int i = 0; i < channels; ++i) sum += head_weight_[std::size_t(k) * channels + i] * h[i];
    logits_[std::size_t(actions) * cube + k] = sum;
  }
}

void LocalInference::use_memory(const std::uint8_t* memory) {
  if (reads_memory_ && !memory)
    throw std::invalid_argument("LocalInference: the network reads what each cube remembers; no memory given");
  memory_ = memory;
}

void LocalInference::set_inputs(int n, int cube) {
  float* in = &inputs_[std::size_t(cube) * layers_.front().inputs];
  *in++ = 1.0f;
  if (reads_memory_) *in++ = float(memory_[cube]);
  if (reads_runs_) {
    double fractions[2];
    graph::run_inputs(&run_lengths_[2 * std::size_t(cube)], 2, n, fractions);
    in[0] = float(fractions[0]), in[1] = float(fractions[1]);
  }
}

void LocalInference::recount_line(const graph::Ensemble& ensemble, graph::Cell cell, int axis) {
  if (ensemble.cube_at(cell) == graph::kNoCube) return;
  const graph::Cell step = axis == 0 ? graph::Cell{1, 0} : graph::Cell{0, 1};
  graph::Cell first = cell;
  while (ensemble.cube_at(first - step) != graph::kNoCube) first = first - step;
  const std::size_t begin = changed_inputs_.size();
  for (graph::Cell c = first; ensemble.cube_at(c) != graph::kNoCube; c = c + step)
    changed_inputs_.push_back(ensemble.cube_at(c));
  const std::int32_t length = std::int32_t(changed_inputs_.size() - begin);
  for (std::size_t k = begin; k < changed_inputs_.size(); ++k) run_lengths_[2 * std::size_t(changed_inputs_[k]) + axis] = length;
}

void LocalInference::reset(const graph::Ensemble& ensemble, const std::uint8_t* memory) {
  use_memory(memory);
  const int n = ensemble.size();
  evaluations_ = 0;
  activations_.resize(layers_.size());
  all_.resize(n);
  for (int i = 0; i < n; ++i) all_[i] = i;
  if (reads_runs_) {
    const graph::Stencil faces = graph::build_stencil(ensemble, 3);
    run_lengths_ = graph::straight_runs(faces.index.data(), n, 3, graph::Lattice::square());
  }
  inputs_.assign(std::size_t(n) * layers_.front().inputs, 0.0f);
  for (int i = 0; i < n; ++i) set_inputs(n, i);
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    activations_[l].assign(std::size_t(n) * layers_[l].outputs, 0);
    evaluate(ensemble, l, all_);
  }
  logits_.assign(head_bias_.size() * n, 0);
  const int channels = layers_.back().outputs;
  feature_sum_.assign(channels, 0);
  for (int i = 0; i < n; ++i) {
    evaluate_heads(i);
    for (int c = 0; c < channels; ++c) feature_sum_[c] += activations_.back()[std::size_t(i) * channels + c];
  }
  stamp_.assign(n, 0);
}

const std::vector<int>& LocalInference::cubes_near(const graph::Ensemble& ensemble, const std::vector<graph::Cell>& centres,
                                                   int reach) {
  ++stamp_counter_;
  near_.clear();
  for (graph::Cell centre : centres)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int cube = ensemble.cube_at({centre.x + dx, centre.y + dy});
        if (cube != graph::kNoCube && stamp_[cube] != stamp_counter_) stamp_[cube] = stamp_counter_, near_.push_back(cube);
      }
  return near_;
}

void LocalInference::moved(const graph::Ensemble& ensemble, graph::Cell from, int cube, const std::uint8_t* memory) {
  use_memory(memory);
  evaluations_ = 0;
  const graph::Cell to = ensemble.position(cube);
  // The inputs that changed: the moved cube's (its memory), and with runs those of the lines that the
  // move broke (through the cells beside a) and joined (through b).
  changed_inputs_.assign(1, cube);
  if (reads_runs_)
    for (int axis = 0; axis < 2; ++axis) {
      const graph::Cell step = axis == 0 ? graph::Cell{1, 0} : graph::Cell{0, 1};
      recount_line(ensemble, from + step, axis);
      recount_line(ensemble, from - step, axis);
      recount_line(ensemble, to, axis);
    }
  centres_.assign(1, from);
  for (int i : changed_inputs_) {
    set_inputs(ensemble.size(), i);
    centres_.push_back(ensemble.position(i));
  }
  const int channels = layers_.back().outputs;
  int reach = 0;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    reach += layers_[l].kernel / 2;
    const std::vector<int>& changed = cubes_near(ensemble, centres_, reach);
    const bool last = l + 1 == layers_.size();
    if (last)
      for (int i : changed)
        for (int c = 0; c < channels; ++c) feature_sum_[c] -= activations_.back()[std::size_t(i) * channels + c];
    evaluate(ensemble, l, changed);
    if (last)
      for (int i : changed) {
        for (int c = 0; c < channels; ++c) feature_sum_[c] += activations_.back()[std::size_t(i) * channels + c];
        evaluate_heads(i);
      }
  }
}

double LocalInference::value() const {
  const int n = int(logits_.size() / head_bias_.size());
  double sum = 0;
  for (std::size_t c = 0; c < feature_sum_.size(); ++c) sum += double(value_weight_[c]) * feature_sum_[c];
  return sum / n + value_bias_;
}

}  // namespace cubeswarm::gnn
