#pragma once
// The dense-grid reference of SPEC §5: the same network on images with torch::conv2d (on the cubic
// lattice: on voxel grids with torch::conv3d).
#include <string>
#include <vector>

#include <ATen/core/Tensor.h>
#include <torch/types.h>

#include "gnn/policy_net.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::gnn {

/// One extractor layer as full kernels (entry [o][i][r][c] weights the input at (dx, dy) =
/// (c - k/2, k/2 - r), cross-correlation as conv2d), the form of the cubeswarm-dense-v1 export.
struct DenseLayer {
  std::string kind;      // "single" (cnn/rot), "split" (mr first layer), "pair" (mr later layers)
  at::Tensor weight0;    // [C_out, C_in, k, k]: W (single, split) or W0 (pair)
  at::Tensor weight1;    // [C_out, C_in, k, k]: W1 (pair only)
  at::Tensor bias;       // [C_out]
};

struct DenseModel {
  std::string family;            // cnn | rot | mr
  std::string variant = "exact"; // mr pair formula: exact (SPEC §5) or paper
  int kernel = 3;
  int dimension = 2;             // 3: conv3d kernels [C_out, C_in, k, k, k], entry [o][i][d][r][c] at dz = k/2 - d
  int actions = 2;               // per cube: the swarm's (pivot2d 2; rot and mr only 2)
  bool runs = false;             // inputs: the run images follow the mask (and the moved flags): ModelConfig::runs
  std::vector<DenseLayer> layers;
  at::Tensor policy_weight;  // [K, C]: one row per action (pivot2d: ccw, cw) for cnn/rot, rows (R0, R1) for mr
  at::Tensor policy_bias;    // [K] for cnn/rot, [1] for mr
  at::Tensor value_weight;   // [C]
  at::Tensor value_bias;     // [1]
};

/// The dense form with the mr blocks stacked as channels [x; y], as dense_run computes it: per layer
/// one conv2d kernel [C_out, C_in, k, k] and bias; heads as one [2, C] matrix and bias [2] (mr:
/// ½[[R0, R1]; [R1, R0]] and [a, a]) and a value row [C] (mr: ½[v, v]) with its bias [1].
struct StackedModel {
  std::vector<std::pair<at::Tensor, at::Tensor>> layers;
  at::Tensor head_weight, head_bias, value_weight, value_bias;
};
StackedModel stacked_model(const DenseModel& model);

/// The network's dense form, each kernel derived from its tied coefficients by differentiable indexing
/// (StencilConvImpl::kernels), so gradients reach the net's parameters.
DenseModel dense_model(const PolicyNetImpl& net);
/// One layer's dense form (as dense_model).
DenseLayer dense_layer(const StencilConvImpl& layer);

/// Image size: 0 = per batch, the largest bounding box of its ensembles (each placed at the top left);
/// S > 0 = a fixed S×S grid (the paper's fixed observation, e.g. S = 2N+1), ensembles centred.
struct DenseGrid {
  int fixed_size = 0;
};

/// The extractor alone on images of the ensembles (layers as dense_run below), read at the cube pixels:
/// [num_cubes, C] in batch order, the mr blocks as channels [x, y] ([num_cubes, 2C]). `dimension` 3 runs
/// conv3d on voxel grids [B, 1, D, H, W] (depth 0 = largest z).
torch::Tensor dense_features(const std::vector<DenseLayer>& layers, const std::string& variant, int dimension,
                             const std::vector<const graph::Ensemble*>& ensembles, DenseGrid grid = {},
                             const CubeMemory& memory = {}, bool runs = false);

/// Runs `model` on images of the ensembles: input = occupancy image m ([B, 1, H, W], row 0 = largest y;
/// for a network with memory [m, moved] ([B, 2, H, W]), moved = the cubes' flags at their pixels, 0 elsewhere;
/// with model.runs d more images: at each cube pixel its straight runs counted along the image's rows
/// and columns, longest first, over N, 0 elsewhere),
///   layer: h' = m ⊙ ReLU(conv2d(h, K, bias, padding k/2)) with, for the mr kinds, blocks stacked as
///   channels [x; y]:  split K = [W; M(W)],  pair K = ½[[W0, W1]; [M(W1), M(W0)]] (paper: [[W0, W1]; [W1, W0]]),
///   M = flip of the kernel columns (dx -> -dx), bias [b; b];
/// heads as 1×1 convolutions read at the cube pixels (logits) and summed over the image / N (value).
/// Returns logits [num_cubes, K] in batch order and value [B]. Autograd-capable. On the cubic lattice the
/// same with conv3d on [B, 1, D, H, W].
/// Throws std::invalid_argument when an ensemble does not fit a fixed grid.
PolicyOutput dense_run(const DenseModel& model, const std::vector<const graph::Ensemble*>& ensembles,
                       DenseGrid grid = {}, const CubeMemory& memory = {});

/// dense_run(dense_model(net), ...): the reference the graph path is tested against.
PolicyOutput dense_forward(PolicyNetImpl& net, const std::vector<const graph::Ensemble*>& ensembles,
                           DenseGrid grid = {}, const CubeMemory& memory = {});

}  // namespace cubeswarm::gnn
