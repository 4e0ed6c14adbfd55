#pragma once
// The straight lines of cubes through each cube: along each lattice axis, how many cubes the unbroken
// row (column, pillar) through it holds. Not bounded by any radius: a cube at the tip of a long line
// and one at the tip of a short arm differ here however far the lines reach (docs/SCALING.md).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph/lattice.hpp"

namespace cubeswarm::graph {

/// runs[i·D + a] (D = lattice.dimension(), axis a = x, y, z) = the number of cubes in the longest
/// segment of cubes along axis a that contains node i: i, the cubes at i + e_a, i + 2e_a, … up to the
/// first empty cell, and those at i − e_a, … likewise. `neighbours` is a k-wide stencil index (k ≥ 3,
/// Lattice::stencil_index's layout, `num_nodes` rows): a value outside [0, num_nodes) means no cube, so
/// both graph::Stencil (kNoCube) and gnn::GraphBatch (num_nodes) rows serve. O(N·D). Throws
/// std::invalid_argument for k < 3 (such a stencil has no face neighbours).
template <class Index>
std::vector<std::int32_t> straight_runs(const Index* neighbours, std::int64_t num_nodes, int kernel,
                                        const Lattice& lattice) {
  if (kernel < 3 || kernel % 2 == 0)
    throw std::invalid_argument("straight_runs needs an odd stencil of width >= 3, got " + std::to_string(kernel));
  const int d = lattice.dimension();
  const std::int64_t width = lattice.stencil_width(kernel);
  std::vector<std::int32_t> runs(std::size_t(num_nodes * d), 0);
  auto node_at = [&](std::int64_t i, int column) -> std::int64_t {
    const std::int64_t j = std::int64_t(neighbours[i * width + column]);
    return j >= 0 && j < num_nodes ? j : -1;
  };
  for (int a = 0; a < d; ++a) {
    Cell step{0, 0, 0};
    (a == 0 ? step.x : a == 1 ? step.y : step.z) = 1;
    const int plus = lattice.stencil_index(kernel, step);
    const int minus = lattice.stencil_index(kernel, Cell{-step.x, -step.y, -step.z});
    for (std::int64_t start = 0; start < num_nodes; ++start) {
      if (node_at(start, minus) >= 0) continue;  // not the segment's first cube
      std::int32_t length = 0;
      for (std::int64_t i = start; i >= 0; i = node_at(i, plus)) ++length;
      for (std::int64_t i = start; i >= 0; i = node_at(i, plus)) runs[std::size_t(i * d + a)] = length;
    }
  }
  return runs;
}

/// One cube's runs as a network reads them (gnn ModelConfig::runs): its `dimension` runs sorted longest
/// first, each divided by the swarm's size N, into out[0 .. dimension). Sorted, they are the same for a
/// cube and its image under every rotation and mirror.
inline void run_inputs(const std::int32_t* runs, int dimension, std::int64_t n, double* out) {
  std::int32_t sorted[3] = {0, 0, 0};
  for (int a = 0; a < dimension; ++a) {  // insertion, longest first
    int b = a;
    for (; b > 0 && sorted[b - 1] < runs[a]; --b) sorted[b] = sorted[b - 1];
    sorted[b] = runs[a];
  }
  for (int a = 0; a < dimension; ++a) out[a] = double(sorted[a]) / double(n);
}

}  // namespace cubeswarm::graph
