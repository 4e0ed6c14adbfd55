#pragma once
// Test-only ensembles: random connected sets (grown cube by cube) and a few fixed shapes.
#include <random>
#include <unordered_set>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::testing {

/// A random face-connected set of n cells grown from the origin; `holes_bias` > 0 favours sparse,
/// branchy shapes (more cut vertices, rings and corner contacts).
inline std::vector<graph::Cell> random_connected_cells(int n, std::mt19937_64& rng) {
  std::vector<graph::Cell> cells{{0, 0}};
  std::unordered_set<graph::Cell, graph::CellHash> used{{0, 0}};
  while (int(cells.size()) < n) {
    const graph::Cell base = cells[rng() % cells.size()];
    const graph::Cell next = base + graph::kFaceOffsets[rng() % 4];
    if (used.insert(next).second) cells.push_back(next);
  }
  return cells;
}

inline std::vector<graph::Cell> line_cells(int n) {
  std::vector<graph::Cell> cells;
  for (int i = 0; i < n; ++i) cells.push_back({i, 0});
  return cells;
}

}  // namespace cubeswarm::testing
