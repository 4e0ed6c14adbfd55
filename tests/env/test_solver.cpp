#include "env/solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <unordered_map>

#include "env/initial.hpp"
#include "env/overlap.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

TEST(Solver, CanonicalKeyIsTranslationInvariantAndRoundTrips) {
  const std::vector<Cell> chair = builtin_target("chair").cells;
  std::vector<Cell> shifted;
  for (Cell c : chair) shifted.push_back(c + Cell{-5, 9});
  EXPECT_EQ(canonical_key(chair), canonical_key(shifted));
  EXPECT_EQ(canonical_key(cells_of_key(canonical_key(chair))), canonical_key(chair));
  EXPECT_NE(canonical_key({{0, 0}, {1, 0}, {1, 1}}), canonical_key({{0, 0}, {1, 0}, {0, 1}}));
}

TEST(Solver, SmallDistancesByHand) {
  const std::shared_ptr<const OptimalSolver> line = cached_solver(builtin_target("line"));
  std::vector<Cell> cells;
  for (int x = 0; x < 9; ++x) cells.push_back({x, 0});
  EXPECT_EQ(line->distance(cells), 0);
  std::vector<Cell> vertical;
  for (int y = 0; y < 9; ++y) vertical.push_back({3, y});
  EXPECT_EQ(line->distance(vertical), 0);  // any symmetry counts
  cells[8] = {7, 1};  // the end pivoted up: one move away
  EXPECT_EQ(line->distance(cells), 1);
  EXPECT_EQ(line->optimal_path(cells).size(), 1u);
  // Both ends pivoted up: one move changes the overlap by at most one, so at least 9 - 7 = 2 moves;
  // undoing each pivot takes exactly 2.
  cells[0] = {1, 1};
  EXPECT_EQ(line->distance(cells), 2);
  EXPECT_THROW(line->distance({{0, 0}}), std::invalid_argument);
}

TEST(Solver, RefusesMoreThanElevenCubes) {
  const Target twelve = parse_ascii_target("############\n", "twelve", "test");
  try {
    OptimalSolver solver(twelve);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 11 cubes"), std::string::npos);
  }
}

// The BFS distance must be consistent: along an optimal path each move lowers it by exactly one, and
// the path ends on the target.
TEST(Solver, OptimalPathsAreConsistentAndReachTheTarget) {
  const Target chair = builtin_target("chair");
  const std::shared_ptr<const OptimalSolver> solver = cached_solver(chair);
  Rng rng(31);
  for (int i = 0; i < 100; ++i) {
    const std::vector<Cell> start = random_growth(chair, rng);
    const std::optional<int> d = solver->distance(start);
    ASSERT_TRUE(d);
    graph::Ensemble ens(start);
    const std::vector<Move> path = solver->optimal_path(start);
    ASSERT_EQ(int(path.size()), *d);
    for (std::size_t k = 0; k < path.size(); ++k) {
      ASSERT_TRUE(legal_move(ens, action_of(path[k].cube, path[k].direction), Connectivity::global()));
      apply(ens, path[k]);
      ASSERT_EQ(solver->distance(ens.positions()), *d - int(k) - 1);
    }
    EXPECT_EQ(overlap(ens.positions(), chair.cells), 9);
    EXPECT_GE(*d, 9 - overlap(start, chair.cells));  // a move changes the overlap by at most one
  }
}

