// Architecture: parameter counts of SPEC §5's table, receptive radius, batching.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

struct CountRow {
  std::string family;
  int kernel;
  std::vector<std::int64_t> channels;
  std::int64_t parameters;
};

TEST(PolicyNet, ParameterCountsMatchSpecTable) {
  const std::vector<CountRow> table = {
      {"cnn", 3, {1, 8192, 32}, 344195},
      {"cnn", 3, {1, 64, 512, 32}, 312579},
      {"cnn", 3, {1, 64, 256, 128, 32}, 447619},
      {"cnn", 3, {1, 64, 128, 128, 64, 32}, 298051},
      {"cnn", 3, {1, 64, 256, 128, 64, 32}, 519363},
      {"rot", 3, {1, 8192, 32}, 295043},
      {"rot", 3, {1, 64, 512, 32}, 115587},
      {"rot", 3, {1, 64, 256, 128, 32}, 152323},
      {"rot", 3, {1, 64, 256, 128, 64, 32}, 174915},
      {"mr", 5, {1, 8192, 32}, 589954},
      {"mr", 5, {1, 64, 512, 32}, 492674},
  };
  for (const CountRow& row : table) {
    PolicyNet net(ModelConfig{row.family, row.kernel, row.channels});
    EXPECT_EQ(net->parameter_count(), row.parameters) << row.family << " " << torch::IntArrayRef(row.channels);
  }
}

TEST(PolicyNet, ReceptiveRadius) {
  EXPECT_EQ(PolicyNet(ModelConfig{"mr", 5, {1, 4, 4, 8}})->receptive_radius(), 4);
  EXPECT_EQ(PolicyNet(ModelConfig{"cnn", 3, {1, 4, 4, 4, 8}})->receptive_radius(), 3);
}

TEST(PolicyNet, RefusesMirrorAlternatingThreeByThree) {
  try {
    PolicyNet net(ModelConfig{"mr", 3, {1, 4, 8}});
    FAIL() << "mr with k = 3 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mirror-symmetric"), std::string::npos) << e.what();
  }
}

TEST(PolicyNet, BatchedForwardEqualsPerEnsembleForward) {
  const auto ensembles = testing::test_ensembles(30, 25, 9);
  const auto views = testing::pointers(ensembles);
  for (const std::string family : {"cnn", "rot", "mr"}) {
    PolicyNet net(ModelConfig{family, 5, {1, 4, 6, 5}});
    orthogonal_init(*net, 4);
    net->to(torch::kDouble);
    const GraphBatch batch = make_batch(views, 5);
    const PolicyOutput all = net->forward(batch);
    for (std::size_t g = 0; g < views.size(); ++g) {
      const PolicyOutput one = net->forward(make_batch({views[g]}, 5));
      const auto rows = all.logits.slice(0, batch.graph_offsets[g], batch.graph_offsets[g + 1]);
      EXPECT_LT((rows - one.logits).abs().max().item<double>(), 1e-12) << family << " graph " << g;
      EXPECT_NEAR(all.value[g].item<double>(), one.value[0].item<double>(), 1e-12) << family << " graph " << g;
    }
  }
}

TEST(PolicyNet, WiderBatchStencilGivesSameResult) {
  const auto ensembles = testing::test_ensembles(8, 20, 2);
  const auto views = testing::pointers(ensembles);
  PolicyNet net(ModelConfig{"rot", 3, {1, 4, 5}});
  orthogonal_init(*net, 1);
  net->to(torch::kDouble);
  const PolicyOutput narrow = net->forward(make_batch(views, 3));
  const PolicyOutput wide = net->forward(make_batch(views, 7));
  EXPECT_LT((narrow.logits - wide.logits).abs().max().item<double>(), 1e-12);
  EXPECT_THROW(PolicyNet(ModelConfig{"rot", 5, {1, 4, 5}})->forward(make_batch(views, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::gnn
