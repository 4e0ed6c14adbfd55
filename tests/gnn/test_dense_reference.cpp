// The graph path equals the dense conv2d reference: outputs and gradients, every family and tying.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gnn/dense_reference.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "gnn/shapes.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <random>

namespace cubeswarm::gnn {
namespace {

struct Arch {
  std::string family;
  int kernel;
  std::string variant;
};
void PrintTo(const Arch& a, std::ostream* os) { *os << a.family << " " << a.kernel << "x" << a.kernel << " " << a.variant; }

std::vector<std::int64_t> small_channels(int kxk_layers) {
  std::vector<std::int64_t> channels{1};
  for (int l = 0; l < kxk_layers; ++l) channels.push_back(3 + l % 2);
  channels.push_back(4);
  return channels;
}

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

// Random biases too, so that the masking of empty cells is exercised (a zero bias would hide it).
void randomise_biases(PolicyNetImpl& net, std::uint64_t seed) {
  torch::NoGradGuard no_grad;
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  for (auto& p : net.named_parameters())
    if (p.key().find("bias") != std::string::npos) p.value().copy_(at::randn(p.value().sizes(), gen, p.value().options()));
}

// Random weights for a scalar touching every output, so gradients see each logit and value.
struct Probe {
  torch::Tensor logits, value;
  Probe(const PolicyOutput& like, std::uint64_t seed) {
    at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
    const auto opts = like.logits.options().requires_grad(false);
    logits = at::randn(like.logits.sizes(), gen, opts);
    value = at::randn(like.value.sizes(), gen, opts);
  }
};

struct Comparison {
  double output = 0, gradient = 0;  // max error relative to the largest reference magnitude
};

std::vector<torch::Tensor> gradients(PolicyNetImpl& net) {
  std::vector<torch::Tensor> grads;
  for (const auto& p : net.parameters()) grads.push_back(p.grad().clone());
  return grads;
}

Comparison compare_paths(PolicyNetImpl& net, const std::vector<const graph::Ensemble*>& ensembles,
                         const CubeMemory& memory = {}) {
  const GraphBatch batch = make_batch(ensembles, net.config().kernel, graph::Lattice::square(), memory);
  const PolicyOutput graph_out = net.forward(batch);
  const Probe probe(graph_out, 5);
  net.zero_grad();
  ((graph_out.logits * probe.logits).sum() + (graph_out.value * probe.value).sum()).backward();
  const std::vector<torch::Tensor> graph_grads = gradients(net);

  // One ensemble per dense run: a batch would pad every image to the largest bounding box.
  net.zero_grad();
  std::vector<torch::Tensor> dense_logits, dense_values;
  for (std::size_t g = 0; g < ensembles.size(); ++g) {
    const PolicyOutput out = dense_forward(net, {ensembles[g]}, {}, memory.empty() ? CubeMemory{} : CubeMemory{memory[g]});
    const auto rows = probe.logits.slice(0, batch.graph_offsets[g], batch.graph_offsets[g + 1]);
    ((out.logits * rows).sum() + (out.value * probe.value[g]).sum()).backward();
    dense_logits.push_back(out.logits.detach());
    dense_values.push_back(out.value.detach());
  }
  const torch::Tensor logits = torch::cat(dense_logits), value = torch::cat(dense_values);
  const std::vector<torch::Tensor> dense_grads = gradients(net);
  Comparison c;
  c.output = std::max(max_abs(graph_out.logits - logits) / max_abs(logits),
                      max_abs(graph_out.value - value) / max_abs(value));
  for (std::size_t i = 0; i < dense_grads.size(); ++i)
    c.gradient = std::max(c.gradient, max_abs(graph_grads[i] - dense_grads[i]) / std::max(max_abs(dense_grads[i]), 1e-300));
  return c;
}

class GraphEqualsDense : public ::testing::TestWithParam<Arch> {};

TEST_P(GraphEqualsDense, OutputsAndGradientsOnRandomEnsembles) {
  const Arch arch = GetParam();
  const auto ensembles = testing::test_ensembles(210, 60, 17);
  const auto views = testing::pointers(ensembles);
  for (int layers = 1; layers <= 4; ++layers) {
    SCOPED_TRACE("kxk layers " + std::to_string(layers));
    PolicyNet net(ModelConfig{arch.family, arch.kernel, small_channels(layers), arch.variant});
    orthogonal_init(*net, 100 + layers);
    randomise_biases(*net, 200 + layers);
    net->to(torch::kDouble);
    const Comparison in_double = compare_paths(*net, views);
    EXPECT_LT(in_double.output, 1e-10);
    EXPECT_LT(in_double.gradient, 1e-10);
    net->to(torch::kFloat);
    const Comparison in_float = compare_paths(*net, views);
    EXPECT_LT(in_float.output, 1e-5);
    // The double comparison above checks the formula. In float, the two paths sum each gradient over the
    // 60 ensembles and up to 512 channels in different orders, and the rounding depends on the CPU's
    // kernels: up to 6.7e-5 relative (1.5e-5 at one layer) on the Sapphire Rapids machines of
    // 2026-12-14, under 1e-5 on the earlier ones.
    EXPECT_LT(in_float.gradient, 2e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, GraphEqualsDense,
                         ::testing::Values(Arch{"cnn", 3, "exact"}, Arch{"rot", 3, "exact"}, Arch{"cnn", 5, "exact"},
                                           Arch{"rot", 5, "exact"}, Arch{"mr", 5, "exact"}, Arch{"mr", 5, "paper"}),
                         [](const auto& info) { return info.param.family + std::to_string(info.param.kernel) + info.param.variant; });

// A network with memory reads [1, moved] per cube; the dense reference reads the moved flags as a
// second image. The two agree, and the flags change the outputs.
TEST_P(GraphEqualsDense, WithTheCubesMemory) {
  const Arch arch = GetParam();
  const auto ensembles = testing::test_ensembles(211, 30, 17);
  const auto views = testing::pointers(ensembles);
  std::mt19937_64 rng(3);
  std::vector<std::vector<std::uint8_t>> flags;
  CubeMemory memory;
  for (const graph::Ensemble* e : views) {
    flags.emplace_back(std::size_t(e->size()));
    for (std::uint8_t& f : flags.back()) f = std::uint8_t(rng() % 2);
    memory.push_back(flags.back().data());
  }
  std::vector<std::int64_t> channels = small_channels(2);
  channels.front() = 2;
  ModelConfig config{arch.family, arch.kernel, channels, arch.variant};
  config.memory = "moved";
  PolicyNet net(config);
  orthogonal_init(*net, 101);
  randomise_biases(*net, 201);
  net->to(torch::kDouble);
  const Comparison c = compare_paths(*net, views, memory);
  EXPECT_LT(c.output, 1e-10);
  EXPECT_LT(c.gradient, 1e-10);
  torch::NoGradGuard no_grad;
  const PolicyOutput with = net->forward(make_batch(views, arch.kernel, graph::Lattice::square(), memory));
  std::vector<std::vector<std::uint8_t>> none(flags.size());
  CubeMemory none_memory;
  for (std::size_t g = 0; g < flags.size(); ++g) none[g].assign(flags[g].size(), 0), none_memory.push_back(none[g].data());
  const PolicyOutput without = net->forward(make_batch(views, arch.kernel, graph::Lattice::square(), none_memory));
  EXPECT_GT(max_abs(with.logits - without.logits), 1e-3) << "the memory input is read";
  EXPECT_THROW(net->forward(make_batch(views, arch.kernel)), std::invalid_argument);
  EXPECT_THROW(dense_forward(*net, views), std::invalid_argument);
}

// A network that reads runs gets them from the graph (graph::straight_runs) on one path and counts them
// on the image on the other. The two agree, with and without memory, and the runs tell apart the tips
// of a long and a short line that look alike within the network's radius.
TEST_P(GraphEqualsDense, WithTheStraightRuns) {
  const Arch arch = GetParam();
  const auto ensembles = testing::test_ensembles(212, 30, 17);
  const auto views = testing::pointers(ensembles);
  for (const bool memory : {false, true}) {
    SCOPED_TRACE(memory ? "with memory" : "without memory");
    std::vector<std::int64_t> channels = small_channels(2);
    ModelConfig config{arch.family, arch.kernel, channels, arch.variant};
    config.runs = true;
    if (memory) config.memory = "moved";
    config.channels.front() = config.input_channels();
    PolicyNet net(config);
    orthogonal_init(*net, 102);
    randomise_biases(*net, 202);
    net->to(torch::kDouble);
    std::vector<std::vector<std::uint8_t>> flags;
    CubeMemory cube_memory;
    for (const graph::Ensemble* e : views) {
      flags.emplace_back(std::size_t(e->size()));
      for (std::size_t i = 0; i < flags.back().size(); ++i) flags.back()[i] = std::uint8_t(i % 3 == 0);
      if (memory) cube_memory.push_back(flags.back().data());
    }
    const Comparison c = compare_paths(*net, views, cube_memory);
    EXPECT_LT(c.output, 1e-10);
    EXPECT_LT(c.gradient, 1e-10);
  }
  // Two lines with a 2×2 block at the west end, the second with a column of 20 cubes on the block: their
  // east tips see the same within radius 4, but the first tip's line holds 14 of 16 cubes, the second's 7 of 29.
  auto line_with_block = [](int length, int column) {
    std::vector<graph::Cell> cells{{-2, 0}, {-1, 0}, {-2, 1}, {-1, 1}};
    for (int x = 0; x < length; ++x) cells.push_back({x, 0});
    for (int y = 2; y < 2 + column; ++y) cells.push_back({-2, y});
    return graph::Ensemble(cells);
  };
  const graph::Ensemble long_line = line_with_block(12, 0), short_line = line_with_block(5, 20);
  const std::vector<const graph::Ensemble*> lines{&long_line, &short_line};
  const std::int64_t long_tip = long_line.size() - 1, short_tip = long_line.size() + 4 + 5 - 1;
  torch::NoGradGuard no_grad;
  const ModelConfig stateless{arch.family, arch.kernel, small_channels(2), arch.variant};
  ModelConfig reading = stateless;
  reading.runs = true;
  reading.channels.front() = reading.input_channels();
  for (const ModelConfig& config : {stateless, reading}) {
    PolicyNet net(config);
    orthogonal_init(*net, 103);
    randomise_biases(*net, 203);
    const GraphBatch batch = make_batch(lines, arch.kernel);
    const torch::Tensor h = extract_features(net->layers(), batch, net->action_weight.options(), config.inputs());
    const int rows = net->mirror_blocks() ? 2 : 1;  // mr: the x and y blocks, rows [x; y]
    for (int block = 0; block < rows; ++block) {
      const std::int64_t at = block * batch.num_nodes();
      const double differ = max_abs(h[at + long_tip] - h[at + short_tip]);
      if (config.runs) EXPECT_GT(differ, 1e-3) << "the runs tell the tips apart";
      else EXPECT_LT(differ, 1e-6) << "without runs the tips look alike";
    }
  }
}

TEST(DenseReference, FixedGridEqualsBoundingBox) {
  const auto ensembles = testing::test_ensembles(12, 9, 3);
  const auto views = testing::pointers(ensembles);
  PolicyNet net(ModelConfig{"mr", 5, {1, 3, 4, 2}});
  orthogonal_init(*net, 1);
  randomise_biases(*net, 2);
  net->to(torch::kDouble);
  const PolicyOutput box = dense_forward(*net, views);
  const PolicyOutput fixed = dense_forward(*net, views, DenseGrid{19});
  EXPECT_LT(max_abs(box.logits - fixed.logits), 1e-12);
  EXPECT_LT(max_abs(box.value - fixed.value), 1e-12);
  EXPECT_THROW(dense_forward(*net, views, DenseGrid{2}), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::gnn
