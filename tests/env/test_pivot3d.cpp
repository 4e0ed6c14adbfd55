// ESA's 3D programmable cubes (lib/env/pivot3d.cpp). The hand cases T1–T15 are those of
// docs/pivot3d-rules.md §5: each was derived by hand from esa/SpOC3's CubeMoveset.py and
// programmable_cubes_UDP.py (commit 9f24b40 / ce3e551) and confirmed by running a line-by-line
// transcription of that code (check_connectivity_of_cubes, scan_surrounding, check_if_move_is_valid,
// the displacement tables) on the same configurations; the expected destinations below are that
// code's outputs. The state-space tests check what the rules imply everywhere: connectivity kept,
// every move undone by action a xor 1, and the legal moves commuting with the 48 symmetries of the cube.
#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <vector>

#include "env/initial.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "env/solver.hpp"
#include "env/swarm_model.hpp"
#include "env/target.hpp"
#include "graph/ensemble.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

// The destination of cube `cube`'s action `a` under ESA's rules, or nullopt when the code refuses it.
std::optional<Cell> destination(const std::vector<Cell>& cells, int cube, int a) {
  const std::optional<Move> m = pivot3d().legal_move(graph::Ensemble(cells), pivot3d().action_of(cube, a), Connectivity::global());
  return m ? std::optional<Cell>(m->to) : std::nullopt;
}

TEST(Pivot3d, NamesAndNumbering) {
  EXPECT_EQ(&swarm_model("pivot3d"), &pivot3d());
  EXPECT_EQ(pivot3d().actions_per_cube(), 6);
  EXPECT_EQ(pivot3d().lattice().dimension(), 3);
  EXPECT_EQ(pivot3d().planes().size(), 3u);
  EXPECT_EQ(pivot3d().action_name(4), "xz-ccw");
  EXPECT_EQ(pivot3d().action_of(2, 5), 17);
}

TEST(Pivot3d, EsaCasesT1toT5TwoCubes) {
  const std::vector<Cell> two = {{0, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(destination(two, 0, 0), (Cell{1, 1, 0}));   // T1, pattern 9
  EXPECT_EQ(destination(two, 0, 1), (Cell{-1, 1, 0}));  // T2, pattern 15
  EXPECT_EQ(destination(two, 0, 2), (Cell{0, 1, -1}));  // T3, pattern 11 in y-z
  EXPECT_EQ(destination(two, 0, 3), (Cell{0, 1, 1}));   // T4, pattern 12
  EXPECT_EQ(destination(two, 0, 4), std::nullopt);      // T5: the x-z scan never sees dy = 1
  EXPECT_EQ(destination(two, 0, 5), std::nullopt);
}

TEST(Pivot3d, EsaCasesT6toT9) {
  const std::vector<Cell> t6 = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_EQ(destination(t6, 0, 0), (Cell{1, 0, 0}));   // pattern 0 under the ceiling
  EXPECT_EQ(destination(t6, 0, 1), (Cell{-1, 1, 0}));  // pattern 15
  EXPECT_EQ(destination(t6, 0, 2), (Cell{0, 1, -1}));  // cube 2 is out of the y-z plane
  std::vector<Cell> t7 = t6;
  t7.push_back({0, 0, -1});
  EXPECT_EQ(destination(t7, 0, 0), std::nullopt);  // cube 3 hangs on cube 0 alone: connectivity
  const std::vector<Cell> t8 = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}, {1, -1, 1}, {1, -1, 0}};
  EXPECT_EQ(destination(t8, 0, 0), std::nullopt);  // the swept cell (1, -1) is occupied
  EXPECT_EQ(destination(t8, 0, 1), (Cell{-1, 1, 0}));
  const std::vector<Cell> t9 = {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}, {2, 1, 0}};
  EXPECT_EQ(destination(t9, 0, 0), std::nullopt);  // pattern 9's far cell (2, 1) is occupied
  EXPECT_EQ(destination(t9, 0, 1), (Cell{-1, 1, 0}));
}

TEST(Pivot3d, EsaCaseT10OrientationOfTheXzPlane) {
  const std::vector<Cell> t10 = {{0, 0, 0}, {0, 0, 1}};
  EXPECT_EQ(destination(t10, 0, 4), (Cell{1, 0, 1}));  // ccw in x-z is a turn about -y
  EXPECT_EQ(destination(t10, 0, 5), (Cell{-1, 0, 1}));
  EXPECT_EQ(destination(t10, 0, 2), (Cell{0, 1, 1}));
  EXPECT_EQ(destination(t10, 0, 3), (Cell{0, -1, 1}));
  EXPECT_EQ(destination(t10, 0, 0), std::nullopt);
  EXPECT_EQ(destination(t10, 0, 1), std::nullopt);
}

