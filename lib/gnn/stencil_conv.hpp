#pragma once
// The edge-typed message-passing layer that computes a (tied) k×k convolution on the ensemble graph.
#include <cstdint>
#include <vector>

#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>

#include "gnn/gather_sum.hpp"
#include "gnn/graph_batch.hpp"
#include "gnn/offset_orbits.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::gnn {

/// How offsets share weights (SPEC §5).
enum class Tying {
  kNone,            // cnn: one matrix per offset
  kRotation,        // rot: one matrix per 90°-rotation orbit
  kMirrorSplit,     // mr first layer: x = W ⋆ in + b, y = M(W) ⋆ in + b
  kMirrorPair,      // mr later layers: x' = ½(W0 ⋆ x + W1 ⋆ y) + b, y' = ½(M(W1) ⋆ x + M(W0) ⋆ y) + b
  kMirrorPairPaper  // the paper's literal form: y' = ½(W1 ⋆ x + W0 ⋆ y) + b
};

struct LayerSpec {
  Tying tying = Tying::kNone;
  int kernel = 3;
  std::int64_t in_channels = 1, out_channels = 1;  // per block for the mr tyings
  const graph::Lattice* lattice = &graph::Lattice::square();  // k×k (square) or k×k×k (cubic) offsets

  int input_blocks() const;   // 2 for the mr pair tyings (x, y), else 1
  int output_blocks() const;  // 2 for all mr tyings, else 1
  /// The weight groups: singleton offsets for kNone, rotation orbits otherwise.
  OffsetOrbits groups() const;
};

/// The gather table of a layer of this spec on `batch` (batch.kernel must be >= spec.kernel, and the
/// lattices agree). Rows and slots as in StencilConvImpl; layers of equal (tying, kernel) share one table.
GatherTable make_gather_table(const LayerSpec& spec, const GraphBatch& batch);

/// A k×k layer as message passing over stencil offsets o = (dx, dy), |dx|, |dy| <= k/2, o = (0,0) included
/// (on the cubic lattice a k×k×k layer, o = (dx, dy, dz); the formulas are the same with 3D offsets, the
/// rotation orbits of the cube's 24 rotations and the mirror (-dx, dy, dz)):
///
///   h'_i = b + Σ_o W_{τ(o)} h_{j(i,o)}        j(i, o) = the cube at p_i + o (terms without a cube vanish)
///
/// with h: [N, C_in], h': [N, C_out], W_t: [C_in, C_out], b: [C_out], τ(o) = o (kNone) or the rotation
/// orbit of o (the others). Computed as gather then ONE matrix product:
///
///   A[i, (t, c)] = Σ_{o : τ(o) = t} h[j(i,o), c]          A: [N, T*C_in]   (gather_sum)
///   h' = b + A @ weight                                  weight: [T*C_in, C_out], rows (t, c)
///
/// The mr tyings carry two blocks x, y stacked as rows ([x; y]: [2N, C]; y of cube i is row N + i), and
/// weight = [W0; W1] interleaved per orbit, rows (t, s, c) with s = 0 for W0 (or W of the split layer):
///
///   split: [x'; y'] = b + [A(in); A_M(in)] @ W                    A_M gathers mirrored offsets (-dx, dy)
///   pair:  [x'; y'] = b + ½ [A(x) A(y); A_M(y) A_M(x)] @ [W0; W1] (paper: A instead of A_M in the y rows)
///
/// since M(W)_{τ(o)} = W_{τ(mirror(o))}. Only these tied coefficients are parameters.
class StencilConvImpl : public torch::nn::Module {
 public:
  explicit StencilConvImpl(const LayerSpec& spec);

  /// h: [input_blocks*N, C_in] -> [output_blocks*N, C_out] (no activation). `table` from
  /// make_gather_table(spec, batch); unused by 1×1 single-block layers (a plain matrix product).
  torch::Tensor forward(const torch::Tensor& h, const GatherTable& table) const;

  /// The layer's full conv2d kernels derived (differentiably) from the tied coefficients: one
  /// [C_out, C_in, k, k] tensor per input block (W, or W0 and W1), entry [o][i][r][c] weighting the
  /// input at (dx, dy) = (c - k/2, k/2 - r); on the cubic lattice conv3d kernels [C_out, C_in, k, k, k],
  /// entry [o][i][d][r][c] at (dx, dy, dz) = (c - k/2, k/2 - r, k/2 - d).
  std::vector<torch::Tensor> kernels() const;

  const LayerSpec& spec() const { return spec_; }
  /// Whether forward skips the gather (1×1 layer with one block in and out).
  bool plain_matmul() const;

  torch::Tensor weight;  // [T * input_blocks * C_in, C_out]
  torch::Tensor bias;    // [C_out]

 private:
  LayerSpec spec_;
  std::vector<std::int64_t> orbit_of_offset_;
};
TORCH_MODULE(StencilConv);

}  // namespace cubeswarm::gnn
