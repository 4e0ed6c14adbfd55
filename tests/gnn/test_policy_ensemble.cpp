#include "gnn/policy_ensemble.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>

#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

using graph::Cell;

ModelConfig with_memory(ModelConfig config) {
  config.memory = "moved";
  config.channels.front() = config.input_channels();
  return config;
}

// Members of different kernels, depths, widths and memory.
std::vector<PolicyNet> mixed_members() {
  const std::vector<ModelConfig> configs = {{"cnn", 3, {1, 8, 16, 8}, "exact"},
                                            {"cnn", 3, {1, 8, 8, 8, 4}, "exact"},
                                            with_memory({"mr", 5, {1, 8, 16, 8}, "exact"})};
  std::vector<PolicyNet> nets;
  for (std::size_t m = 0; m < configs.size(); ++m) {
    nets.emplace_back(configs[m]);
    orthogonal_init(*nets.back(), 11 + m);
  }
  return nets;
}

std::vector<PolicyNetImpl*> pointers(const std::vector<PolicyNet>& nets) {
  std::vector<PolicyNetImpl*> out;
  for (const PolicyNet& net : nets) out.push_back(net.ptr().get());
  return out;
}

TEST(PolicyEnsemble, ActsOnItsMembersMeanLogitsAndValues) {
  torch::NoGradGuard no_grad;
  std::vector<PolicyNet> nets = mixed_members();
  const PolicyEnsemble ensemble(pointers(nets));
  EXPECT_EQ(ensemble.kernel(), 5);
  EXPECT_EQ(ensemble.receptive_radius(), 4);  // mr 5×5, two layers; the cnn members reach 2 and 3
  EXPECT_TRUE(ensemble.reads_memory());

  std::mt19937_64 rng(3);
  const graph::Ensemble a(testing::random_connected_cells(30, rng)), b(testing::random_connected_cells(45, rng));
  std::vector<std::uint8_t> moved_a(30), moved_b(45);
  for (auto& m : moved_a) m = rng() % 2;
  for (auto& m : moved_b) m = rng() % 2;
  const GraphBatch batch = make_batch({&a, &b}, ensemble.kernel(), graph::Lattice::square(), {moved_a.data(), moved_b.data()});
  const PolicyOutput out = ensemble.forward(batch);
  torch::Tensor logits = torch::zeros_like(out.logits), value = torch::zeros_like(out.value);
  for (PolicyNet& net : nets) {
    const PolicyOutput member = net->forward(batch);
    logits += member.logits / 3.0;
    value += member.value / 3.0;
  }
  EXPECT_TRUE(torch::allclose(out.logits, logits, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(out.value, value, 1e-5, 1e-6));
  EXPECT_FALSE(torch::allclose(out.logits, nets.front()->forward(batch).logits, 1e-3, 1e-3)) << "the members differ";

  const PolicyEnsemble one({nets.front().get()});
  EXPECT_TRUE(torch::equal(one.forward(batch).logits, nets.front()->forward(batch).logits)) << "one member: its output";
}

TEST(PolicyEnsemble, RefusesMembersOfDifferentSwarms) {
  PolicyNet square(ModelConfig{"cnn", 3, {1, 8, 4}, "exact"});
  PolicyNet cubic(ModelConfig{"cnn", 3, {1, 8, 4}, "exact", "pivot3d", 6, 3});
  EXPECT_THROW(PolicyEnsemble({square.get(), cubic.get()}), std::invalid_argument);
  EXPECT_THROW(PolicyEnsemble({}), std::invalid_argument);
}

// The incremental form equals the graph path's mean from scratch and after every move of a chain.
TEST(PolicyEnsemble, IncrementalInferenceFollowsMoves) {
  torch::NoGradGuard no_grad;
  std::vector<PolicyNet> nets = mixed_members();
  const PolicyEnsemble ensemble(pointers(nets));
  std::mt19937_64 rng(9);
  graph::Ensemble cubes(testing::random_connected_cells(200, rng));
  std::vector<std::uint8_t> moved(200, 0);
  EnsembleInference local(ensemble);
  local.reset(cubes, moved.data());
  auto expect_close = [&](const std::string& where) {
    const PolicyOutput out = ensemble.forward(make_batch({&cubes}, ensemble.kernel(), graph::Lattice::square(), {moved.data()}));
    const torch::Tensor logits = out.logits.contiguous().reshape({-1});
    ASSERT_EQ(local.logits().size(), std::size_t(logits.numel())) << where;
    for (std::int64_t k = 0; k < logits.numel(); ++k)
      ASSERT_NEAR(local.logits()[std::size_t(k)], logits[k].item<float>(), 1e-4) << where << ", action " << k;
    EXPECT_NEAR(local.value(), out.value.item<double>(), 1e-4) << where;
  };
  expect_close("from scratch");
  for (int step = 0; step < 15; ++step) {
    const int cube = int(rng() % cubes.size());
    const Cell from = cubes.position(cube);
    Cell to;
    do to = cubes.position(int(rng() % cubes.size())) + graph::kFaceOffsets[rng() % 4];
    while (cubes.cube_at(to) != graph::kNoCube);
    cubes.move(cube, to);
    moved[std::size_t(cube)] = 1;
    local.moved(cubes, from, cube, moved.data());
    expect_close("after move " + std::to_string(step));
  }
}

}  // namespace
}  // namespace cubeswarm::gnn
