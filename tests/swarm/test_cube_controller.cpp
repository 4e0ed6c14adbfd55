#include "swarm/cube_controller.hpp"

#include <gtest/gtest.h>

#include <random>

#include "env/moves.hpp"
#include "models.hpp"
#include "support/random_cells.hpp"
#include "swarm/sync_swarm.hpp"

namespace cubeswarm::swarm {
namespace {

const std::vector<gnn::ModelConfig>& families() {
  static const std::vector<gnn::ModelConfig> models = {{"cnn", 3, {1, 8, 16, 8}, "exact"},
                                                       {"rot", 3, {1, 8, 8, 8}, "exact"},
                                                       {"mr", 5, {1, 8, 16, 8}, "exact"},
                                                       {"mr", 5, {1, 8, 16, 8}, "paper"},
                                                       {"cnn", 5, {1, 4, 8, 8, 4}, "exact"}};
  return models;
}

// Every cube's logits, computed from what it heard, equal the graph network's (gnn, float), and its own
// legality check equals the test-time mask at the same radius, on random ensembles of 1–40 cubes.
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
