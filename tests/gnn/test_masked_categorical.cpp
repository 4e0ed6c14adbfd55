#include <gtest/gtest.h>
#include <torch/torch.h>

#include <ATen/CPUGeneratorImpl.h>

#include "gnn/masked_categorical.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

struct Case {
  std::vector<std::unique_ptr<graph::Ensemble>> ensembles;
  GraphBatch batch;
  torch::Tensor logits, mask;
};

Case make_case(const std::vector<int>& sizes, std::uint64_t seed) {
  Case c;
  for (const int n : sizes) c.ensembles.push_back(std::make_unique<graph::Ensemble>(testing::line_cells(n)));
  c.batch = make_batch(testing::pointers(c.ensembles), 3);
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  c.logits = at::randn({c.batch.num_nodes(), 2}, gen, torch::TensorOptions(torch::kDouble)).requires_grad_();
  c.mask = at::rand({c.batch.num_nodes() * 2}, gen, torch::TensorOptions(torch::kDouble)) < 0.6;
  for (std::int64_t g = 0; g < c.batch.num_graphs(); ++g) c.mask[2 * c.batch.graph_offsets[g]] = true;
  return c;
}

// Per-graph reference over the legal actions only.
void expect_matches_reference(const Case& c) {
  const MaskedCategorical dist(c.logits, c.mask, c.batch);
  const torch::Tensor entropy = dist.entropy();
  for (std::int64_t g = 0; g < c.batch.num_graphs(); ++g) {
    const auto rows = c.logits.reshape({-1}).slice(0, 2 * c.batch.graph_offsets[g], 2 * c.batch.graph_offsets[g + 1]);
    const auto legal = c.mask.slice(0, 2 * c.batch.graph_offsets[g], 2 * c.batch.graph_offsets[g + 1]);
    const torch::Tensor legal_logits = rows.masked_select(legal);
    const torch::Tensor logp = torch::log_softmax(legal_logits, 0);
    EXPECT_NEAR(entropy[g].item<double>(), -(logp.exp() * logp).sum().item<double>(), 1e-12);
    const torch::Tensor legal_actions = legal.nonzero().squeeze(1);
    for (std::int64_t j = 0; j < legal_actions.size(0); ++j) {
      torch::Tensor actions = dist.mode().clone();
      actions[g] = legal_actions[j];
      EXPECT_NEAR(dist.log_prob(actions)[g].item<double>(), logp[j].item<double>(), 1e-12);
    }
    EXPECT_TRUE(legal[dist.mode()[g].item<std::int64_t>()].item<bool>());
  }
  const torch::Tensor grad = torch::autograd::grad({entropy.sum() + dist.log_prob(dist.mode()).sum()}, {c.logits})[0];
  EXPECT_TRUE(torch::isfinite(grad).all().item<bool>());
  EXPECT_EQ(grad.reshape({-1}).masked_select(c.mask.logical_not()).abs().sum().item<double>(), 0.0);
}

TEST(MaskedCategorical, EqualSizes) { expect_matches_reference(make_case({5, 5, 5}, 1)); }
TEST(MaskedCategorical, DifferentSizes) { expect_matches_reference(make_case({1, 7, 3, 12}, 2)); }

TEST(MaskedCategorical, SamplesOnlyLegalActionsReproducibly) {
  const Case c = make_case({4, 9}, 3);
  const MaskedCategorical dist(c.logits, c.mask, c.batch);
  at::Generator a = at::make_generator<at::CPUGeneratorImpl>(7), b = at::make_generator<at::CPUGeneratorImpl>(7);
  for (int i = 0; i < 50; ++i) {
    const torch::Tensor s = dist.sample(a);
    EXPECT_TRUE(torch::equal(s, dist.sample(b)));
    for (std::int64_t g = 0; g < 2; ++g) EXPECT_TRUE(dist.mask()[g][s[g]].item<bool>());
  }
}

// A rank of a data-parallel rollout holds some rows of the batch and must draw what one process holding
// all of them draws (ppo/communicator.hpp); the whole batch draws what at::multinomial draws.
TEST(MaskedCategorical, RowsOfALargerBatchSampleAsTheWholeBatch) {
  const std::vector<int> sizes{3, 6, 2, 5};
  const Case whole = make_case(sizes, 5);
  const MaskedCategorical all(whole.logits, whole.mask, whole.batch);
  const std::int64_t width = all.log_probs().size(1);
  for (int i = 0; i < 20; ++i) {
    at::Generator a = at::make_generator<at::CPUGeneratorImpl>(11 + i), b = at::make_generator<at::CPUGeneratorImpl>(11 + i);
    const torch::Tensor drawn = all.sample(a);
    EXPECT_TRUE(torch::equal(drawn, at::multinomial(all.log_probs().exp(), 1, false, b).squeeze(1)));
    for (const auto& [first, count] : std::vector<std::pair<int, int>>{{0, 2}, {1, 2}, {2, 2}, {3, 1}}) {
      // Graphs first … first + count − 1 as a batch of their own, with the same logits and masks.
      Case part;
      for (int g = first; g < first + count; ++g)
        part.ensembles.push_back(std::make_unique<graph::Ensemble>(testing::line_cells(sizes[g])));
      part.batch = make_batch(testing::pointers(part.ensembles), 3);
      const std::int64_t from = 2 * whole.batch.graph_offsets[first], to = 2 * whole.batch.graph_offsets[first + count];
      const MaskedCategorical mine(whole.logits.reshape({-1}).slice(0, from, to), whole.mask.slice(0, from, to),
                                   part.batch);
      at::Generator c = at::make_generator<at::CPUGeneratorImpl>(11 + i);
      EXPECT_TRUE(torch::equal(mine.sample({first, std::int64_t(sizes.size()), width}, c), drawn.slice(0, first, first + count)))
          << "rows " << first << "+" << count << ", draw " << i;
    }
  }
}

TEST(MaskedCategorical, GraphWithoutLegalActionIsAnError) {
  Case c = make_case({3, 4, 2}, 4);
  c.mask.slice(0, 2 * 3, 2 * 7).fill_(false);
  try {
    MaskedCategorical dist(c.logits, c.mask, c.batch);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("graph 1 "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cubeswarm::gnn
