#include "graph/ensemble.hpp"

#include <gtest/gtest.h>

#include "support/random_cells.hpp"

namespace cubeswarm::graph {
namespace {

TEST(Ensemble, LookupAndTypedFaceEdges) {
  // Cross: centre with one cube on each face.
  Ensemble e({{0, 0}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}});
  EXPECT_EQ(e.cube_at({0, 0}), 0);
  EXPECT_EQ(e.cube_at({1, 1}), kNoCube);
  EXPECT_EQ(e.cube_at({1000, 0}), kNoCube);
  EXPECT_EQ(e.neighbour(0, kEast), 1);
  EXPECT_EQ(e.neighbour(0, kNorth), 2);
  EXPECT_EQ(e.neighbour(0, kWest), 3);
  EXPECT_EQ(e.neighbour(0, kSouth), 4);
  EXPECT_EQ(e.neighbour(1, kWest), 0);
  EXPECT_EQ(e.degree(0), 4);
  EXPECT_EQ(e.degree(1), 1);
}

TEST(Ensemble, MoveUpdatesEdgesOfOldAndNewNeighbours) {
  Ensemble e({{0, 0}, {1, 0}, {2, 0}});
  e.move(2, {1, 1});
  EXPECT_EQ(e.cube_at({2, 0}), kNoCube);
  EXPECT_EQ(e.cube_at({1, 1}), 2);
  EXPECT_EQ(e.neighbour(1, kEast), kNoCube);
  EXPECT_EQ(e.neighbour(1, kNorth), 2);
  EXPECT_EQ(e.neighbour(2, kSouth), 1);
  EXPECT_THROW(e.move(0, {1, 0}), std::invalid_argument);
}

TEST(Ensemble, MovesFarOutsideTheWindowRegrowIt) {
  Ensemble e({{0, 0}, {1, 0}});
  for (int step = 1; step <= 200; ++step) e.move(1, {1, step});  // teleport-style moves are allowed here
  EXPECT_EQ(e.cube_at({1, 200}), 1);
  EXPECT_EQ(e.cube_at({1, 0}), kNoCube);
  EXPECT_EQ(e.neighbour(0, kEast), kNoCube);
  e.move(1, {0, 1});
  EXPECT_EQ(e.neighbour(0, kNorth), 1);
}

TEST(Ensemble, NeighboursMatchBruteForceAfterRandomMoves) {
  std::mt19937_64 rng(7);
  auto cells = testing::random_connected_cells(150, rng);
  Ensemble e(cells);
  for (int step = 0; step < 2000; ++step) {
    const int cube = int(rng() % cells.size());
    const Cell to = e.position(cube) + kFaceOffsets[rng() % 4];
    if (e.cube_at(to) != kNoCube) continue;
    e.move(cube, to);
    cells[cube] = to;
  }
  for (int i = 0; i < e.size(); ++i)
    for (int f = 0; f < 4; ++f) {
      int expected = kNoCube;
      for (int j = 0; j < e.size(); ++j)
        if (cells[j] == cells[i] + kFaceOffsets[f]) expected = j;
      ASSERT_EQ(e.neighbour(i, f), expected) << "cube " << i << " face " << f;
    }
}

TEST(ValidateCells, NamesWhatIsWrongAndWhere) {
  EXPECT_EQ(validate_cells({{0, 0}, {0, 1}}), "");
  EXPECT_NE(validate_cells({}).find("empty"), std::string::npos);
  EXPECT_NE(validate_cells({{0, 0}, {1, 0}, {0, 0}}).find("indices 0 and 2"), std::string::npos);
  EXPECT_NE(validate_cells({{0, 0}, {2, 0}}).find("cube 1"), std::string::npos);
  EXPECT_EQ(validate_cells({{0, 0}, {2, 0}}, false), "");
  EXPECT_NE(validate_cells({{0, kMaxCoordinate + 1}}).find("index 0"), std::string::npos);
  EXPECT_THROW(Ensemble({{0, 0}, {0, 0}}), std::invalid_argument);
}

TEST(ValidateCells, RefusesSetsTooSparseForTheGrid) {
  EXPECT_THROW(Ensemble({{-kMaxCoordinate, -kMaxCoordinate}, {kMaxCoordinate, kMaxCoordinate}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::graph
