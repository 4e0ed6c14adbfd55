#include "env/assignment.hpp"

#include <limits>

namespace cubeswarm::env {

std::int64_t AssignmentSolver::solve(const std::vector<std::int32_t>& cost, int n) {
  // 1-based columns, column 0 is the virtual start of each augmenting path (the e-maxx formulation).
  constexpr std::int64_t kInfinity = std::numeric_limits<std::int64_t>::max() / 4;
  row_potential_.assign(n + 1, 0);
  column_potential_.assign(n + 1, 0);
  column_owner_.assign(n + 1, 0);  // row (1-based) matched to each column, 0 = free
  way_.assign(n + 1, 0);
  for (int row = 1; row <= n; ++row) {
    column_owner_[0] = row;
    int column = 0;
    min_slack_.assign(n + 1, kInfinity);
    used_.assign(n + 1, 0);
    do {
      used_[column] = 1;
      const int owner = column_owner_[column];
      std::int64_t delta = kInfinity;
      int next = 0;
      const std::int32_t* cost_row = cost.data() + std::size_t(owner - 1) * n;
      for (int j = 1; j <= n; ++j) {
        if (used_[j]) continue;
        const std::int64_t slack = cost_row[j - 1] - row_potential_[owner] - column_potential_[j];
        if (slack < min_slack_[j]) min_slack_[j] = slack, way_[j] = column;
        if (min_slack_[j] < delta) delta = min_slack_[j], next = j;
      }
      for (int j = 0; j <= n; ++j) {
        if (used_[j]) {
          row_potential_[column_owner_[j]] += delta;
          column_potential_[j] -= delta;
        } else {
          min_slack_[j] -= delta;
        }
      }
      column = next;
    } while (column_owner_[column] != 0);
    do {  // flip the augmenting path
      const int previous = way_[column];
      column_owner_[column] = column_owner_[previous];
      column = previous;
    } while (column != 0);
  }
  row_to_column_.assign(n, 0);
  std::int64_t total = 0;
  for (int j = 1; j <= n; ++j) {
    row_to_column_[column_owner_[j] - 1] = j - 1;
    total += cost[std::size_t(column_owner_[j] - 1) * n + (j - 1)];
  }
  return total;
}

}  // namespace cubeswarm::env
