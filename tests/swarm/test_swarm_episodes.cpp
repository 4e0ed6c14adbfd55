#include "swarm/swarm_episodes.hpp"

#include <gtest/gtest.h>

#include "env/environment.hpp"
#include "env/start_distribution.hpp"
#include "models.hpp"
#include "swarm/path_comparison.hpp"

namespace cubeswarm::swarm {
namespace {

// Episodes start where eval's do, never collide or make a globally illegal move, and local voting
// needs fewer rounds with moves than moves on a 40-cube line.
TEST(SwarmEpisodes, SameStartsAsEvalNoCollisionsAndParallelMoves) {
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 16, 8}, "exact"}, 21);
  const env::Target target = env::line_target(40);
  SwarmRunConfig config;
  config.episodes = 3;
  config.max_steps = 60;
  config.record_paths = true;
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
