#pragma once
// Minimum-cost perfect matching of an n×n integer cost matrix (the assignment problem), by the
// Hungarian method with potentials (Kuhn–Munkres in the O(n³) shortest-augmenting-path form).
#include <cstdint>
#include <vector>

namespace cubeswarm::env {

/// Solves min Σ_i cost[i·n + σ(i)] over permutations σ of [0, n). Buffers are kept between calls.
class AssignmentSolver {
 public:
  /// `cost` is row-major n×n. Returns the minimum total; `row_to_column()` then holds σ. O(n³).
  std::int64_t solve(const std::vector<std::int32_t>& cost, int n);
  const std::vector<int>& row_to_column() const { return row_to_column_; }

 private:
  std::vector<std::int64_t> row_potential_, column_potential_, min_slack_;
  std::vector<int> column_owner_, way_, row_to_column_;
  std::vector<char> used_;
};

}  // namespace cubeswarm::env