TEST(Pivot3d, EsaCasesT11toT15) {
  const std::vector<Cell> t11 = {{0, 0, 0}, {0, 0, -1}, {0, 1, -1}};
  EXPECT_EQ(destination(t11, 0, 3), (Cell{0, 1, 0}));
  EXPECT_EQ(destination(t11, 0, 2), (Cell{0, -1, -1}));
  EXPECT_EQ(destination(t11, 0, 4), (Cell{-1, 0, -1}));
  EXPECT_EQ(destination(t11, 0, 5), (Cell{1, 0, -1}));
  EXPECT_EQ(destination(t11, 0, 0), std::nullopt);
  EXPECT_EQ(destination(t11, 0, 1), std::nullopt);
  const std::vector<Cell> t12 = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<Cell> t12_expected = {{1, -1, 0}, {-1, 1, 0}, {0, 1, -1}, {0, 1, 1}, {1, 0, -1}, {1, 0, 1}};
  for (int a = 0; a < 6; ++a) EXPECT_EQ(destination(t12, 0, a), t12_expected[a]) << "action " << a;
  EXPECT_EQ(destination({{1, 1, 0}, {0, 1, 0}}, 0, 1), (Cell{0, 0, 0}));  // T13: pattern 9 undone by 13
  const std::vector<Cell> t14 = {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}};
  EXPECT_EQ(destination(t14, 0, 0), (Cell{1, 1, 0}));  // cubes at z = 1 neither block nor support
  for (int a = 0; a < 6; ++a) EXPECT_EQ(destination({{-1, 0, 0}, {0, 0, 0}, {1, 0, 0}}, 1, a), std::nullopt);  // T15
}

TEST(Pivot3d, OnAPlaneActionsZeroAndOneArePivot2d) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const graph::Ensemble e(random_growth_cells(8, rng));
    const std::vector<std::uint8_t> plane = LegalMoves(pivot2d()).compute(e, Connectivity::global());
    const std::vector<std::uint8_t> space = LegalMoves(pivot3d()).compute(e, Connectivity::global());
    for (int i = 0; i < e.size(); ++i)
      for (int d = 0; d < 2; ++d) {
        ASSERT_EQ(space[std::size_t(6 * i + d)], plane[std::size_t(2 * i + d)]);
        if (plane[std::size_t(2 * i + d)]) {
          ASSERT_EQ(pivot3d().move_of_legal_action(e, 6 * i + d).to, move_of_legal_action(e, 2 * i + d).to);
        }
      }
  }
}

TEST(Pivot3d, ActionMapUnderTheCyclicPermutationOfAxes) {
  // x -> y -> z -> x relabels the actions 0..5 as 2, 3, 5, 4, 1, 0 (docs/pivot3d-rules.md §6).
  const graph::Lattice& cube = graph::Lattice::cubic();
  int cycle = -1;
  for (int s = 0; s < cube.num_symmetries(); ++s)
    if (cube.apply(s, {1, 0, 0}) == Cell{0, 1, 0} && cube.apply(s, {0, 1, 0}) == Cell{0, 0, 1} &&
        cube.apply(s, {0, 0, 1}) == Cell{1, 0, 0})
      cycle = s;
  ASSERT_GE(cycle, 0);
  const std::vector<int> expected = {2, 3, 5, 4, 1, 0};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(pivot3d().symmetric_action(cycle, k), expected[k]);
}

