// The lattice descriptions (graph/lattice.hpp) and the ensemble, stencil and connectivity code on the
// cubic lattice.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include "graph/connectivity.hpp"
#include "graph/ensemble.hpp"
#include "graph/lattice.hpp"
#include "graph/stencil.hpp"

namespace cubeswarm::graph {
namespace {

TEST(Lattice, SquareIsApplySymmetry) {
  const Lattice& square = Lattice::square();
  ASSERT_EQ(square.num_symmetries(), kNumSymmetries);
  EXPECT_EQ(square.num_rotations(), 4);
  for (int s = 0; s < kNumSymmetries; ++s)
    for (Cell c : {Cell{1, 0}, Cell{0, 1}, Cell{2, -3}}) EXPECT_EQ(square.apply(s, c), apply_symmetry(s, c)) << s;
  EXPECT_EQ(square.num_faces(), 4);
}

TEST(Lattice, CubeGroupHas24RotationsThenTheirMirrorImages) {
  const Lattice& cube = Lattice::cubic();
  ASSERT_EQ(cube.num_symmetries(), 48);
  EXPECT_EQ(cube.num_faces(), 6);
  std::set<std::array<std::array<int, 3>, 3>> distinct;
  for (int s = 0; s < 48; ++s) {
    distinct.insert(cube.symmetry(s).m);
    EXPECT_EQ(cube.symmetry(s).determinant(), s < 24 ? 1 : -1) << s;
    EXPECT_EQ(cube.compose(cube.inverse(s), s), 0);
    if (s >= 24) {  // rotation after x -> -x
      EXPECT_EQ(cube.apply(s, {1, 2, 3}), cube.apply(s - 24, {-1, 2, 3}));
    }
  }
  EXPECT_EQ(distinct.size(), 48u);
  EXPECT_EQ(cube.apply(0, {1, 2, 3}), (Cell{1, 2, 3}));
  for (int s = 0; s < 48; ++s)
    for (int t = 0; t < 48; ++t)
      EXPECT_EQ(cube.apply(cube.compose(t, s), {1, 2, 3}), cube.apply(t, cube.apply(s, {1, 2, 3})));
}

TEST(Lattice, CubicStencilLayout) {
  const Lattice& cube = Lattice::cubic();
  EXPECT_EQ(cube.stencil_width(3), 27);
  EXPECT_EQ(cube.stencil_offset(3, 13), (Cell{0, 0, 0}));
  EXPECT_EQ(cube.stencil_offset(3, 0), (Cell{-1, 1, 1}));   // depth 0 = largest z, row 0 = largest y
  EXPECT_EQ(cube.stencil_offset(3, 26), (Cell{1, -1, -1}));
  for (int k : {1, 3, 5})
    for (int o = 0; o < cube.stencil_width(k); ++o) EXPECT_EQ(cube.stencil_index(k, cube.stencil_offset(k, o)), o);
  // The square lattice's numbering is the 2D one of SPEC §5.
  EXPECT_EQ(Lattice::square().stencil_offset(3, 0), (Cell{-1, 1}));
  EXPECT_EQ(Lattice::square().stencil_width(5), 25);
}

TEST(Ensemble, ThreeDimensionalNeighboursMovesAndStencil) {
  Ensemble e({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}});
  EXPECT_TRUE(e.spans_depth());
  EXPECT_EQ(e.neighbour(0, kUp), 1);
  EXPECT_EQ(e.neighbour(1, kDown), 0);
  EXPECT_EQ(e.neighbour(1, kEast), 2);
  EXPECT_EQ(e.degree(1), 2);
  e.move(0, {1, 0, 0});
  EXPECT_EQ(e.neighbour(0, kUp), 2);
  EXPECT_EQ(e.neighbour(1, kDown), kNoCube);
  e.move(2, {1, 0, 9});  // far outside the window: regrown
  EXPECT_EQ(e.cube_at({1, 0, 9}), 2);
  EXPECT_EQ(e.cube_at({1, 0, 1}), kNoCube);
  // A flat ensemble has a one-layer window until a cube leaves the plane.
  Ensemble flat({{0, 0}, {1, 0}});
  EXPECT_FALSE(flat.spans_depth());
  flat.move(1, {0, 0, 1});
  EXPECT_TRUE(flat.spans_depth());
  EXPECT_EQ(flat.neighbour(0, kUp), 1);
  const Stencil s = build_stencil(Ensemble({{0, 0, 0}, {0, 0, 1}}), 3, Lattice::cubic());
  EXPECT_EQ(s.width(), 27);
  EXPECT_EQ(s.at(0, Lattice::cubic().stencil_index(3, {0, 0, 1})), 1);
  EXPECT_EQ(s.at(1, Lattice::cubic().stencil_index(3, {0, 0, -1})), 0);
  EXPECT_EQ(s.at(0, 13), 0);
  EXPECT_EQ(validate_cells({{0, 0, 0}, {1, 1, 0}}), validate_cells({{0, 0}, {1, 1}}));
  EXPECT_FALSE(validate_cells({{0, 0, 0}, {0, 0, 2}}).empty());
  EXPECT_TRUE(validate_cells({{0, 0, 0}, {0, 0, 1}}).empty());
}

TEST(Connectivity, CutVerticesAndLocalCheckIn3d) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    // A random connected cloud in a 4×4×4 box.
    std::vector<Cell> cells = {{0, 0, 0}};
    std::set<Cell> in(cells.begin(), cells.end());
    while (cells.size() < 14) {
      const Cell c = cells[rng() % cells.size()] + kFaceOffsets[rng() % 6];
      if (std::abs(c.x) > 2 || std::abs(c.y) > 2 || std::abs(c.z) > 2 || in.count(c)) continue;
      cells.push_back(c);
      in.insert(c);
    }
    const Ensemble e(cells);
    const std::vector<std::uint8_t> cut = cut_vertices(e);
    for (int i = 0; i < e.size(); ++i) {
      std::vector<Cell> rest;
      for (int j = 0; j < e.size(); ++j)
        if (j != i) rest.push_back(cells[j]);
      const bool connected = validate_cells(rest, true).empty();
      ASSERT_EQ(cut[i] == 0, connected);
      ASSERT_EQ(removable(e, i), connected);
      ASSERT_EQ(locally_removable(e, i, 6), connected);  // the window holds the whole cloud
      if (locally_removable(e, i, 1)) {
        ASSERT_TRUE(connected);
      }
    }
  }
}

}  // namespace
}  // namespace cubeswarm::graph
