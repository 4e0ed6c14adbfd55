#include "graph/stencil.hpp"

#include <gtest/gtest.h>

#include "support/random_cells.hpp"

namespace cubeswarm::graph {
namespace {

TEST(Stencil, OffsetLayoutMatchesConvKernel) {
  // Row 0 is the top (dy = +k/2), column 0 the left (dx = -k/2).
  EXPECT_EQ(stencil_offset(3, 0), (Cell{-1, 1}));
  EXPECT_EQ(stencil_offset(3, 4), (Cell{0, 0}));
  EXPECT_EQ(stencil_offset(3, 5), (Cell{1, 0}));
  EXPECT_EQ(stencil_offset(5, 24), (Cell{2, -2}));
  for (int k : {1, 3, 5, 7})
    for (int o = 0; o < k * k; ++o) EXPECT_EQ(stencil_index(k, stencil_offset(k, o)), o);
}

TEST(Stencil, MatchesBruteForceAndBatchesShiftIndices) {
  std::mt19937_64 rng(5);
  for (int k : {1, 3, 5, 7}) {
    const auto a = testing::random_connected_cells(40, rng), b = testing::random_connected_cells(25, rng);
    const Ensemble ea(a), eb(b);
    Stencil batch = build_stencil(ea, k);
    append_stencil(eb, k, ea.size(), batch);
    ASSERT_EQ(batch.num_nodes, 65);
    ASSERT_EQ(int(batch.index.size()), 65 * k * k);
    for (int node = 0; node < 65; ++node) {
      const auto& cells = node < 40 ? a : b;
      const int local = node < 40 ? node : node - 40, shift = node < 40 ? 0 : 40;
      for (int o = 0; o < k * k; ++o) {
        int expected = kNoCube;
        for (int j = 0; j < int(cells.size()); ++j)
          if (cells[j] == cells[local] + stencil_offset(k, o)) expected = j + shift;
        ASSERT_EQ(batch.at(node, o), expected);
      }
    }
  }
  EXPECT_THROW(build_stencil(Ensemble({{0, 0}}), 4), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::graph
