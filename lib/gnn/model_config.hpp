#pragma once
// Architecture of a policy network (SPEC §5): family, kernel, channel layout, mr variant.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graph/lattice.hpp"

namespace cubeswarm::gnn {

/// What a cube reads as its input h⁰, in this order: its presence (always), its memory, its runs.
struct CubeInputs {
  bool moved = false;  // memory "moved"
  bool runs = false;
  /// Columns of h⁰ on a lattice of `dimension` (one run per axis).
  std::int64_t channels(int dimension) const { return 1 + (moved ? 1 : 0) + (runs ? dimension : 0); }
};

/// `channels = [c0, c1, ..., cL, c_out]`: L k×k layers c0 -> c1 -> ... -> cL, then one 1×1 layer
/// cL -> c_out (32 in the paper). c0 is the number of inputs per cube: 1 (the cube is there) and, with
/// `memory` "moved", 2 (the second: 1 once the cube has moved in this episode, else 0); `runs` adds one
/// per axis (the straight runs through the cube, longest first, as fractions of N). For `mr` every ci counts the channels of each of the two blocks
/// x and y (SPEC §5's parameter table). `variant` is "exact" (SPEC §5) or, for mr only, "paper"
/// (the paper's literal y' = ½(W1 ⋆ x + W0 ⋆ y) + b, not mirror-equivariant for k×k pair layers).
struct ModelConfig {
  /// Limits on what a config may ask for, so that a config file cannot make a loader allocate without
  /// bound: a cube's controller holds at most 64 layers reading 15×15 offsets and 2^16 channels
  /// (swarm/controller_weights.hpp), and 2^28 dense kernel weights (1 GiB of floats) is far beyond any
  /// network of the study (the paper's largest, mr 5×5 [1, 64, 512, 32], has 0.8 M).
  static constexpr int kMaxKernel = 15;
  static constexpr int kMaxLayers = 64;  // k×k layers and the 1×1 layer
  static constexpr std::int64_t kMaxChannels = 1 << 16;
  static constexpr std::int64_t kMaxDenseWeights = std::int64_t(1) << 28;

  static constexpr int kMaxActions = 64;  // actions per cube

  std::string family;  // "cnn" | "rot" | "mr"
  int kernel = 3;
  std::vector<std::int64_t> channels;
  std::string variant = "exact";
  /// The swarm model the network acts for (env/swarm_model.hpp; not interpreted here) and its number of
  /// actions per cube, the width of the action head. rot and mr tie the head to pivot2d's two actions,
  /// which rotations keep and mirrors swap; other swarms' actions move with the lattice, so they take cnn.
  std::string swarm = "pivot2d";
  int actions = 2;
  /// The lattice's dimension: 2 (k×k layers on the square lattice) or 3 (k×k×k layers on the cubic one).
  int dimension = 2;
  /// What a cube remembers of its episode, read as inputs beside its presence: "none" (SPEC §5's
  /// stateless network) or "moved" (whether the cube has moved since the episode began). A stateless
  /// policy gives the tip of the line it builds and the tip of an arm it should dismantle the same
  /// logits once both look alike within its radius; the cube that just arrived has moved, the arm's
  /// original tip has not (docs/SCALING.md). Each cube knows this of itself, so the policy stays local.
  std::string memory = "none";
  /// Whether each cube also reads the straight runs through it (graph/straight_runs.hpp): along every
  /// axis the number of cubes in the unbroken line through it, sorted longest first (so that rotations
  /// and mirrors keep them) and divided by N (so that they mean the same at every size). Unlike the
  /// k×k view they reach as far as the lines do: the tip of the line being built and the tip of a short
  /// arm differ in them at any N. A swarm counts them by messages along its lines (docs/swarm.md).
  bool runs = false;

  /// Inputs per cube, in this order: presence (1), the memory (1 with "moved"), the runs (one per axis
  /// with `runs`); channels[0] must say the same.
  CubeInputs inputs() const { return {memory == "moved", runs}; }
  std::int64_t input_channels() const { return inputs().channels(dimension); }
  bool reads_memory() const { return memory != "none"; }

  int num_kxk_layers() const { return int(channels.size()) - 2; }
  /// L * (k / 2) with integer division (the 1×1 layer adds nothing).
  int receptive_radius() const { return num_kxk_layers() * (kernel / 2); }
  const graph::Lattice& lattice() const { return dimension == 3 ? graph::Lattice::cubic() : graph::Lattice::square(); }
  /// Throws std::invalid_argument saying what is wrong (e.g. why mr refuses k = 3).
  void validate() const;

  /// {"family", "kernel", "channels", "variant"}, plus "swarm" and "actions" unless pivot2d,
  /// "dimension" unless 2, "memory" unless none and "runs" if set (so that earlier files stay as they were).
  nlohmann::json to_json() const;
  /// Parses and validates; throws std::invalid_argument naming the bad field.
  static ModelConfig from_json(const nlohmann::json& j);
};

}  // namespace cubeswarm::gnn
