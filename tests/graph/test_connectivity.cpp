#include "graph/connectivity.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/biconnected_components.hpp>
#include <gtest/gtest.h>

#include "support/random_cells.hpp"

namespace cubeswarm::graph {
namespace {

std::vector<std::uint8_t> boost_articulation_points(const Ensemble& e) {
  using G = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  G g(e.size());
  for (int i = 0; i < e.size(); ++i)
    for (int f : {kEast, kNorth})
      if (e.neighbour(i, f) != kNoCube) boost::add_edge(i, e.neighbour(i, f), g);
  std::vector<G::vertex_descriptor> points;
  boost::articulation_points(g, std::back_inserter(points));
  std::vector<std::uint8_t> result(e.size(), 0);
  for (auto v : points) result[v] = 1;
  return result;
}

// Removal disconnects the rest: brute force by component counting.
bool disconnects(const std::vector<Cell>& cells, int removed) {
  std::vector<Cell> rest;
  for (int i = 0; i < int(cells.size()); ++i)
    if (i != removed) rest.push_back(cells[i]);
  return !rest.empty() && !validate_cells(rest, true).empty();
}

TEST(CutVertices, LineAndRing) {
  auto line = cut_vertices(Ensemble(testing::line_cells(5)));
  EXPECT_EQ(line, (std::vector<std::uint8_t>{0, 1, 1, 1, 0}));
  // 3x3 ring: no cut vertex.
  Ensemble ring({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}});
  for (auto c : cut_vertices(ring)) EXPECT_EQ(c, 0);
  EXPECT_EQ(cut_vertices(Ensemble({{0, 0}})), (std::vector<std::uint8_t>{0}));
}

TEST(CutVertices, MatchesBoostAndBruteForceOnRandomEnsembles) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + int(rng() % 120);
    const auto cells = testing::random_connected_cells(n, rng);
    const Ensemble e(cells);
    const auto ours = cut_vertices(e);
    ASSERT_EQ(ours, boost_articulation_points(e)) << "trial " << trial;
    if (trial % 10 == 0) {
      for (int i = 0; i < n; ++i) ASSERT_EQ(bool(ours[i]), disconnects(cells, i)) << "cube " << i;
    }
  }
}

TEST(Removable, SingleCubeCheckEqualsNotCutVertex) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const Ensemble e(testing::random_connected_cells(1 + int(rng() % 80), rng));
    const auto cut = cut_vertices(e);
    for (int i = 0; i < e.size(); ++i) ASSERT_EQ(removable(e, i), !cut[i]) << "trial " << trial << " cube " << i;
  }
}

TEST(CutVertices, DeepLineDoesNotOverflow) {
  const auto cut = cut_vertices(Ensemble(testing::line_cells(200000)));
  EXPECT_EQ(cut.front(), 0);
  EXPECT_EQ(cut[1000], 1);
}

TEST(LocallyRemovable, StricterThanGlobalNeverLooser) {
  std::mt19937_64 rng(3);
  int stricter = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Ensemble e(testing::random_connected_cells(2 + int(rng() % 80), rng));
    const auto cut = cut_vertices(e);
    for (int i = 0; i < e.size(); ++i) {
      for (int r = 1; r <= 4; ++r) {
        const bool local = locally_removable(e, i, r);
        if (cut[i]) {
          ASSERT_FALSE(local) << "local check looser than global at cube " << i;
        }
        stricter += !cut[i] && !local;
      }
      // A radius covering the whole ensemble equals the global check.
      ASSERT_EQ(locally_removable(e, i, 1000), !cut[i]);
    }
  }
  EXPECT_GT(stricter, 0);
}

TEST(LocallyRemovable, RingNeedsRadiusTwo) {
  // 3x3 ring: the neighbours of a corner reach each other only through the far side.
  Ensemble ring({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}});
  EXPECT_FALSE(locally_removable(ring, 0, 1));
  EXPECT_TRUE(locally_removable(ring, 0, 2));
  EXPECT_FALSE(locally_removable(ring, 1, 1));
}

// Radius 0 (a network of 1×1 layers sees no neighbour) used to mark the neighbours outside the
// window's flags, a heap overflow (tests/fuzz/regressions/dense_export): now only a leaf is removable.
TEST(LocallyRemovable, RadiusZeroSeesNoNeighbourSoOnlyLeavesAreRemovable) {
  const Ensemble bent({{0, 0}, {1, 0}, {2, 0}, {2, 1}});
  EXPECT_TRUE(locally_removable(bent, 0, 0));
  EXPECT_FALSE(locally_removable(bent, 1, 0));
  EXPECT_FALSE(locally_removable(bent, 2, 0));
  EXPECT_TRUE(locally_removable(bent, 3, 0));
  EXPECT_TRUE(locally_removable(Ensemble({{0, 0}}), 0, 0));
}

TEST(ConnectedComponents, LabelsInOrderOfLowestIndex) {
  Ensemble e({{5, 5}, {0, 0}, {6, 5}, {1, 0}, {9, 9}});
  EXPECT_EQ(connected_components(e), (std::vector<int>{0, 1, 0, 1, 2}));
}

}  // namespace
}  // namespace cubeswarm::graph
