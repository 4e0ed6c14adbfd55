#include "gnn/dense_reference.hpp"

#include <algorithm>
#include <stdexcept>

#include <torch/torch.h>

namespace cubeswarm::gnn {
namespace {

torch::Tensor mirror(const torch::Tensor& kernel) { return kernel.flip({3}); }

// The conv2d kernel and bias of one layer with the x/y blocks stacked as channels.
std::pair<torch::Tensor, torch::Tensor> stacked_kernel(const DenseLayer& layer, const std::string& variant) {
  if (layer.kind == "single") return {layer.weight0, layer.bias};
  const torch::Tensor bias = torch::cat({layer.bias, layer.bias});
  if (layer.kind == "split") return {torch::cat({layer.weight0, mirror(layer.weight0)}), bias};
  if (layer.kind != "pair") throw std::invalid_argument("unknown dense layer kind '" + layer.kind + "'");
  const torch::Tensor top = torch::cat({layer.weight0, layer.weight1}, 1);
  const torch::Tensor bottom = variant == "paper" ? torch::cat({layer.weight1, layer.weight0}, 1)
                                                  : torch::cat({mirror(layer.weight1), mirror(layer.weight0)}, 1);
  return {0.5 * torch::cat({top, bottom}), bias};
}

struct Images {
  torch::Tensor mask;    // [B, 1, H, W]
  torch::Tensor pixels;  // [num_cubes] flat index b*H*W + row*W + col of each cube
  torch::Tensor sizes;   // [B]
};

Images rasterise(const std::vector<const graph::Ensemble*>& ensembles, DenseGrid grid,
                 const torch::TensorOptions& options) {
  std::int64_t height = grid.fixed_size, width = grid.fixed_size, cubes = 0;
  for (const graph::Ensemble* e : ensembles) {
    const graph::Bounds b = e->bounds();
    if (grid.fixed_size > 0 && (b.width() > grid.fixed_size || b.height() > grid.fixed_size))
      throw std::invalid_argument("an ensemble of bounding box " + std::to_string(b.width()) + "x" +
                                  std::to_string(b.height()) + " does not fit the fixed grid " +
                                  std::to_string(grid.fixed_size));
    if (grid.fixed_size == 0) {
      height = std::max<std::int64_t>(height, b.height());
      width = std::max<std::int64_t>(width, b.width());
    }
    cubes += e->size();
  }
  const std::int64_t batch = std::int64_t(ensembles.size());
  Images images;
  images.pixels = torch::empty({cubes}, torch::kLong);
  images.sizes = torch::empty({batch}, options);
  torch::Tensor mask = torch::zeros({batch * height * width}, torch::kDouble);
  double* m = mask.data_ptr<double>();
  std::int64_t* pix = images.pixels.data_ptr<std::int64_t>();
  for (std::int64_t g = 0; g < batch; ++g) {
    const graph::Ensemble& e = *ensembles[g];
    const graph::Bounds b = e.bounds();
    const std::int64_t top = grid.fixed_size ? (height - b.height()) / 2 : 0;
    const std::int64_t left = grid.fixed_size ? (width - b.width()) / 2 : 0;
    for (const graph::Cell c : e.positions()) {
      const std::int64_t at = (g * height + top + (b.max_y - c.y)) * width + left + (c.x - b.min_x);
      m[at] = 1.0;
      *pix++ = at;
    }
    images.sizes[g] = double(e.size());
  }
  images.mask = mask.to(options.dtype()).view({batch, 1, height, width});
  return images;
}

}  // namespace

DenseModel dense_model(const PolicyNetImpl& net) {
  DenseModel model;
  model.family = net.config().family;
  model.variant = net.config().variant;
  model.kernel = net.config().kernel;
  model.actions = net.config().actions;
  for (const StencilConv& layer : net.layers()) {
    const std::vector<torch::Tensor> kernels = layer->kernels();
    DenseLayer dense;
    switch (layer->spec().tying) {
      case Tying::kNone:
      case Tying::kRotation: dense.kind = "single"; break;
      case Tying::kMirrorSplit: dense.kind = "split"; break;
      case Tying::kMirrorPair:
      case Tying::kMirrorPairPaper: dense.kind = "pair"; break;
    }
    dense.weight0 = kernels[0];
    if (kernels.size() > 1) dense.weight1 = kernels[1];
    dense.bias = layer->bias;
    model.layers.push_back(dense);
  }
  model.policy_weight = net.action_weight.t();
  model.policy_bias = net.action_bias;
  model.value_weight = net.value_weight;
  model.value_bias = net.value_bias;
  return model;
}

PolicyOutput dense_run(const DenseModel& model, const std::vector<const graph::Ensemble*>& ensembles,
                       DenseGrid grid) {
  if (ensembles.empty()) throw std::invalid_argument("dense_run: no ensembles");
  const Images images = rasterise(ensembles, grid, model.value_weight.options());
  const StackedModel stacked = stacked_model(model);
  torch::Tensor h = images.mask;
  for (const auto& [kernel, bias] : stacked.layers)
    h = torch::conv2d(h, kernel, bias, 1, kernel.size(2) / 2).relu_() * images.mask;
  const std::int64_t rows = stacked.value_weight.size(0);
  PolicyOutput out;
  const std::int64_t actions = stacked.head_bias.size(0);
  const torch::Tensor logit_image = torch::conv2d(h, stacked.head_weight.reshape({actions, rows, 1, 1}), stacked.head_bias);
  out.logits = logit_image.permute({0, 2, 3, 1}).reshape({-1, actions}).index_select(0, images.pixels);
  const torch::Tensor value_image = torch::conv2d(h, stacked.value_weight.reshape({1, rows, 1, 1}));
  out.value = value_image.sum({1, 2, 3}) / images.sizes + stacked.value_bias;
  return out;
}

StackedModel stacked_model(const DenseModel& model) {
  StackedModel stacked;
  for (const DenseLayer& layer : model.layers) stacked.layers.push_back(stacked_kernel(layer, model.variant));
  stacked.head_weight = model.policy_weight, stacked.head_bias = model.policy_bias;
  stacked.value_weight = model.value_weight, stacked.value_bias = model.value_bias;
  if (model.family == "mr") {  // ccw = ½(R0·x + R1·y) + a, cw = ½(R1·x + R0·y) + a; value reads ½(x + y)
    stacked.head_weight = 0.5 * torch::cat({model.policy_weight, model.policy_weight.flip({0})}, 1);
    stacked.head_bias = torch::cat({model.policy_bias, model.policy_bias});
    stacked.value_weight = 0.5 * torch::cat({model.value_weight, model.value_weight});
  }
  return stacked;
}

PolicyOutput dense_forward(PolicyNetImpl& net, const std::vector<const graph::Ensemble*>& ensembles, DenseGrid grid) {
  return dense_run(dense_model(net), ensembles, grid);
}

}  // namespace cubeswarm::gnn
