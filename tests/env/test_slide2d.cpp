// The sliding-square model (lib/env/slide2d.cpp). The expected moves of the hand cases follow from the
// model's definition (a slide needs the wall of two squares beside its path, a convex transition turns
// around one square's corner through an empty cell; the rest must stay connected), worked out on paper
// for each small configuration; the state-space tests check what the definition implies everywhere.
#include <gtest/gtest.h>

#include <vector>

#include "env/environment.hpp"
#include "env/solver.hpp"
#include "env/swarm_model.hpp"
#include "env/target.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

enum : int { E, N, W, S, NE, NW, SW, SE };

std::vector<int> legal_actions_of(const std::vector<Cell>& cells, int cube) {
  const std::vector<std::uint8_t> mask = LegalMoves(slide2d()).compute(graph::Ensemble(cells), Connectivity::global());
  std::vector<int> actions;
  for (int k = 0; k < 8; ++k)
    if (mask[std::size_t(8 * cube + k)]) actions.push_back(k);
  return actions;
}

TEST(Slide2d, NamesAndNumbering) {
  EXPECT_EQ(slide2d().name(), "slide2d");
  EXPECT_EQ(slide2d().actions_per_cube(), 8);
  EXPECT_EQ(&swarm_model("slide2d"), &slide2d());
  EXPECT_EQ(&swarm_model("pivot2d"), &pivot2d());
  EXPECT_THROW(swarm_model("hex2d"), std::invalid_argument);
  EXPECT_EQ(slide2d().action_of(3, SW), 30);
  EXPECT_EQ(slide2d().cube_of(30), 3);
  EXPECT_EQ(slide2d().direction_of(30), SW);
}

TEST(Slide2d, HandCases) {
  // A domino: no wall to slide along; each square turns around the other's corners.
  EXPECT_EQ(legal_actions_of({{0, 0}, {1, 0}}, 0), (std::vector<int>{NE, SE}));
  EXPECT_EQ(legal_actions_of({{0, 0}, {1, 0}}, 1), (std::vector<int>{NW, SW}));
  // An L: square 0 slides north along the wall (1, 0), (1, 1); it cannot turn NE into (1, 1) (occupied)
  // but turns SE around (1, 0). Square 2 slides west along (0, 0), (1, 0) and turns SE around (1, 0)'s
  // corner, through the empty (2, 1).
  EXPECT_EQ(legal_actions_of({{0, 0}, {1, 0}, {1, 1}}, 0), (std::vector<int>{N, SE}));
  EXPECT_EQ(legal_actions_of({{0, 0}, {1, 0}, {1, 1}}, 2), (std::vector<int>{W, SE}));
  // The corner square of the L is a cut vertex: it may not move.
  EXPECT_TRUE(legal_actions_of({{0, 0}, {1, 0}, {1, 1}}, 1).empty());
  // A row of three: the middle is a cut vertex; an end square turns up or down around its neighbour.
  EXPECT_EQ(legal_actions_of({{0, 0}, {1, 0}, {2, 0}}, 0), (std::vector<int>{NE, SE}));
  // A 2×2 block: no square has a wall outside to slide along; each turns around the corner of either
  // neighbour (square 0: NW around (0, 1), SE around (1, 0)).
  EXPECT_EQ(legal_actions_of({{0, 0}, {1, 0}, {0, 1}, {1, 1}}, 0), (std::vector<int>{NW, SE}));
  // A square in a dent (a U around it from below and both sides): no slide north (the walls beside
  // (1, 2) are empty), but it turns out over either side's corner.
  const std::vector<Cell> u = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {1, 1}};
  EXPECT_EQ(legal_actions_of(u, 5), (std::vector<int>{NE, NW}));
}

