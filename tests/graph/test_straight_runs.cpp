#include "graph/straight_runs.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "graph/ensemble.hpp"
#include "graph/stencil.hpp"
#include "support/random_cells.hpp"

namespace cubeswarm::graph {
namespace {

// The run through `cell` along `step`, counted cell by cell on the ensemble.
int counted_run(const Ensemble& e, Cell cell, Cell step) {
  int n = 1;
  for (Cell c = cell + step; e.cube_at(c) != kNoCube; c = c + step) ++n;
  for (Cell c = cell - step; e.cube_at(c) != kNoCube; c = c - step) ++n;
  return n;
}

TEST(StraightRuns, ALineACrossAndAnLShape) {
  // ###.
  // .#..
  // .##
  const Ensemble e({{0, 2}, {1, 2}, {2, 2}, {1, 1}, {1, 0}, {2, 0}});
  const Stencil s = build_stencil(e, 3);
  const std::vector<std::int32_t> runs = straight_runs(s.index.data(), s.num_nodes, 3, Lattice::square());
  const std::vector<std::int32_t> expected{3, 1, 3, 3, 3, 1, 1, 3, 2, 3, 2, 1};  // (x, y) per cube
  EXPECT_EQ(runs, expected);
}

TEST(StraightRuns, EqualCountingCellByCellInBothLatticesAndBatches) {
  std::mt19937_64 rng(11);
  for (const Lattice* lattice : {&Lattice::square(), &Lattice::cubic()})
    for (int k : {3, 5}) {
      std::vector<Cell> a = testing::random_connected_cells(60, rng), b = testing::random_connected_cells(35, rng);
      if (lattice->dimension() == 3)  // spread the second ensemble over three layers
        for (std::size_t i = 0; i < b.size(); ++i) b[i].z = int(i % 3) - 1;
      const Ensemble ea(a), eb(b);
      Stencil batch = build_stencil(ea, k, *lattice);
      append_stencil(eb, k, ea.size(), batch, *lattice);
      const std::vector<std::int32_t> runs = straight_runs(batch.index.data(), batch.num_nodes, k, *lattice);
      const int d = lattice->dimension();
      ASSERT_EQ(runs.size(), std::size_t(batch.num_nodes * d));
      for (int node = 0; node < batch.num_nodes; ++node) {
        const Ensemble& e = node < ea.size() ? ea : eb;
        const Cell cell = e.position(node < ea.size() ? node : node - ea.size());
        for (int axis = 0; axis < d; ++axis) {
          const Cell step = axis == 0 ? Cell{1, 0, 0} : axis == 1 ? Cell{0, 1, 0} : Cell{0, 0, 1};
          EXPECT_EQ(runs[std::size_t(node * d + axis)], counted_run(e, cell, step))
              << lattice->name() << " k " << k << " node " << node << " axis " << axis;
        }
      }
    }
}

TEST(StraightRuns, NeedAStencilWithFaceNeighbours) {
  const Ensemble e(testing::line_cells(4));
  const Stencil s = build_stencil(e, 1);
  EXPECT_THROW(straight_runs(s.index.data(), s.num_nodes, 1, Lattice::square()), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::graph
