// Exact symmetry of rot and mr, orientation dependence of cnn, the paper variant's mirror error.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <ATen/CPUGeneratorImpl.h>

#include "gnn/equivariance.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

// Orthogonal weights and random biases at a scale where the outputs are O(1).
PolicyNet make_net(const ModelConfig& config, std::uint64_t seed) {
  PolicyNet net(config);
  orthogonal_init(*net, seed);
  torch::NoGradGuard no_grad;
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  for (auto& p : net->named_parameters())
    if (p.key().find("bias") != std::string::npos) p.value().copy_(at::randn(p.value().sizes(), gen));
  net->action_weight.mul_(100);
  net->to(torch::kDouble);
  return net;
}

struct Worst {
  double rotation = 0, mirror = 0;
};

Worst worst_errors(PolicyNetImpl& net) {
  Worst w;
  for (const auto& e : testing::test_ensembles(24, 30, 11)) {
    const SymmetryErrors errors = check_equivariance(net, *e);
    EXPECT_LT(errors.logits[0] + errors.value[0], 1e-12);
    w.rotation = std::max(w.rotation, errors.max_rotation());
    w.mirror = std::max(w.mirror, errors.max_mirror());
  }
  return w;
}

TEST(Equivariance, RotIsRotationInvariant) {
  for (const int k : {3, 5}) {
    PolicyNet net = make_net({"rot", k, {1, 5, 4, 6}}, 1);
    EXPECT_LT(worst_errors(*net).rotation, 1e-10) << "k = " << k;
  }
}

TEST(Equivariance, MrIsRotationInvariantAndMirrorAlternating) {
  for (const int layers : {1, 2, 3}) {
    std::vector<std::int64_t> channels{1};
    for (int l = 0; l < layers; ++l) channels.push_back(4);
    channels.push_back(5);
    PolicyNet net = make_net({"mr", 5, channels}, 2);
    const Worst w = worst_errors(*net);
    EXPECT_LT(w.rotation, 1e-10) << layers << " layers";
    EXPECT_LT(w.mirror, 1e-10) << layers << " layers";
  }
}

// The runs are sorted longest first, so a rotation or mirror of the ensemble gives each cube the same
// inputs: the tied families stay exactly equivariant with them.
TEST(Equivariance, RunsKeepRotAndMrEquivariant) {
  ModelConfig rot{"rot", 3, {3, 5, 4, 6}};
  rot.runs = true;
  EXPECT_LT(worst_errors(*make_net(rot, 5)).rotation, 1e-10);
  ModelConfig mr{"mr", 5, {3, 4, 4, 5}};
  mr.runs = true;
  const Worst w = worst_errors(*make_net(mr, 6));
  EXPECT_LT(w.rotation, 1e-10);
  EXPECT_LT(w.mirror, 1e-10);
}

TEST(Equivariance, CnnSeesOrientation) {
  PolicyNet net = make_net({"cnn", 3, {1, 5, 4, 6}}, 3);
  const Worst w = worst_errors(*net);
  EXPECT_GT(w.rotation, 1e-3);
  EXPECT_GT(w.mirror, 1e-3);
}

TEST(Equivariance, PaperVariantBreaksMirrorSymmetryWithTwoFiveByFiveLayers) {
  PolicyNet one = make_net({"mr", 5, {1, 4, 5}, "paper"}, 4);
  EXPECT_LT(worst_errors(*one).mirror, 1e-10) << "one 5x5 layer: the paper's formula is still exact";
  PolicyNet two = make_net({"mr", 5, {1, 4, 4, 5}, "paper"}, 4);
  const Worst w = worst_errors(*two);
  EXPECT_LT(w.rotation, 1e-10);
  EXPECT_GT(w.mirror, 1e-3);
  std::cout << "paper variant, two 5x5 layers: max mirror error " << w.mirror << " (logits O(1))\n";
}

}  // namespace
}  // namespace cubeswarm::gnn
