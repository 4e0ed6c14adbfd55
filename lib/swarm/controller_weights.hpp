#pragma once
// The weights a cube carries: the policy network of SPEC §5 in its dense per-offset form, as the
// cubeswarm-dense-v1 export holds it, with no LibTorch. Mirrored kernels of the mr family are not
// stored: a mirror only changes which neighbour an offset reads, so the same matrix serves both blocks.
//
// A layer of kind `single` (cnn, rot), `split` (mr first layer) or `pair` (mr later layers) maps the
// cube's stencil inputs to its outputs with ONE matrix A [outputs × blocks·k²·inputs]:
//   single: h'   = ReLU(b + A g(h)),                 g(h)[o, c]      = h_{j(o)}[c]
//   split : x'   = ReLU(b + A g(in)),  y' = ReLU(b + A g_M(in))
//   pair  : x'   = ReLU(b + A [g(x); g(y)]),          A = ½ [W0 | W1]
//           y'   = ReLU(b + A [g_M(y); g_M(x)])       (exact: y' = ½(M(W1) ⋆ x + M(W0) ⋆ y) + b)
//           y'   = ReLU(b + A [g(y); g(x)])           (the paper's variant: y' = ½(W1 ⋆ x + W0 ⋆ y) + b)
// where o runs over the k×k offsets in the export's order (row r from the top, column c from the left:
// (dx, dy) = (c − k/2, k/2 − r)), j(o) is the cube at offset o (no cube: zeros), g_M reads the mirrored
// offset (−dx, dy), and the g blocks are stacked offset-major: g[o·inputs + c].
// Heads: cnn/rot (ccw, cw) = P h + p (P [2 × C]); mr ccw = ½(R0·x + R1·y) + p, cw = ½(R1·x + R0·y) + p.
// The value head is not carried: a deployed cube only acts.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cubeswarm::swarm {

struct ControllerLayer {
  enum class Kind : std::uint8_t { kSingle = 0, kSplit = 1, kPair = 2 };
  Kind kind = Kind::kSingle;
  int kernel = 1, inputs = 1, outputs = 1;  ///< inputs/outputs per block
  Eigen::MatrixXf matrix;                   ///< A [outputs × (pair ? 2 : 1)·k²·inputs]
  Eigen::VectorXf bias;                     ///< [outputs]
  int radius() const { return kernel / 2; }
};

/// The kind layer `layer` of a `family` network has: cnn/rot single layers; mr a split layer, then pairs.
ControllerLayer::Kind expected_layer_kind(const std::string& family, std::size_t layer);

struct ControllerWeights {
  std::string family;          ///< cnn, rot or mr
  bool paper_variant = false;  ///< mr: the paper's pair formula (no mirror in the y block)
  std::vector<ControllerLayer> layers;
  Eigen::MatrixXf head;        ///< cnn/rot: P [2 × C]; mr: [R0; R1] [2 × C]
  Eigen::Vector2f head_bias;   ///< cnn/rot: (p_ccw, p_cw); mr: (p, p)

  bool blocks() const { return family == "mr"; }  ///< two channel blocks x, y
  /// The first layer's inputs per cube say what else it reads beside presence: 1 nothing, 2 memory
  /// (gnn ModelConfig memory "moved": whether the cube has moved in this episode), 3 runs (ModelConfig
  /// runs: the straight lines through the cube, longest first, over N), 4 memory and runs.
  bool memory() const { return !layers.empty() && (layers.front().inputs == 2 || layers.front().inputs == 4); }
  bool runs() const { return !layers.empty() && layers.front().inputs >= 3; }
  /// Receptive-field radius Σ_l k_l/2 (SPEC §5).
  int receptive_radius() const;
  /// Floats held (matrices, biases, head).
  std::size_t parameter_floats() const;
  /// Checks shapes and kinds; throws std::invalid_argument saying which layer is wrong.
  void validate() const;
};

/// The compact binary form `cubeswarm-controller-v1`: magic, family, variant, layer shapes, float32
/// little-endian data. Throws std::invalid_argument naming what is wrong (magic, truncated, shapes).
void write_controller_weights(std::ostream& out, const ControllerWeights& weights);
ControllerWeights read_controller_weights(std::istream& in, const std::string& where);
void save_controller_weights(const std::string& path, const ControllerWeights& weights);  ///< atomically
ControllerWeights load_controller_weights(const std::string& path);

}  // namespace cubeswarm::swarm
