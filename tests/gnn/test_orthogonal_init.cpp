#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"

namespace cubeswarm::gnn {
namespace {

bool same_parameters(PolicyNetImpl& a, PolicyNetImpl& b) {
  const auto pa = a.parameters(), pb = b.parameters();
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (!torch::equal(pa[i], pb[i])) return false;
  return true;
}

// Rows (or columns, whichever are fewer) of gain * Q are orthogonal with norm gain.
void expect_orthogonal(const torch::Tensor& matrix, double gain) {
  const torch::Tensor m = matrix.to(torch::kDouble);
  const torch::Tensor gram = m.size(0) <= m.size(1) ? m.mm(m.t()) : m.t().mm(m);
  EXPECT_LT((gram - gain * gain * torch::eye(gram.size(0), torch::kDouble)).abs().max().item<double>(), 1e-5 * gain * gain);
}

TEST(OrthogonalInit, GainsBiasesAndDeterminism) {
  const ModelConfig config{"mr", 5, {1, 6, 9, 8}};
  PolicyNet a(config), b(config), c(config);
  orthogonal_init(*a, 42);
  orthogonal_init(*b, 42);
  orthogonal_init(*c, 43);
  EXPECT_TRUE(same_parameters(*a, *b));
  EXPECT_FALSE(same_parameters(*a, *c));
  for (const StencilConv& layer : a->layers()) {
    expect_orthogonal(layer->weight.t(), std::sqrt(2.0));
    EXPECT_EQ(layer->bias.abs().sum().item<double>(), 0.0);
  }
  expect_orthogonal(a->action_weight.t(), 0.01);
  EXPECT_NEAR(a->value_weight.norm().item<double>(), 1.0, 1e-6);
  EXPECT_EQ(a->action_bias.abs().sum().item<double>() + a->value_bias.abs().sum().item<double>(), 0.0);
}

}  // namespace
}  // namespace cubeswarm::gnn
