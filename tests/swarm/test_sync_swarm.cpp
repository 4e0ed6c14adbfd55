#include "swarm/sync_swarm.hpp"

#include <gtest/gtest.h>

#include <random>

#include "env/moves.hpp"
#include "models.hpp"
#include "support/random_cells.hpp"

namespace cubeswarm::swarm {
namespace {

// The centralised greedy action: the first maximum of the reference logits over the local mask.
int centralised_greedy(const gnn::PolicyEvaluator& reference, const graph::Ensemble& ensemble, int radius, double& margin) {
  const nlohmann::json logits = reference.evaluate(ensemble)["logits"];
  env::LegalMoves legal;
  const std::vector<std::uint8_t> mask = legal.compute(ensemble, env::Connectivity::local(radius));
  int best = -1;
  double best_value = 0, second = -1e300;
  for (int a = 0; a < 2 * ensemble.size(); ++a) {
    if (!mask[std::size_t(a)]) continue;
    const double v = logits[std::size_t(a / 2)][std::size_t(a % 2)].get<double>();
    if (best < 0 || v > best_value) second = best < 0 ? second : best_value, best = a, best_value = v;
    else second = std::max(second, v);
  }
  margin = best_value - second;
  return best;
}

TEST(SyncSwarm, GlobalVotingMovesTheCentralisedGreedyCube) {
  std::mt19937_64 rng(5);
  for (const gnn::ModelConfig& config : {gnn::ModelConfig{"cnn", 3, {1, 8, 16, 8}, "exact"}, gnn::ModelConfig{"mr", 5, {1, 8, 16, 8}, "exact"}}) {
    const testing::TestModel model = testing::make_test_model(config, 4);
    const gnn::PolicyEvaluator reference(model.dir);
    SyncSwarm swarm(model.weights, {});
    int compared = 0;
    for (int trial = 0; trial < 30; ++trial) {
      const graph::Ensemble ensemble(testing::random_connected_cells(2 + int(rng() % 30), rng));
      double margin = 0;
      const int want = centralised_greedy(reference, ensemble, config.receptive_radius(), margin);
      const Decision d = swarm.decide(ensemble);
      if (want < 0) {
        EXPECT_TRUE(d.actions.empty());
        continue;
      }
      ASSERT_EQ(d.actions.size(), 1u);
      if (margin <= 1e-4) continue;  // a near-tie: float rounding may order it either way
      EXPECT_EQ(d.actions[0], want) << "N " << ensemble.size() << ", margin " << margin;
      ++compared;
    }
    EXPECT_GT(compared, 20);
  }
}

// Local voting: several cubes move at once, every two movers farther apart than the voting distance,
// and all moves together keep the ensemble legal (checked in sequence, globally).
TEST(SyncSwarm, LocalVotingMovesFarApartCubesThatStayLegalTogether) {
  std::mt19937_64 rng(9);
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 16, 8}, "exact"}, 6);
  SwarmConfig config;
  config.voting = Voting::kLocal;
  SyncSwarm swarm(model.weights, config);
  EXPECT_EQ(swarm.vote_distance(), 4);
  EXPECT_EQ(local_vote_distance(4), 5);
  int parallel_rounds = 0;
  for (int trial = 0; trial < 20; ++trial) {
    graph::Ensemble ensemble(testing::random_connected_cells(40 + int(rng() % 40), rng));
    const Decision d = swarm.decide(ensemble);
    parallel_rounds += d.actions.size() > 1;
    for (std::size_t a = 0; a < d.actions.size(); ++a)
      for (std::size_t b = a + 1; b < d.actions.size(); ++b)
        EXPECT_GT(graph::chebyshev(ensemble.position(env::cube_of(d.actions[a])), ensemble.position(env::cube_of(d.actions[b]))), 4);
    for (int action : d.actions) {
      const std::optional<env::Move> m = env::legal_move(ensemble, action, env::Connectivity::global());
      ASSERT_TRUE(m.has_value()) << "a move illegal once the others were made";
      env::apply(ensemble, *m);
    }
  }
  EXPECT_GT(parallel_rounds, 15);
}

// Lost transmissions are sent again: the same decisions, more messages and rounds.
TEST(SyncSwarm, LossCostsMessagesNotDecisions) {
  std::mt19937_64 rng(3);
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 8, 8, 8}, "exact"}, 8);
  SwarmConfig lossy;
  lossy.loss = 0.2;
  lossy.voting = Voting::kLocal;
  SwarmConfig clean = lossy;
  clean.loss = 0;
  SyncSwarm a(model.weights, clean), b(model.weights, lossy);
  for (int trial = 0; trial < 10; ++trial) {
    const graph::Ensemble ensemble(testing::random_connected_cells(30, rng));
    const Decision x = a.decide(ensemble), y = b.decide(ensemble);
    EXPECT_EQ(x.actions, y.actions);
    EXPECT_GT(y.traffic.messages, x.traffic.messages);
    EXPECT_GT(y.traffic.lost, 0);
    EXPECT_GE(y.traffic.rounds, x.traffic.rounds);
  }
}

// Discovery must reach a cube in the map window that only a long face path connects: the tips of a U,
// two cells apart, are six faces apart. A fixed hop limit below that misses them and says so.
TEST(SyncSwarm, DiscoveryCoversLongRoutesOrCountsTheMisses) {
  const graph::Ensemble u({{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}, {2, 1}, {2, 0}});
  EXPECT_EQ(hops_needed(u, 2), 6);
  EXPECT_EQ(face_diameter(u), 6);
  const testing::TestModel model = testing::make_test_model({"cnn", 3, {1, 4, 4, 4}, "exact"}, 2);
  SwarmConfig limited;
  limited.relay_hops = 2;
  SyncSwarm full(model.weights, {}), cut(model.weights, limited);
  EXPECT_EQ(full.decide(u).missed_neighbours, 0);
  EXPECT_GT(cut.decide(u).missed_neighbours, 0);
}

}  // namespace
}  // namespace cubeswarm::swarm
