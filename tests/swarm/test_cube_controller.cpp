#include "swarm/cube_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "env/moves.hpp"
#include "models.hpp"
#include "support/random_cells.hpp"
#include "swarm/sync_swarm.hpp"

namespace cubeswarm::swarm {
namespace {

// Weights that overflow make NaN scores; compared as themselves they made max-consensus disagree
// (tests/fuzz/regressions/controller_weights). They rank lowest: the order stays total.
TEST(Vote, NanScoresRankLowestSoEveryCubeAgrees) {
  const Vote nan{std::nanf(""), 0}, other_nan{std::nanf(""), 1}, low{-1e30f, 1}, none{};
  EXPECT_TRUE(low.beats(nan));
  EXPECT_FALSE(nan.beats(low));
  EXPECT_TRUE(nan.beats(none));
  EXPECT_TRUE(nan.beats(other_nan));
  EXPECT_FALSE(other_nan.beats(nan));
}

gnn::ModelConfig with_runs(gnn::ModelConfig config) {
  config.runs = true;
  config.channels.front() = config.input_channels();
  return config;
}

const std::vector<gnn::ModelConfig>& families() {
  static const std::vector<gnn::ModelConfig> models = {{"cnn", 3, {1, 8, 16, 8}, "exact"},
                                                       {"rot", 3, {1, 8, 8, 8}, "exact"},
                                                       {"mr", 5, {1, 8, 16, 8}, "exact"},
                                                       {"mr", 5, {1, 8, 16, 8}, "paper"},
                                                       {"cnn", 5, {1, 4, 8, 8, 4}, "exact"},
                                                       with_runs({"cnn", 3, {1, 8, 16, 8}, "exact"}),
                                                       with_runs({"mr", 5, {1, 8, 16, 8}, "exact"})};
  return models;
}

// Every cube's logits, computed from what it heard, equal the graph network's (gnn, float), and its own
// legality check equals the test-time mask at the same radius, on random ensembles of 1–40 cubes. A
// network that reads runs has them counted by messages along the lines: each cube's equal counting on
// the ensemble.
TEST(CubeController, LogitsAndLegalityEqualTheCentralisedOnes) {
  std::mt19937_64 rng(7);
  for (const gnn::ModelConfig& config : families()) {
    const testing::TestModel model = testing::make_test_model(config, 11);
    const gnn::PolicyEvaluator reference(model.dir);
    SyncSwarm swarm(model.weights, {});
    env::LegalMoves legal;
    for (int trial = 0; trial < 12; ++trial) {
      const graph::Ensemble ensemble(testing::random_connected_cells(1 + int(rng() % 40), rng));
      swarm.decide(ensemble);
      const nlohmann::json expected = reference.evaluate(ensemble)["logits"];
      const std::vector<std::uint8_t> mask = legal.compute(ensemble, env::Connectivity::local(config.receptive_radius()));
      for (int i = 0; i < ensemble.size(); ++i) {
        const CubeController& cube = swarm.cubes()[std::size_t(i)];
        if (config.runs) {
          auto counted = [&](graph::Cell step) {
            int n = 1;
            for (graph::Cell c = ensemble.position(i) + step; ensemble.cube_at(c) != graph::kNoCube; c = c + step) ++n;
            for (graph::Cell c = ensemble.position(i) - step; ensemble.cube_at(c) != graph::kNoCube; c = c - step) ++n;
            return n;
          };
          ASSERT_EQ(cube.runs()[0], counted({1, 0})) << "cube " << i;
          ASSERT_EQ(cube.runs()[1], counted({0, 1})) << "cube " << i;
        }
        for (int d = 0; d < 2; ++d) {
          const double want = expected[std::size_t(i)][std::size_t(d)].get<double>();
          ASSERT_NEAR(cube.logits()[std::size_t(d)], want, 1e-4 * (1 + std::abs(want)))
              << config.family << config.kernel << " " << config.variant << ", N " << ensemble.size() << ", cube " << i;
          ASSERT_EQ(cube.legal()[std::size_t(d)], bool(mask[std::size_t(env::action_of(i, d))])) << "cube " << i << " direction " << d;
        }
      }
    }
  }
}

// A diagonal neighbour is no face neighbour: its outputs reach the cube through a relay.
TEST(CubeController, DiagonalInputsArriveThroughRelays) {
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 4, 4, 4}, "exact"}, 2);
  SyncSwarm swarm(model.weights, {});
  const graph::Ensemble l_shape({{0, 0}, {1, 0}, {1, 1}});
  const Decision d = swarm.decide(l_shape);
  EXPECT_GT(d.traffic.relays, 0);
  EXPECT_EQ(swarm.cubes()[0].known_within(1), 2);  // (1,1) is known to (0,0)
}

}  // namespace
}  // namespace cubeswarm::swarm

