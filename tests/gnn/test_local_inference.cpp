#include "gnn/local_inference.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>

#include "gnn/graph_batch.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

using graph::Cell;

// The graph path's logits and value for one ensemble.
std::pair<std::vector<float>, double> reference(PolicyNetImpl& net, const graph::Ensemble& ensemble) {
  torch::NoGradGuard no_grad;
  const PolicyOutput out = net.forward(make_batch({&ensemble}, net.config().kernel));
  const torch::Tensor logits = out.logits.to(torch::kFloat).contiguous().reshape({-1});
  return {std::vector<float>(logits.data_ptr<float>(), logits.data_ptr<float>() + logits.numel()),
          out.value.item<double>()};
}

void expect_close(const LocalInference& local, PolicyNetImpl& net, const graph::Ensemble& ensemble, const std::string& where) {
  const auto [logits, value] = reference(net, ensemble);
  ASSERT_EQ(local.logits().size(), logits.size()) << where;
  for (std::size_t a = 0; a < logits.size(); ++a)
    ASSERT_NEAR(local.logits()[a], logits[a], 1e-4 * (1 + std::abs(logits[a]))) << where << ", action " << a;
  EXPECT_NEAR(local.value(), value, 1e-4 * (1 + std::abs(value))) << where;
}

// Equal to the graph path from scratch, and after every one of a chain of single-cube moves; a move
// away from most cubes recomputes only a neighbourhood.
TEST(LocalInference, FollowsMovesAndEqualsTheGraphPath) {
  const std::vector<ModelConfig> models = {{"cnn", 3, {1, 8, 16, 8}, "exact"},
                                           {"rot", 3, {1, 8, 8, 8}, "exact"},
                                           {"mr", 5, {1, 8, 16, 8}, "exact"},
                                           {"mr", 5, {1, 8, 16, 8}, "paper"}};
  std::mt19937_64 rng(5);
  for (const ModelConfig& model : models) {
    PolicyNet net(model);
    orthogonal_init(*net, 7);
    graph::Ensemble ensemble(testing::random_connected_cells(400, rng));
    LocalInference local(*net);
    local.reset(ensemble);
    const long long everything = local.evaluations();
    expect_close(local, *net, ensemble, model.family + " from scratch");
    for (int step = 0; step < 25; ++step) {
      // Any relocation will do for the network: a random cube to a random empty cell next to another cube.
      const int cube = int(rng() % ensemble.size());
      const Cell from = ensemble.position(cube);
      Cell to;
      do {
        const Cell anchor = ensemble.position(int(rng() % ensemble.size()));
        to = anchor + graph::kFaceOffsets[rng() % 4];
      } while (ensemble.cube_at(to) != graph::kNoCube);
      ensemble.move(cube, to);
      local.moved(ensemble, from, cube);
      EXPECT_LT(local.evaluations(), everything / 2) << "a move recomputes a neighbourhood, not the ensemble";
      expect_close(local, *net, ensemble, model.family + " after move " + std::to_string(step));
    }
  }
}

}  // namespace
}  // namespace cubeswarm::gnn