// Demonstration labels: exactly the legal moves after which the distance is one less.
TEST(Solver, OptimalActionsAreTheMovesThatLowerTheDistanceByOne) {
  const Target sunshield = builtin_target("sunshield");
  const std::shared_ptr<const OptimalSolver> solver = cached_solver(sunshield);
  Rng rng(5);
  LegalMoves legal;
  for (int i = 0; i < 200; ++i) {
    const std::vector<Cell> start = i % 2 ? random_growth(sunshield, rng) : perturbed_target(sunshield, 1 + i % 7, rng);
    const graph::Ensemble ens(start);
    const std::vector<std::uint8_t> mask = legal.compute(ens, Connectivity::global());
    std::vector<std::uint8_t> labels(mask.size(), 7);
    solver->optimal_actions(ens, mask.data(), labels.data());
    const int d = *solver->distance(start);
    int optimal = 0;
    for (int a = 0; a < int(mask.size()); ++a) {
      bool expected = false;
      if (const std::optional<Move> m = legal_move(ens, a, Connectivity::global())) {
        std::vector<Cell> next = start;
        next[m->cube] = m->to;
        expected = solver->distance(next) == d - 1;
      }
      ASSERT_EQ(labels[a], expected) << "state " << i << " action " << a;
      optimal += expected;
    }
    EXPECT_EQ(optimal > 0, d > 0) << "state " << i;
  }
  const graph::Ensemble target(sunshield.cells);
  const std::vector<std::uint8_t> mask = legal.compute(target, Connectivity::global());
  std::vector<std::uint8_t> labels(mask.size(), 7);
  solver->optimal_actions(target, mask.data(), labels.data());
  EXPECT_EQ(std::count(labels.begin(), labels.end(), 0), int(labels.size())) << "the target has no next move";
}

// The number of states reached is the number of fixed polyominoes when every one reaches the target.
void check_state_space(const Target& target, std::size_t expected_states) {
  const std::shared_ptr<const OptimalSolver> solver = cached_solver(target);
  EXPECT_EQ(solver->num_states(), expected_states) << target.name;
  std::cout << target.name << ": " << solver->num_states() << " states, max distance " << solver->max_distance()
            << ", built in " << solver->build_seconds() << " s\n";
}

TEST(Solver, NineCubeStateSpaces) {
  for (const char* name : {"line", "table", "chair"}) check_state_space(builtin_target(name), 9910);
}

// Walks every state reachable from the target by an independent search and checks that every state has
// a legal move, that every legal move has a legal inverse (so BFS by forward moves is BFS over reversed
// moves) and that a move changes the solver's distance by at most one.
void check_reversible_state_space(const Target& target, std::size_t expected_states) {
  const std::shared_ptr<const OptimalSolver> solver = cached_solver(target);
  std::vector<std::uint64_t> todo{canonical_key(target.cells)};
  std::unordered_map<std::uint64_t, bool> seen{{todo[0], true}};
  long long moves = 0;
  while (!todo.empty()) {
    const std::vector<Cell> state = cells_of_key(todo.back());
    todo.pop_back();
    const graph::Ensemble ens(state);
    const std::optional<int> here = solver->distance(state);
    ASSERT_TRUE(here);
    const std::vector<Move> moves_here = legal_moves(ens, Connectivity::global());
    ASSERT_FALSE(moves_here.empty()) << "a state without a legal move";  // VecEnv treats that as an error
    for (const Move& m : moves_here) {
      graph::Ensemble after = ens;
      apply(after, m);
      bool back = false;
      for (int d = 0; d < 2; ++d) {
        const std::optional<Move> inverse = legal_move(after, action_of(m.cube, d), Connectivity::global());
        back |= inverse && inverse->to == m.from;
      }
      ASSERT_TRUE(back);
      const std::optional<int> there = solver->distance(after.positions());
      ASSERT_TRUE(there);
      ASSERT_LE(std::abs(*there - *here), 1);
      ++moves;
      const std::uint64_t key = canonical_key(after.positions());
      if (seen.emplace(key, true).second) todo.push_back(key);
    }
  }
  EXPECT_EQ(seen.size(), expected_states);
  EXPECT_GT(moves, (long long)expected_states);
}

TEST(Solver, EveryMoveOfEveryNineCubeStateIsReversible) { check_reversible_state_space(builtin_target("line"), 9910); }

// Every fixed 11-omino (135 268) reaches the sunshield (about a second).
TEST(Solver, ElevenCubeStateSpace) {
  check_state_space(builtin_target("sunshield"), 135268);
  check_reversible_state_space(builtin_target("sunshield"), 135268);
}

}  // namespace
}  // namespace cubeswarm::env
