#include "gnn/mirror.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <random>

#include "gnn/orthogonal_init.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

ModelConfig reading(ModelConfig config, bool memory, bool runs) {
  config.memory = memory ? "moved" : "none";
  config.runs = runs;
  config.channels.front() = config.input_channels();
  return config;
}

// On any ensemble the mirror image acts as the network does on the mirrored ensemble, senses swapped;
// mirroring twice gives the network back, and a network that is not mirror-symmetric changes.
TEST(Mirror, ActsAsTheNetworkOnTheMirroredEnsemble) {
  torch::NoGradGuard no_grad;
  const std::vector<ModelConfig> models = {{"cnn", 3, {1, 8, 16, 8}, "exact"},
                                           {"cnn", 5, {1, 8, 8}, "exact"},
                                           {"rot", 5, {1, 8, 8, 8}, "exact"},
                                           reading({"cnn", 3, {1, 8, 8, 8}, "exact"}, true, true)};
  std::mt19937_64 rng(21);
  for (const ModelConfig& model : models) {
    PolicyNet net(model);
    orthogonal_init(*net, 4);
    PolicyNet image = mirrored(*net);
    const graph::Ensemble ensemble(testing::random_connected_cells(60, rng));
    std::vector<graph::Cell> cells;
    for (graph::Cell c : ensemble.positions()) cells.push_back(graph::apply_symmetry(4, c));
    const graph::Ensemble reflected(cells);
    std::vector<std::uint8_t> moved(60);
    for (auto& m : moved) m = rng() % 2;
    const CubeMemory memory = model.reads_memory() ? CubeMemory{moved.data()} : CubeMemory{};
    const PolicyOutput mine = image->forward(make_batch({&ensemble}, model.kernel, graph::Lattice::square(), memory));
    const PolicyOutput theirs = net->forward(make_batch({&reflected}, model.kernel, graph::Lattice::square(), memory));
    EXPECT_TRUE(torch::allclose(mine.logits, theirs.logits.flip({1}), 1e-5, 1e-5)) << model.family << " k" << model.kernel;
    EXPECT_TRUE(torch::allclose(mine.value, theirs.value, 1e-5, 1e-5)) << model.family;
    EXPECT_FALSE(torch::allclose(mine.logits, net->forward(make_batch({&ensemble}, model.kernel, graph::Lattice::square(), memory)).logits, 1e-3, 1e-3))
        << "the network is not mirror-symmetric, so its image differs";
    const PolicyNet twice = mirrored(*image);
    for (std::size_t p = 0; p < net->parameters().size(); ++p)
      EXPECT_TRUE(torch::equal(twice->parameters()[p], net->parameters()[p])) << model.family << " parameter " << p;
  }
}

TEST(Mirror, RefusesMirrorTiedNetworksAndOtherSwarms) {
  PolicyNet mr(ModelConfig{"mr", 5, {1, 8, 8}, "exact"});
  EXPECT_THROW(mirrored(*mr), std::invalid_argument);
  PolicyNet cubic(ModelConfig{"cnn", 3, {1, 8, 4}, "exact", "pivot3d", 6, 3});
  EXPECT_THROW(mirrored(*cubic), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::gnn
