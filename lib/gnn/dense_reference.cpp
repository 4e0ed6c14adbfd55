#include "gnn/dense_reference.hpp"

#include <algorithm>
#include <stdexcept>

#include <torch/torch.h>

namespace cubeswarm::gnn {
namespace {

torch::Tensor mirror(const torch::Tensor& kernel) { return kernel.flip({-1}); }  // dx -> -dx

// conv2d or conv3d, by the kernel's rank; "same" padding.
torch::Tensor convolve(const torch::Tensor& h, const torch::Tensor& kernel, const torch::Tensor& bias) {
  const std::int64_t pad = kernel.size(-1) / 2;
  return kernel.dim() == 5 ? torch::conv3d(h, kernel, bias, 1, pad) : torch::conv2d(h, kernel, bias, 1, pad);
}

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
  torch::Tensor mask;    // [B, 1, H, W] or [B, 1, D, H, W]
  torch::Tensor input;   // h^0: the mask, then with memory the moved flags, then with runs one image per axis
  torch::Tensor pixels;  // [num_cubes] flat index ((b*D + depth)*H + row)*W + col of each cube (D = 1 in 2D)
  torch::Tensor sizes;   // [B]
};

// The straight runs on the occupancy images m ([B·D·H·W], D = 1 in 2D), counted along the image's lines
// (independently of graph::straight_runs, which the graph path uses): per cube pixel its runs along the
// `dimension` axes, longest first, over its image's cube count; `dimension` images of 0 elsewhere.
torch::Tensor run_images(const double* m, std::int64_t batch, std::int64_t depth, std::int64_t height,
                         std::int64_t width, int dimension, const std::vector<double>& cube_counts) {
  const std::int64_t pixels = batch * depth * height * width;
  std::vector<std::int32_t> lengths(std::size_t(pixels * dimension), 0);
  const std::int64_t extents[3] = {width, height, depth}, strides[3] = {1, width, width * height};
  for (int a = 0; a < dimension; ++a)
    for (std::int64_t p = 0; p < pixels; ++p) {
      const bool line_start = (p / strides[a]) % extents[a] == 0;  // first pixel of its line along axis a
      if (!line_start) continue;
      for (std::int64_t k = 0; k < extents[a];) {
        std::int64_t end = k;
        while (end < extents[a] && m[p + end * strides[a]] > 0) ++end;
        for (std::int64_t j = k; j < end; ++j) lengths[std::size_t((p + j * strides[a]) * dimension + a)] = std::int32_t(end - k);
        k = end == k ? k + 1 : end;
      }
    }
  torch::Tensor out = torch::zeros({batch, dimension, depth * height * width}, torch::kDouble);
  double* o = out.data_ptr<double>();
  const std::int64_t per_image = depth * height * width;
  for (std::int64_t p = 0; p < pixels; ++p) {
    if (m[p] == 0) continue;
    std::vector<std::int32_t> runs(lengths.begin() + p * dimension, lengths.begin() + (p + 1) * dimension);
    std::sort(runs.rbegin(), runs.rend());
    const std::int64_t g = p / per_image;
    for (int a = 0; a < dimension; ++a) o[(g * dimension + a) * per_image + p % per_image] = runs[std::size_t(a)] / cube_counts[std::size_t(g)];
  }
  return out;
}

Images rasterise(const std::vector<const graph::Ensemble*>& ensembles, DenseGrid grid, int dimension,
                 const torch::TensorOptions& options, const CubeMemory& memory, bool runs) {
  if (!memory.empty() && memory.size() != ensembles.size())
    throw std::invalid_argument("dense reference: memory for " + std::to_string(memory.size()) + " ensembles, " +
                                std::to_string(ensembles.size()) + " given");
  const bool three_d = dimension == 3;
  std::int64_t height = grid.fixed_size, width = grid.fixed_size, depth = three_d ? grid.fixed_size : 1, cubes = 0;
  for (const graph::Ensemble* e : ensembles) {
    const graph::Bounds b = e->bounds();
    if (!three_d && b.depth() > 1) throw std::invalid_argument("a 3D ensemble cannot be drawn on a 2D image");
    if (grid.fixed_size > 0 && (b.width() > grid.fixed_size || b.height() > grid.fixed_size || b.depth() > depth))
      throw std::invalid_argument("an ensemble of bounding box " + std::to_string(b.width()) + "x" +
                                  std::to_string(b.height()) + (three_d ? "x" + std::to_string(b.depth()) : "") +
                                  " does not fit the fixed grid " + std::to_string(grid.fixed_size));
    if (grid.fixed_size == 0) {
      height = std::max<std::int64_t>(height, b.height());
      width = std::max<std::int64_t>(width, b.width());
      if (three_d) depth = std::max<std::int64_t>(depth, b.depth());
    }
    cubes += e->size();
  }
  const std::int64_t batch = std::int64_t(ensembles.size());
  Images images;
  images.pixels = torch::empty({cubes}, torch::kLong);
  images.sizes = torch::empty({batch}, options);
  torch::Tensor mask = torch::zeros({batch * depth * height * width}, torch::kDouble);
  double* m = mask.data_ptr<double>();
  std::int64_t* pix = images.pixels.data_ptr<std::int64_t>();
  for (std::int64_t g = 0; g < batch; ++g) {
    const graph::Ensemble& e = *ensembles[g];
    const graph::Bounds b = e.bounds();
    const std::int64_t front = grid.fixed_size && three_d ? (depth - b.depth()) / 2 : 0;
    const std::int64_t top = grid.fixed_size ? (height - b.height()) / 2 : 0;
    const std::int64_t left = grid.fixed_size ? (width - b.width()) / 2 : 0;
    for (const graph::Cell c : e.positions()) {
      const std::int64_t layer = g * depth + front + (b.max_z - c.z);
      const std::int64_t at = (layer * height + top + (b.max_y - c.y)) * width + left + (c.x - b.min_x);
      m[at] = 1.0;
      *pix++ = at;
    }
    images.sizes[g] = double(e.size());
  }
  images.mask = three_d ? mask.to(options.dtype()).view({batch, 1, depth, height, width})
                        : mask.to(options.dtype()).view({batch, 1, height, width});
  images.input = images.mask;
  if (!memory.empty()) {  // the moved flags at the cube pixels, 0 elsewhere
    torch::Tensor moved = torch::zeros({batch * depth * height * width}, torch::kDouble);
    double* out = moved.data_ptr<double>();
    const std::int64_t* at = images.pixels.data_ptr<std::int64_t>();
    for (std::int64_t g = 0; g < batch; ++g)
      for (int i = 0; i < ensembles[g]->size(); ++i) out[*at++] = memory[g][i];
    images.input = torch::cat({images.mask, moved.to(options.dtype()).view_as(images.mask)}, 1);
  }
  if (runs) {
    std::vector<double> counts;
    for (const graph::Ensemble* e : ensembles) counts.push_back(double(e->size()));
    std::vector<std::int64_t> shape = images.mask.sizes().vec();
    shape[1] = dimension;
    const torch::Tensor run = run_images(m, batch, depth, height, width, dimension, counts).view(shape);
    images.input = torch::cat({images.input, run.to(options.dtype())}, 1);
  }
  return images;
}

// h^{L+1} on the image (masked to the cubes after every layer), channels [x; y] for the mr kinds.
torch::Tensor run_layers(const std::vector<std::pair<torch::Tensor, torch::Tensor>>& stacked_layers, const Images& images) {
  if (!stacked_layers.empty() && stacked_layers.front().first.size(1) != images.input.size(1))
    throw std::invalid_argument("dense reference: the network reads " + std::to_string(stacked_layers.front().first.size(1)) +
                                " inputs per cube, the images carry " + std::to_string(images.input.size(1)) +
                                " (a network with memory needs the cubes' memory)");
  torch::Tensor h = images.input;
  for (const auto& [kernel, bias] : stacked_layers) h = convolve(h, kernel, bias).relu_() * images.mask;
  return h;
}

// The values of image h at the cube pixels: [num_cubes, C].
torch::Tensor at_cubes(const torch::Tensor& h, const Images& images) {
  const std::int64_t channels = h.size(1);
  return h.movedim(1, -1).reshape({-1, channels}).index_select(0, images.pixels);
}

}  // namespace

