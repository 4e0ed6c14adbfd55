#include "env/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "env/random.hpp"

namespace cubeswarm::env {
namespace {

std::int64_t brute_force(const std::vector<std::int32_t>& cost, int n) {
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::int64_t best = -1;
  do {
    std::int64_t total = 0;
    for (int i = 0; i < n; ++i) total += cost[std::size_t(i) * n + perm[i]];
    if (best < 0 || total < best) best = total;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(Assignment, EqualsBruteForceOnRandomMatrices) {
  Rng rng(7);
  AssignmentSolver solver;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 7;
    std::vector<std::int32_t> cost(std::size_t(n) * n);
    for (auto& c : cost) c = std::int32_t(uniform_below(rng, 20));
    const std::int64_t total = solver.solve(cost, n);
    ASSERT_EQ(total, brute_force(cost, n)) << "trial " << trial;
    std::vector<int> columns = solver.row_to_column();  // a permutation whose cost is the total
    std::int64_t recount = 0;
    for (int i = 0; i < n; ++i) recount += cost[std::size_t(i) * n + columns[i]];
    EXPECT_EQ(recount, total);
    std::sort(columns.begin(), columns.end());
    for (int i = 0; i < n; ++i) EXPECT_EQ(columns[i], i);
  }
}

}  // namespace
}  // namespace cubeswarm::env
