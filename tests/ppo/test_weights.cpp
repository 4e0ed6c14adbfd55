#include "ppo/weights.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {
namespace {

const gnn::ModelConfig kTiny{"cnn", 3, {1, 4, 8, 4}, "exact"};

// A network of kTiny whose parameters are drawn from `seed` (PolicyNet starts at zero).
gnn::PolicyNet random_net(std::uint64_t seed) {
  gnn::PolicyNet net(kTiny);
  torch::NoGradGuard no_grad;
  auto generator = at::make_generator<at::CPUGeneratorImpl>(seed);
  for (torch::Tensor& p : net->parameters()) p.normal_(0, 1, generator);
  return net;
}

std::vector<torch::Tensor> snapshot(const gnn::PolicyNet& net) {
  std::vector<torch::Tensor> out;
  for (const torch::Tensor& p : net->parameters()) out.push_back(p.detach().clone());
  return out;
}

TEST(Weights, CopyAndBlendAreTheMovingAverage) {
  gnn::PolicyNet policy = random_net(1), average = random_net(2);
  const auto theta = snapshot(policy), before = snapshot(average);
  ASSERT_FALSE(torch::equal(theta[0], before[0]));

  blend_weights(*policy, *average, 0.75);  // θ̄ ← 0.75·θ̄ + 0.25·θ
  const auto blended = snapshot(average);
  for (std::size_t i = 0; i < theta.size(); ++i)
    EXPECT_TRUE(torch::allclose(blended[i], 0.75 * before[i] + 0.25 * theta[i], 1e-6, 1e-6)) << "parameter " << i;
  EXPECT_TRUE(torch::equal(snapshot(policy)[0], theta[0]));  // the policy is only read

  copy_weights(*policy, *average);  // decay 0: exactly θ
  const auto copied = snapshot(average);
  for (std::size_t i = 0; i < theta.size(); ++i) EXPECT_TRUE(torch::equal(copied[i], theta[i])) << "parameter " << i;
}

TEST(Weights, BlendRefusesDecaysOutsideTheUnitIntervalAndOtherArchitectures) {
  gnn::PolicyNet policy = random_net(1), average = random_net(2);
  EXPECT_THROW(blend_weights(*policy, *average, 1), std::invalid_argument);
  EXPECT_THROW(blend_weights(*policy, *average, -0.1), std::invalid_argument);
  EXPECT_THROW(blend_weights(*policy, *average, std::nan("")), std::invalid_argument);
  gnn::PolicyNet wider(gnn::ModelConfig{"cnn", 3, {1, 4, 16, 4}, "exact"});
  EXPECT_THROW(copy_weights(*policy, *wider), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::ppo
