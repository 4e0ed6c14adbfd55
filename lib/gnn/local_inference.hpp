#pragma once
// Inference that follows single moves, for greedy control of large ensembles (issue 11). The network's
// dense form (SPEC §5, export_dense) is evaluated per cube in float, keeping every layer's activations.
// After a move of one cube from cell a to cell b only cubes near a or b can change: layer l's output at
// cube i reads the occupancy and layer l−1's outputs within Chebyshev distance r_l = k_l/2 of i, so by
// induction only cubes within R_l = r_1 + … + r_l of a or b change at layer l (the moved cube is at b).
// moved() recomputes exactly those, and the logits of the last set; the value's mean is kept as a sum
// updated by differences. Cost per move O(R² · channels²), independent of N; reset() is O(N).
// A network that reads runs (ModelConfig::runs) also sees the move change the inputs of every cube in the
// lines through a and b: those lines' cubes are then centres too, O(L·R²) for lines of L cubes.
#include <cstdint>
#include <vector>

#include "graph/ensemble.hpp"

namespace cubeswarm::gnn {

class PolicyNetImpl;

class LocalInference {
 public:
  /// Copies the network's weights in its dense form (any family and variant).
  explicit LocalInference(const PolicyNetImpl& net);

  /// Every cube's activations and logits from scratch. `memory`: the cubes' N flags for a network with
  /// memory (ModelConfig::memory; required then, read until the next call), else ignored.
  void reset(const graph::Ensemble& ensemble, const std::uint8_t* memory = nullptr);
  /// `cube` has moved from `from`; `ensemble` already holds it at its new cell (and `memory` its flag:
  /// only the moved cube's can have changed, and its surroundings are recomputed anyway).
  void moved(const graph::Ensemble& ensemble, graph::Cell from, int cube, const std::uint8_t* memory = nullptr);

  /// Logits per cube (pivot2d: ccw, cw): K·N floats, cube i's at K·i … K·i + K − 1.
  const std::vector<float>& logits() const { return logits_; }
  double value() const;
  /// Cube-layer evaluations of the last reset() or moved() (its cost).
  long long evaluations() const { return evaluations_; }

 private:
  struct Layer {
    int kernel = 1, inputs = 0, outputs = 0;
    std::vector<float> weight;  // [k·k · inputs][outputs]: row (r·k + c)·inputs + i, offset (dx, dy) = (c − k/2, k/2 − r)
    std::vector<float> bias;    // [outputs]
  };
  // Layer `l` at the cubes `cubes`: their stencils' inputs gathered into rows, times the weight (one
  // matrix product), plus bias, ReLU, written into the layer's activations.
  void evaluate(const graph::Ensemble& ensemble, std::size_t l, const std::vector<int>& cubes);
  void evaluate_heads(int cube);
  void use_memory(const std::uint8_t* memory);  // checks that a network with memory gets it
  // Cube i's h⁰ (presence, memory, runs over N) from memory_ and run_lengths_.
  void set_inputs(int n, int cube);
  // Recounts the line along `axis` through the cube at `cell` (none there: nothing) and adds its cubes
  // to changed_inputs_.
  void recount_line(const graph::Ensemble& ensemble, graph::Cell cell, int axis);
  // The cubes within Chebyshev distance `reach` of any of `centres`, each once.
  const std::vector<int>& cubes_near(const graph::Ensemble& ensemble, const std::vector<graph::Cell>& centres, int reach);

  std::vector<Layer> layers_;
  std::vector<float> head_weight_, head_bias_, value_weight_;  // [K][C], [K], [C] (K actions per cube)
  float value_bias_ = 0;
  std::vector<std::vector<float>> activations_;  // per layer [N][outputs]
  std::vector<float> inputs_;                    // h⁰: [N][first layer's inputs]
  bool reads_memory_ = false, reads_runs_ = false;
  const std::uint8_t* memory_ = nullptr;
  std::vector<std::int32_t> run_lengths_;        // [N][2]: along x, along y (graph::straight_runs)
  std::vector<int> changed_inputs_;
  std::vector<graph::Cell> centres_;
  std::vector<double> feature_sum_;              // Σ_i of the last layer's activations
  std::vector<float> logits_;
  std::vector<int> near_, stamp_, all_;
  std::vector<float> gathered_;  // [cubes][k·k · inputs] of the layer being evaluated
  int stamp_counter_ = 0;
  long long evaluations_ = 0;
};

}  // namespace cubeswarm::gnn
