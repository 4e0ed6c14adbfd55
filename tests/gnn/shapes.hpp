#pragma once
// Ensembles for the gnn tests: random growth plus the shapes that stress stencils (lines, rings with
// holes, staircases whose cubes touch at corners).
#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include "graph/ensemble.hpp"
#include "support/random_cells.hpp"

namespace cubeswarm::testing {

/// The outline of a w×h rectangle (a ring with a hole when w, h >= 3).
inline std::vector<graph::Cell> ring_cells(int w, int h) {
  std::vector<graph::Cell> cells;
  for (int x = 0; x < w; ++x)
    for (int y = 0; y < h; ++y)
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1) cells.push_back({x, y});
  return cells;
}

/// A diagonal staircase of n cubes: (i, i) and (i + 1, i) alternating, face-connected, with corner contacts.
inline std::vector<graph::Cell> staircase_cells(int n) {
  std::vector<graph::Cell> cells;
  for (int i = 0; int(cells.size()) < n; ++i) {
    cells.push_back({i, i});
    if (int(cells.size()) < n) cells.push_back({i + 1, i});
  }
  return cells;
}

/// `count` ensembles: lines, rings, staircases and random growth, N in [1, max_n], shuffled cube order.
inline std::vector<std::unique_ptr<graph::Ensemble>> test_ensembles(int count, int max_n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::unique_ptr<graph::Ensemble>> out;
  for (int i = 0; i < count; ++i) {
    const int n = 1 + int(rng() % max_n);
    std::vector<graph::Cell> cells;
    switch (i % 6) {
      case 0: cells = line_cells(n); break;
      case 1: cells = ring_cells(3 + int(rng() % 6), 3 + int(rng() % 6)); break;
      case 2: cells = staircase_cells(n); break;
      default: cells = random_connected_cells(n, rng); break;
    }
    std::shuffle(cells.begin(), cells.end(), rng);
    out.push_back(std::make_unique<graph::Ensemble>(cells));
  }
  return out;
}

inline std::vector<const graph::Ensemble*> pointers(const std::vector<std::unique_ptr<graph::Ensemble>>& v) {
  std::vector<const graph::Ensemble*> p;
  for (const auto& e : v) p.push_back(e.get());
  return p;
}

}  // namespace cubeswarm::testing
