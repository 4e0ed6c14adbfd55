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
std::pair<std::vector<float>, double> reference(PolicyNetImpl& net, const graph::Ensemble& ensemble,
                                               const std::uint8_t* memory) {
  torch::NoGradGuard no_grad;
  const CubeMemory with = net.config().reads_memory() ? CubeMemory{memory} : CubeMemory{};
  const PolicyOutput out = net.forward(make_batch({&ensemble}, net.config().kernel, graph::Lattice::square(), with));
  const torch::Tensor logits = out.logits.to(torch::kFloat).contiguous().reshape({-1});
  return {std::vector<float>(logits.data_ptr<float>(), logits.data_ptr<float>() + logits.numel()),
          out.value.item<double>()};
}

void expect_close(const LocalInference& local, PolicyNetImpl& net, const graph::Ensemble& ensemble,
                  const std::uint8_t* memory, const std::string& where) {
  const auto [logits, value] = reference(net, ensemble, memory);
  ASSERT_EQ(local.logits().size(), logits.size()) << where;
  for (std::size_t a = 0; a < logits.size(); ++a)
    ASSERT_NEAR(local.logits()[a], logits[a], 1e-4 * (1 + std::abs(logits[a]))) << where << ", action " << a;
  EXPECT_NEAR(local.value(), value, 1e-4 * (1 + std::abs(value))) << where;
}

ModelConfig with_memory(ModelConfig config) {
  config.memory = "moved";
  config.channels.front() = config.input_channels();
  return config;
}

ModelConfig with_runs(ModelConfig config) {
  config.runs = true;
  config.channels.front() = config.input_channels();
  return config;
}

// Equal to the graph path from scratch, and after every one of a chain of single-cube moves; a move
// away from most cubes recomputes only a neighbourhood. Networks with memory follow the moved flags, and
// networks that read runs the lines a move breaks and joins (their neighbourhoods are recomputed too:
// about half of a 1600-cube ensemble here).
TEST(LocalInference, FollowsMovesAndEqualsTheGraphPath) {
  const std::vector<ModelConfig> models = {{"cnn", 3, {1, 8, 16, 8}, "exact"},
                                           {"rot", 3, {1, 8, 8, 8}, "exact"},
                                           {"mr", 5, {1, 8, 16, 8}, "exact"},
                                           {"mr", 5, {1, 8, 16, 8}, "paper"},
                                           with_memory({"cnn", 3, {1, 8, 16, 8}, "exact"}),
                                           with_memory({"mr", 5, {1, 8, 16, 8}, "exact"}),
                                           with_runs({"cnn", 3, {1, 8, 16, 8}, "exact"}),
                                           with_runs({"mr", 5, {1, 8, 16, 8}, "exact"}),
                                           with_memory(with_runs({"rot", 3, {1, 8, 8, 8}, "exact"}))};
  std::mt19937_64 rng(5);
  for (const ModelConfig& model : models) {
    PolicyNet net(model);
    orthogonal_init(*net, 7);
    graph::Ensemble ensemble(testing::random_connected_cells(model.runs ? 1600 : 400, rng));
    std::vector<std::uint8_t> moved(std::size_t(ensemble.size()), 0);
    for (int i = 0; i < 40; ++i) moved[rng() % moved.size()] = 1;  // some cubes moved before
    LocalInference local(*net);
    if (model.reads_memory()) {
      EXPECT_THROW(local.reset(ensemble), std::invalid_argument);
    }
    local.reset(ensemble, moved.data());
    const long long everything = local.evaluations();
    const std::string name = model.family + (model.reads_memory() ? " with memory" : "") + (model.runs ? " with runs" : "");
    expect_close(local, *net, ensemble, moved.data(), name + " from scratch");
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
      moved[cube] = 1;
      local.moved(ensemble, from, cube, moved.data());
      EXPECT_LT(local.evaluations(), model.runs ? everything : everything / 2)
          << "a move recomputes a neighbourhood (with runs: of its lines), not the ensemble";
      expect_close(local, *net, ensemble, moved.data(), name + " after move " + std::to_string(step));
    }
  }
}

}  // namespace
}  // namespace cubeswarm::gnn