DenseLayer dense_layer(const StencilConvImpl& layer) {
  const std::vector<torch::Tensor> kernels = layer.kernels();
  DenseLayer dense;
  switch (layer.spec().tying) {
    case Tying::kNone:
    case Tying::kRotation: dense.kind = "single"; break;
    case Tying::kMirrorSplit: dense.kind = "split"; break;
    case Tying::kMirrorPair:
    case Tying::kMirrorPairPaper: dense.kind = "pair"; break;
  }
  dense.weight0 = kernels[0];
  if (kernels.size() > 1) dense.weight1 = kernels[1];
  dense.bias = layer.bias;
  return dense;
}

DenseModel dense_model(const PolicyNetImpl& net) {
  DenseModel model;
  model.family = net.config().family;
  model.variant = net.config().variant;
  model.kernel = net.config().kernel;
  model.dimension = net.config().dimension;
  model.actions = net.config().actions;
  model.runs = net.config().runs;
  for (const StencilConv& layer : net.layers()) model.layers.push_back(dense_layer(*layer));
  model.policy_weight = net.action_weight.t();
  model.policy_bias = net.action_bias;
  model.value_weight = net.value_weight;
  model.value_bias = net.value_bias;
  return model;
}

PolicyOutput dense_run(const DenseModel& model, const std::vector<const graph::Ensemble*>& ensembles,
                       DenseGrid grid, const CubeMemory& memory) {
  if (ensembles.empty()) throw std::invalid_argument("dense_run: no ensembles");
  const Images images = rasterise(ensembles, grid, model.dimension, model.value_weight.options(), memory, model.runs);
  const StackedModel stacked = stacked_model(model);
  const torch::Tensor h = run_layers(stacked.layers, images);
  // The heads are 1×1 convolutions: per pixel, a matrix product with the channels.
  PolicyOutput out;
  out.logits = torch::addmm(stacked.head_bias, at_cubes(h, images), stacked.head_weight.t());
  std::vector<std::int64_t> channel_axis(std::size_t(h.dim()), 1);
  channel_axis[1] = -1;
  const torch::Tensor value_image = (h * stacked.value_weight.reshape(channel_axis)).sum(1);
  out.value = value_image.flatten(1).sum(1) / images.sizes + stacked.value_bias;
  return out;
}

torch::Tensor dense_features(const std::vector<DenseLayer>& layers, const std::string& variant, int dimension,
                             const std::vector<const graph::Ensemble*>& ensembles, DenseGrid grid,
                             const CubeMemory& memory, bool runs) {
  if (ensembles.empty() || layers.empty()) throw std::invalid_argument("dense_features: no ensembles or no layers");
  const Images images = rasterise(ensembles, grid, dimension, layers.front().bias.options(), memory, runs);
  std::vector<std::pair<torch::Tensor, torch::Tensor>> stacked;
  for (const DenseLayer& layer : layers) stacked.push_back(stacked_kernel(layer, variant));
  return at_cubes(run_layers(stacked, images), images);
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

PolicyOutput dense_forward(PolicyNetImpl& net, const std::vector<const graph::Ensemble*>& ensembles, DenseGrid grid,
                           const CubeMemory& memory) {
  return dense_run(dense_model(net), ensembles, grid, memory);
}

}  // namespace cubeswarm::gnn