// Every state of the 6-cube space (all fixed hexacubes reachable from the 2×3×1 block): moves keep the
// ensemble connected, action a xor 1 undoes a, and the legal moves commute with all 48 symmetries.
TEST(Pivot3d, WholeSixCubeSpaceReversibleAndSymmetric) {
  Target block = box_target(3, 2, 1);
  const OptimalSolver solver(block);
  EXPECT_EQ(solver.num_states(), 3481u);  // every fixed hexacube (OEIS A001931): pivots reach all of them
  const graph::Lattice& cube = graph::Lattice::cubic();
  LegalMoves legal(pivot3d());
  long long moves = 0;
  solver.for_each_state([&](std::uint64_t key, int) {
    const std::vector<Cell> cells = cells_of_key(key);
    const graph::Ensemble ensemble(cells);
    const std::vector<std::uint8_t> mask = legal.compute(ensemble, Connectivity::global());
    for (int a = 0; a < int(mask.size()); ++a) {
      ASSERT_EQ(bool(mask[std::size_t(a)]), pivot3d().legal_move(ensemble, a, Connectivity::global()).has_value());
      if (!mask[std::size_t(a)]) continue;
      ++moves;
      const Move m = pivot3d().move_of_legal_action(ensemble, a);
      graph::Ensemble after = ensemble;
      apply(after, m);
      ASSERT_TRUE(graph::validate_cells(after.positions(), true).empty());
      const std::optional<Move> back = pivot3d().legal_move(after, a ^ 1, Connectivity::global());
      ASSERT_TRUE(back.has_value());
      ASSERT_EQ(back->to, m.from);
    }
    for (int s = 1; s < cube.num_symmetries(); s += 5) {  // 10 of the 47 others per state, all over the space
      std::vector<Cell> image;
      for (Cell c : cells) image.push_back(cube.apply(s, c));
      const graph::Ensemble image_ensemble(image);
      const std::vector<std::uint8_t> image_mask = legal.compute(image_ensemble, Connectivity::global());
      for (int a = 0; a < int(mask.size()); ++a) {
        const int mapped = pivot3d().action_of(pivot3d().cube_of(a), pivot3d().symmetric_action(s, pivot3d().direction_of(a)));
        ASSERT_EQ(image_mask[std::size_t(mapped)], mask[std::size_t(a)]) << "symmetry " << s << " action " << a;
        if (mask[std::size_t(a)]) {
          ASSERT_EQ(pivot3d().move_of_legal_action(image_ensemble, mapped).to,
                    cube.apply(s, pivot3d().move_of_legal_action(ensemble, a).to));
        }
      }
    }
  });
  EXPECT_GT(moves, 10000);
}

TEST(Pivot3d, AllFortyEightSymmetriesOnRandomPolycubes) {
  Rng rng(11);
  const graph::Lattice& cube = graph::Lattice::cubic();
  LegalMoves legal(pivot3d());
  for (int trial = 0; trial < 30; ++trial) {
    const std::vector<Cell> cells = random_growth_cells(12, rng, cube);
    const graph::Ensemble ensemble(cells);
    const std::vector<std::uint8_t> mask = legal.compute(ensemble, Connectivity::global());
    for (int s = 0; s < cube.num_symmetries(); ++s) {
      std::vector<Cell> image;
      for (Cell c : cells) image.push_back(cube.apply(s, c));
      const std::vector<std::uint8_t> image_mask = legal.compute(graph::Ensemble(image), Connectivity::global());
      for (int a = 0; a < int(mask.size()); ++a)
        ASSERT_EQ(image_mask[std::size_t(pivot3d().action_of(pivot3d().cube_of(a), pivot3d().symmetric_action(s, a % 6)))],
                  mask[std::size_t(a)]);
    }
  }
}

TEST(Pivot3d, TargetsStartsAndOverlapIn3d) {
  const Target box = resolve_target("box:2x2x2", pivot3d());
  EXPECT_EQ(box.size(), 8);
  EXPECT_EQ(box.swarm, &pivot3d());
  EXPECT_THROW(resolve_target("box:2x2x2"), std::invalid_argument);  // pivot2d lives on the square lattice
  EXPECT_THROW(resolve_target("box:2x2", pivot3d()), std::invalid_argument);
  const Target json = parse_json_target(R"({"cells": [[0,0,0],[0,0,1],[0,1,1]]})", "ell", "ell.json", pivot3d());
  EXPECT_EQ(json.cells[2], (Cell{0, 1, 1}));
  EXPECT_THROW(parse_json_target(R"({"cells": [[0,0],[0,1],[0,2]]})", "x", "x.json", pivot3d()), std::invalid_argument);
  EXPECT_THROW(parse_json_target(R"({"cells": [[0,0,0],[0,1,0],[0,2,0]]})", "x", "x.json", pivot2d()), std::invalid_argument);
  // Random growth uses all six faces; overlap counts over the 48 symmetries and 3D translations.
  Rng rng(5);
  std::set<int> depths;
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<Cell> cells = random_growth(box, rng);
    depths.insert(graph::bounds_of(cells).depth());
    EXPECT_EQ(overlap(cells, box.cells, graph::Lattice::cubic()), overlap_brute_force(cells, box.cells, graph::Lattice::cubic()));
    EXPECT_LT(overlap(cells, box.cells, graph::Lattice::cubic()), 8);
  }
  EXPECT_GT(depths.size(), 1u);
  std::vector<Cell> turned;
  for (Cell c : resolve_target("box:3x2x1", pivot3d()).cells) turned.push_back({c.z + 4, c.x - 2, c.y});  // a rotation
  EXPECT_EQ(overlap(turned, box_target(3, 2, 1).cells, graph::Lattice::cubic()), 6);
  EXPECT_LT(overlap(turned, box_target(3, 2, 1).cells), 6);  // the square lattice's symmetries keep z
}

}  // namespace
}  // namespace cubeswarm::env
