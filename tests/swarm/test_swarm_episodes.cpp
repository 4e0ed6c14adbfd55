#include "swarm/swarm_episodes.hpp"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "env/environment.hpp"
#include "env/start_distribution.hpp"
#include "models.hpp"
#include "swarm/async_swarm.hpp"
#include "swarm/path_comparison.hpp"

namespace cubeswarm::swarm {
namespace {

// `episodes` swarm episodes of at most `max_steps` decisions, their paths recorded.
SwarmRunConfig recorded(int episodes, int max_steps) {
  SwarmRunConfig config;
  config.episodes = episodes;
  config.max_steps = max_steps;
  config.record_paths = true;
  return config;
}

// Episodes start where eval's do, never collide or make a globally illegal move, and local voting
// needs fewer rounds with moves than moves on a 40-cube line.
TEST(SwarmEpisodes, SameStartsAsEvalNoCollisionsAndParallelMoves) {
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 16, 8}, "exact"}, 21);
  const env::Target target = env::line_target(40);
  SwarmRunConfig config = recorded(3, 60);
  config.swarm.voting = Voting::kLocal;
  const SwarmSummary s = run_swarm(model.weights, target, config);
  ASSERT_EQ(s.results.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    env::Environment start(target);
    env::Rng rng(env::derive_seed(config.seed, std::uint64_t(i)));
    env::start_episode(start, env::StartDistribution::random_growth(), rng, false);
    EXPECT_EQ(s.results[std::size_t(i)].path.front(), start.ensemble().positions());
    const SwarmEpisode& e = s.results[std::size_t(i)];
    EXPECT_EQ(e.path.size(), std::size_t(e.makespan + 1));
    EXPECT_LT(e.makespan, e.moves);  // several cubes per round
  }
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(s.globally_illegal_moves, 0);
  EXPECT_GT(s.messages_per_cube_per_decision, 0);
  const nlohmann::json j = to_json(s);
  for (const char* key : {"success_rate", "moves_per_cube", "makespan_per_cube", "rounds_per_cube", "messages_per_cube_per_decision",
                          "bytes_per_cube_per_decision", "collisions", "globally_illegal_moves", "episodes"})
    EXPECT_TRUE(j.contains(key)) << key;
}

// No revisit (global voting): no cube moves back into a cell of its current walk (checked on the paths
// alone), and until the plain swarm first does so the two take the same moves.
TEST(SwarmEpisodes, NoRevisitKeepsEachWalkerOffItsOwnCells) {
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 16, 8}, "exact"}, 5);
  const env::Target target = env::line_target(14);
  SwarmRunConfig config = recorded(16, 120);
  config.end_loops = true;
  const SwarmSummary plain = run_swarm(model.weights, target, config);
  config.swarm.no_revisit = true;
  const SwarmSummary rule = run_swarm(model.weights, target, config);
  EXPECT_EQ(to_json(rule)["no_revisit"], "walk");
  // The path's first move into a cell of the mover's walk (its run of consecutive moves), or its length.
  auto first_return = [&](const std::vector<std::vector<graph::Cell>>& path) {
    int walker = -1;
    std::vector<graph::Cell> cells;
    for (std::size_t k = 1; k < path.size(); ++k)
      for (int cube = 0; cube < target.size(); ++cube) {
        if (path[k][cube] == path[k - 1][cube]) continue;
        if (cube != walker) walker = cube, cells.assign(1, path[k - 1][cube]);
        if (std::find(cells.begin(), cells.end(), path[k][cube]) != cells.end()) return k;
        cells.push_back(path[k][cube]);
      }
    return path.size();
  };
  int returns = 0;
  for (int i = 0; i < config.episodes; ++i) {
    const std::vector<std::vector<graph::Cell>>&before = plain.results[std::size_t(i)].path, &after = rule.results[std::size_t(i)].path;
    EXPECT_EQ(first_return(after), after.size()) << "episode " << i;
    const std::size_t k = first_return(before);
    returns += k < before.size();
    ASSERT_GE(after.size(), std::min(k, before.size())) << "episode " << i;
    EXPECT_TRUE(std::equal(before.begin(), before.begin() + std::ptrdiff_t(k), after.begin())) << "episode " << i;
  }
  EXPECT_GT(returns, 0) << "no walker went back without the rule: the test shows nothing";
}

TEST(PathComparison, CountsIdenticalEpisodesAndSplits) {
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 8, 8}, "exact"}, 2);
  SwarmRunConfig config;
  config.episodes = 2;
  config.max_steps = 5;
  config.record_paths = true;
  const SwarmSummary s = run_swarm(model.weights, env::builtin_target("line"), config);
  std::vector<std::vector<std::vector<graph::Cell>>> same, other;
  for (const SwarmEpisode& e : s.results) same.push_back(e.path);
  other = same;
  other[1].resize(1);  // the second "centralised" run stopped after its start
  EXPECT_EQ(compare_paths(s, same).identical, 2);
  const PathComparison c = compare_paths(s, other);
  EXPECT_EQ(c.identical, 1);
  EXPECT_EQ(c.margins_at_split.size(), 1u);
}

}  // namespace
}  // namespace cubeswarm::swarm

namespace cubeswarm::swarm {
namespace {

// Asynchronous mode under heavy loss (10%, one resend, so messages are lost for good), frequent wake-ups
// (many competing transactions) and 3 failed cubes: never a collision or a globally illegal move, failed
// cubes never move; with 1% loss and three resends the transactions go through and cubes move.
TEST(AsyncSwarm, LocksKeepMovesApartUnderLossAndContention) {
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 16, 8}, "exact"}, 21);
  SwarmRunConfig config;
  config.episodes = 4;
  config.max_steps = 20;
  config.record_paths = true;
  config.swarm.loss = 0.1;
  AsyncConfig async;
  async.wake_rate = 1;
  async.retries = 1;
  async.failed_cubes = 3;
  async.time_per_step = 40;
  const env::Target target = env::line_target(30);
  const AsyncSummary s = run_async_swarm(model.weights, target, config, async);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(s.globally_illegal_moves, 0);
  EXPECT_GT(s.lost_for_good, 0);
  EXPECT_GT(s.aborted, 0);
  for (const AsyncEpisode& e : s.results) {
    ASSERT_EQ(e.path.size(), std::size_t(e.moves + 1));
    int still = 0;  // at least the 3 failed cubes never move
    for (int c = 0; c < target.size(); ++c) {
      bool moved = false;
      for (const auto& frame : e.path) moved |= frame[std::size_t(c)] != e.path.front()[std::size_t(c)];
      still += !moved;
    }
    EXPECT_GE(still, 3);
  }
  // Links that lose 1% and resend: transactions go through and the cubes move.
  config.swarm.loss = 0.01;
  async.retries = 3;
  async.wake_rate = 0.05;
  async.failed_cubes = 1;
  const AsyncSummary clean = run_async_swarm(model.weights, target, config, async);
  EXPECT_EQ(clean.collisions, 0);
  EXPECT_EQ(clean.globally_illegal_moves, 0);
  long long moves = 0;
  for (const AsyncEpisode& e : clean.results) moves += e.moves;
  EXPECT_GT(moves, 20) << to_json(clean).dump();
  EXPECT_GT(to_json(s)["cube_steps"].get<long long>(), 1000);
}

}  // namespace
}  // namespace cubeswarm::swarm
