#include "env/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "env/environment.hpp"
#include "env/initial.hpp"
#include "env/overlap.hpp"
#include "env/solver.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

// Replays a plan with the global legality check; true iff every move is legal as recorded and the end
// is the target.
::testing::AssertionResult legal_and_reaches(const std::vector<Cell>& start, const Plan& plan, const Target& target) {
  graph::Ensemble ensemble(start);
  for (std::size_t k = 0; k < plan.moves.size(); ++k) {
    const Move& m = plan.moves[k];
    const std::optional<Move> legal = legal_move(ensemble, action_of(m.cube, m.direction), Connectivity::global());
    if (!legal || legal->from != m.from || legal->to != m.to)
      return ::testing::AssertionFailure() << "move " << k << " is not legal as recorded";
    apply(ensemble, *legal);
  }
  if (overlap(ensemble.positions(), target.cells) != target.size())
    return ::testing::AssertionFailure() << "the plan ends off the target";
  return ::testing::AssertionSuccess();
}

// Mean plan length / optimum over random-growth starts; every plan must be legal and reach the target.
double mean_ratio_to_optimum(const Target& target, const PlannerOptions& options, int starts) {
  Planner planner(target, options);
  const std::shared_ptr<const OptimalSolver> solver = cached_solver(target);
  Rng rng(5);
  double ratio = 0;
  for (int k = 0; k < starts; ++k) {
    const std::vector<Cell> start = random_growth(target, rng);
    const Plan plan = planner.plan(start);
    EXPECT_TRUE(plan.reached) << target.name << " start " << k << ": " << plan.failure;
    EXPECT_TRUE(legal_and_reaches(start, plan, target)) << target.name << " start " << k;
    ratio += double(plan.moves.size()) / *solver->distance(start);
  }
  return ratio / starts;
}

TEST(Planner, WithinOneAndAHalfTimesTheOptimumOnAverageAtNineAndElevenCubes) {
  PlannerOptions constructive;
  constructive.search_cubes = 0;
  for (const std::string& name : builtin_target_names()) {
    const Target target = builtin_target(name);
    const double full = mean_ratio_to_optimum(target, {}, 40);
    EXPECT_LE(full, 1.5) << name;
    std::cout << name << ": plan / optimum " << full << " (walks alone: "
              << mean_ratio_to_optimum(target, constructive, 40) << ")\n";
  }
}

TEST(Planner, SearchWithWeightOneIsOptimal) {
  PlannerOptions astar;
  astar.search_weight = 1;
  astar.search_expansions = 1000000;
  const Target target = builtin_target("table");
  Planner planner(target, astar);
  const std::shared_ptr<const OptimalSolver> solver = cached_solver(target);
  Rng rng(8);
  for (int k = 0; k < 20; ++k) {
    const std::vector<Cell> start = random_growth(target, rng);
    EXPECT_EQ(int(planner.plan(start).moves.size()), *solver->distance(start)) << "start " << k;
  }
}

TEST(Planner, LargerTargetsAreReachedLegally) {
  for (const char* name : {"line:20", "rect:4x3", "rect:5x5", "table*2"}) {
    const Target target = resolve_target(name);
    Planner planner(target);
    MoveLowerBound bound(target.cells);
    Rng rng(2);
    for (int k = 0; k < 2; ++k) {
      const std::vector<Cell> start = random_growth(target, rng);
      const Plan plan = planner.plan(start);
      ASSERT_TRUE(plan.reached) << name << ": " << plan.failure;
      EXPECT_TRUE(legal_and_reaches(start, plan, target)) << name;
      EXPECT_GE(int(plan.moves.size()), bound(start).moves) << name;
    }
  }
}

// The demonstration labels: the first move of the plan, nothing at the target or where the mask forbids
// it, the same from the memo; and following them, replanning after every move, reaches the target.
TEST(Planner, NextMoveLabelsAreThePlansFirstMoveAndReplanningReachesTheTarget) {
  const Target target = resolve_target("line:14");
  PlannerOptions direct;  // walks alone, as above 16 cubes (and quick)
  direct.detour = false;
  direct.search_cubes = 0;
  Planner labels(target, direct), fresh(target, direct);
  const int width = target.swarm->num_actions(target.size());
  std::vector<std::uint8_t> out(width), again(width);
  Rng rng(11);
  for (int start = 0; start < 3; ++start) {
    Environment env(target, 1000);
    env.reset(random_growth(target, rng));
    const long long first_plan = static_cast<long long>(fresh.plan(env.ensemble().positions()).moves.size());
    long long moves = 0;
    while (!env.done() && moves <= 2 * first_plan) {
      const std::vector<std::uint8_t> legal = env.legal_mask();
      labels.next_move_labels(env.ensemble().positions(), legal.data(), out.data());
      ASSERT_EQ(std::count(out.begin(), out.end(), 1), 1) << "start " << start << " move " << moves;
      const int action = int(std::find(out.begin(), out.end(), 1) - out.begin());
      const Plan plan = fresh.plan(env.ensemble().positions());
      ASSERT_FALSE(plan.moves.empty());
      EXPECT_EQ(action, action_of(plan.moves.front().cube, plan.moves.front().direction));
      labels.next_move_labels(env.ensemble().positions(), legal.data(), again.data());
      EXPECT_EQ(again, out) << "the remembered label";
      std::vector<std::uint8_t> forbidden = legal;
      forbidden[action] = 0;
      labels.next_move_labels(env.ensemble().positions(), forbidden.data(), again.data());
      EXPECT_EQ(std::count(again.begin(), again.end(), 1), 0) << "a label the mask forbids is dropped";
      ASSERT_TRUE(env.step(action).legal);
      ++moves;
    }
    EXPECT_TRUE(env.terminated()) << "start " << start << ": " << moves << " moves, first plan " << first_plan;
    const std::vector<std::uint8_t> legal = env.legal_mask();
    labels.next_move_labels(env.ensemble().positions(), legal.data(), out.data());
    EXPECT_EQ(std::count(out.begin(), out.end(), 1), 0) << "no move at the target";
  }
}

TEST(Planner, AtTheTargetTheEmptyPlanAndBadInputIsRefused) {
  const Target target = builtin_target("chair");
  Planner planner(target);
  const Plan at = planner.plan(MoveLowerBound(target.cells).placed_cells({5, {3, -2}}));
  EXPECT_TRUE(at.reached);
  EXPECT_TRUE(at.moves.empty());
  EXPECT_THROW(planner.plan({{0, 0}, {1, 0}}), std::invalid_argument);
  std::vector<Cell> apart = target.cells;
  apart.back() = {40, 40};
  EXPECT_THROW(planner.plan(apart), std::invalid_argument);
}

TEST(Planner, AGiveUpSaysWhy) {
  PlannerOptions tight;
  tight.max_moves = 1;
  tight.search_cubes = 0;
  const Target target = builtin_target("line");
  Planner planner(target, tight);
  const std::vector<Cell> column = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 4}, {1, 5}, {1, 6}, {1, 7}};
  const Plan plan = planner.plan(column);
  EXPECT_FALSE(plan.reached);
  EXPECT_NE(plan.failure.find("exceed 1 moves"), std::string::npos) << plan.failure;
}

}  // namespace
}  // namespace cubeswarm::env