namespace cubeswarm::swarm {
namespace {

// No return: right after a cube moved, its vote is never the move straight back, where a plain swarm
// with the same (random) weights votes for it for some of them; a decision later it may again.
TEST(CubeController, NoReturnSkipsTheMoveStraightBackOnce) {
  int plain_back = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 8, 8}, "exact"}, seed);
    SwarmConfig config;
    config.no_return = true;
    SyncSwarm swarm(model.weights, config), plain(model.weights, {});
    graph::Ensemble ensemble({{0, 0}, {1, 0}, {2, 0}});
    swarm.decide(ensemble);
    // Cube 2 pivots from (2, 0) onto the middle cube; from there it can go back or on.
    const std::optional<env::Move> up = env::legal_move(ensemble, env::action_of(2, 0), env::Connectivity::global());
    ASSERT_TRUE(up.has_value());
    env::apply(ensemble, *up);
    swarm.moved(2, up->to - up->from);
    swarm.decide(ensemble);
    plain.decide(ensemble);
    auto goes_back = [&](const Vote& v) {
      if (v.action < 0 || env::cube_of(v.action) != 2) return false;
      const std::optional<env::Move> next = env::legal_move(ensemble, v.action, env::Connectivity::global());
      return next && next->to == up->from;
    };
    EXPECT_FALSE(goes_back(swarm.cubes()[2].vote())) << "seed " << seed << ": voted to undo its own last move";
    plain_back += goes_back(plain.cubes()[2].vote());
    swarm.decide(ensemble);  // the memory lasts one decision
    EXPECT_EQ(swarm.cubes()[2].vote().action, plain.cubes()[2].vote().action) << "seed " << seed;
  }
  EXPECT_GT(plain_back, 0) << "no seed's plain vote went back: the test shows nothing";
}

// Stale ties: of equal scores the vote of the cube that moved least recently wins, then the lower action;
// a higher score wins whatever its age. Votes carry the decision the cube last moved after (0: never),
// kept across decisions until the swarm forgets its moves; without the option they carry −1.
TEST(CubeController, StaleTiesVoteWithTheDecisionOfTheLastMove) {
  EXPECT_TRUE((Vote{1.0f, 4, 3}.beats(Vote{1.0f, 2, 5})));
  EXPECT_FALSE((Vote{1.0f, 2, 5}.beats(Vote{1.0f, 4, 3})));
  EXPECT_TRUE((Vote{1.0f, 2, -1}.beats(Vote{1.0f, 4, -1})));
  EXPECT_TRUE((Vote{1.5f, 4, 9}.beats(Vote{1.0f, 2, 0})));
  Message consensus;
  consensus.kind = Message::Kind::kConsensus;
  const std::size_t plain_bytes = consensus.bytes();
  consensus.moved_at = 0;
  EXPECT_EQ(consensus.bytes(), plain_bytes + 4);

  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 8, 8}, "exact"}, 3);
  SwarmConfig config;
  config.stale_ties = true;
  SyncSwarm stale(model.weights, config), plain(model.weights, {});
  const graph::Ensemble ensemble({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  auto ages = [&](const SyncSwarm& swarm) {
    std::vector<int> out;
    for (const CubeController& cube : swarm.cubes()) out.push_back(cube.vote().action >= 0 ? cube.vote().moved_at : -2);
    return out;
  };
  stale.decide(ensemble);
  plain.decide(ensemble);
  EXPECT_EQ(ages(stale), (std::vector<int>{0, -2, -2, 0})) << "only the two ends can pivot";
  EXPECT_EQ(ages(plain), (std::vector<int>{-1, -2, -2, -1}));
  stale.moved(3, {0, 1});  // told after decision 1 (what its actuator reports; the test keeps the cells)
  stale.decide(ensemble);
  stale.decide(ensemble);
  EXPECT_EQ(ages(stale), (std::vector<int>{0, -2, -2, 1}));
  stale.moved(0, {0, 1});
  stale.decide(ensemble);
  EXPECT_EQ(ages(stale), (std::vector<int>{3, -2, -2, 1}));
  stale.forget_moves();
  stale.decide(ensemble);
  EXPECT_EQ(ages(stale), (std::vector<int>{0, -2, -2, 0}));
}

}  // namespace
}  // namespace cubeswarm::swarm