TEST(Slide2d, MovesLandNextToTheSquareTheyUsed) {
  const graph::Ensemble domino({{0, 0}, {1, 0}});
  const std::optional<Move> m = slide2d().legal_move(domino, slide2d().action_of(0, NE), Connectivity::global());
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->to, (Cell{1, 1}));
  EXPECT_FALSE(slide2d().legal_move(domino, slide2d().action_of(0, N), Connectivity::global()).has_value());
  EXPECT_THROW(slide2d().legal_move(domino, 16, Connectivity::global()), std::invalid_argument);
}

// Over the whole 8-cube state space (reached from the line): every legal move keeps the ensemble
// connected, has its inverse, and commutes with the 8 symmetries of the square.
TEST(Slide2d, EveryMoveIsConnectedReversibleAndSymmetric) {
  Target line = line_target(8);
  line.swarm = &slide2d();
  const OptimalSolver solver(line);
  const SwarmModel& model = slide2d();
  LegalMoves legal(model);
  long long moves = 0;
  solver.for_each_state([&](std::uint64_t key, int) {
    const std::vector<Cell> cells = cells_of_key(key);
    const graph::Ensemble ensemble(cells);
    const std::vector<std::uint8_t> mask = legal.compute(ensemble, Connectivity::global());
    for (int s = 0; s < graph::kNumSymmetries; ++s) {
      std::vector<Cell> image;
      for (Cell c : cells) image.push_back(graph::apply_symmetry(s, c));
      const std::vector<std::uint8_t> image_mask = legal.compute(graph::Ensemble(image), Connectivity::global());
      for (int a = 0; a < int(mask.size()); ++a)
        ASSERT_EQ(image_mask[std::size_t(model.action_of(model.cube_of(a), model.symmetric_action(s, model.direction_of(a))))],
                  mask[std::size_t(a)]);
    }
    for (int a = 0; a < int(mask.size()); ++a) {
      if (!mask[std::size_t(a)]) continue;
      ++moves;
      const Move m = model.move_of_legal_action(ensemble, a);
      graph::Ensemble after = ensemble;
      apply(after, m);
      ASSERT_TRUE(graph::validate_cells(after.positions(), true).empty());
      ASSERT_TRUE(model.move_back(after, m.cube, m.from).has_value());
    }
  });
  EXPECT_GT(moves, 0);
}

// Sliding squares reconfigure universally (Dumitrescu and Pach, 2006): from the line, the search must
// reach every polyomino, i.e. the number of fixed polyominoes of n cells (OEIS A001168).
TEST(Slide2d, SolverReachesEveryPolyomino) {
  const std::vector<std::size_t> fixed_polyominoes = {0, 1, 2, 6, 19, 63, 216, 760, 2725, 9910};
  for (int n = 3; n <= 9; ++n) {
    Target line = line_target(n);
    line.swarm = &slide2d();
    EXPECT_EQ(OptimalSolver(line).num_states(), fixed_polyominoes[std::size_t(n)]) << n << " squares";
  }
}

TEST(Slide2d, EnvironmentStepsTheModel) {
  Target line = line_target(3);
  line.swarm = &slide2d();
  Environment env(line, 10);
  env.reset({{0, 0}, {1, 0}, {1, 1}});
  EXPECT_EQ(env.num_actions(), 24);
  EXPECT_EQ(env.legal_mask().size(), 24u);
  const StepResult r = env.step(slide2d().action_of(2, SE));  // (1, 1) -> (2, 0) around (1, 0)'s corner
  EXPECT_TRUE(r.legal);
  EXPECT_TRUE(r.terminated);
}

TEST(Slide2d, JsonTargetsRecordTheirSwarm) {
  const std::string text = R"({"cells": [[0, 0], [1, 0], [2, 0]], "swarm": "slide2d"})";
  EXPECT_EQ(parse_json_target(text, "t", "t.json", slide2d()).swarm, &slide2d());
  try {
    parse_json_target(text, "t", "t.json", pivot2d());
    FAIL() << "a slide2d target read as pivot2d";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--swarm slide2d"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cubeswarm::env
