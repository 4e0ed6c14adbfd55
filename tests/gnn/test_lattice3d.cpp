// The cubic lattice in the network: k×k×k layers derived from the lattice description equal the dense
// conv3d reference (1e-5 relative, float), rotation-tied layers are exactly invariant under the 24
// rotations of the cube and mirror-alternating ones exactly equivariant under all 48 symmetries, and the
// whole cnn policy for pivot3d agrees with its dense form.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <ATen/CPUGeneratorImpl.h>

#include "env/initial.hpp"
#include "gnn/dense_reference.hpp"
#include "gnn/equivariance.hpp"
#include "gnn/offset_orbits.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::gnn {
namespace {

const graph::Lattice& cube = graph::Lattice::cubic();

std::vector<graph::Ensemble> random_polycubes(int count, int n, std::uint64_t seed) {
  env::Rng rng(seed);
  std::vector<graph::Ensemble> out;
  for (int i = 0; i < count; ++i) out.emplace_back(env::random_growth_cells(n, rng, cube));
  return out;
}

std::vector<const graph::Ensemble*> views(const std::vector<graph::Ensemble>& ensembles) {
  std::vector<const graph::Ensemble*> v;
  for (const graph::Ensemble& e : ensembles) v.push_back(&e);
  return v;
}

// Layers of the given tyings with random weights and biases.
std::vector<StencilConv> random_layers(const std::vector<LayerSpec>& specs, std::uint64_t seed, torch::Dtype dtype) {
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  torch::NoGradGuard no_grad;
  std::vector<StencilConv> layers;
  for (const LayerSpec& spec : specs) {
    StencilConv layer(spec);
    layer->to(dtype);
    layer->weight.copy_(at::randn(layer->weight.sizes(), gen, layer->weight.options()) * 0.5);
    layer->bias.copy_(at::randn(layer->bias.sizes(), gen, layer->bias.options()) * 0.5);
    layers.push_back(layer);
  }
  return layers;
}

// Graph features with the mr blocks side by side per cube ([N, 2C]), as dense_features returns them.
torch::Tensor per_cube(const torch::Tensor& h, const std::vector<StencilConv>& layers, std::int64_t n) {
  if (layers.back()->spec().output_blocks() == 1) return h;
  return torch::cat({h.slice(0, 0, n), h.slice(0, n)}, 1);
}

double relative_gap(const std::vector<StencilConv>& layers, const std::vector<graph::Ensemble>& ensembles) {
  torch::NoGradGuard no_grad;
  int kernel = 1;
  for (const StencilConv& l : layers) kernel = std::max(kernel, l->spec().kernel);
  const GraphBatch batch = make_batch(views(ensembles), kernel, cube);
  const torch::Tensor graph = per_cube(extract_features(layers, batch, layers[0]->weight.options()), layers, batch.num_nodes());
  std::vector<DenseLayer> dense;
  for (const StencilConv& l : layers) dense.push_back(dense_layer(*l));
  const torch::Tensor reference = dense_features(dense, "exact", 3, views(ensembles));
  return (graph - reference).abs().max().item<double>() / reference.abs().max().item<double>();
}

LayerSpec spec(Tying tying, int kernel, std::int64_t in, std::int64_t out) { return {tying, kernel, in, out, &cube}; }

TEST(Lattice3d, OffsetOrbitsOfTheCube) {
  EXPECT_EQ(offset_orbits(3, cube).num_orbits(), 4);  // centre, faces, edges, corners
  EXPECT_EQ(offset_orbits(5, cube).num_orbits(), 10);
  EXPECT_EQ(offset_orbits(7, cube).num_orbits(), 21);
  EXPECT_TRUE(offset_orbits(3, cube).mirror_symmetric());
  EXPECT_TRUE(offset_orbits(5, cube).mirror_symmetric());  // no offset with three different non-zero |d|
  EXPECT_FALSE(offset_orbits(7, cube).mirror_symmetric());  // (1, 2, 3) and its mirror image
  const OffsetOrbits k3 = offset_orbits(3, cube);
  std::vector<std::size_t> sizes;
  for (const auto& m : k3.members) sizes.push_back(m.size());
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 6, 8, 12}));
}

TEST(Lattice3d, LayersEqualTheDenseConv3dReference) {
  const std::vector<graph::Ensemble> ensembles = random_polycubes(4, 9, 1);
  const std::vector<std::vector<LayerSpec>> stacks = {
      {spec(Tying::kNone, 3, 1, 4), spec(Tying::kNone, 3, 4, 5), spec(Tying::kNone, 1, 5, 3)},
      {spec(Tying::kRotation, 3, 1, 4), spec(Tying::kRotation, 3, 4, 5), spec(Tying::kRotation, 1, 5, 3)},
      {spec(Tying::kMirrorSplit, 7, 1, 3), spec(Tying::kMirrorPair, 7, 3, 4), spec(Tying::kMirrorPair, 1, 4, 2)},
  };
  for (std::size_t k = 0; k < stacks.size(); ++k)
    EXPECT_LE(relative_gap(random_layers(stacks[k], 10 + k, torch::kFloat), ensembles), 1e-5) << "stack " << k;
}

TEST(Lattice3d, RotationTyingIsInvariantUnderThe24Rotations) {
  const std::vector<graph::Ensemble> ensembles = random_polycubes(3, 10, 2);
  const std::vector<StencilConv> rot =
      random_layers({spec(Tying::kRotation, 3, 1, 4), spec(Tying::kRotation, 3, 4, 4), spec(Tying::kRotation, 1, 4, 3)}, 3, torch::kDouble);
  const std::vector<StencilConv> untied =
      random_layers({spec(Tying::kNone, 3, 1, 4), spec(Tying::kNone, 3, 4, 4), spec(Tying::kNone, 1, 4, 3)}, 3, torch::kDouble);
  for (const graph::Ensemble& e : ensembles) {
    const std::vector<double> tied = check_feature_equivariance(rot, e, cube), free = check_feature_equivariance(untied, e, cube);
    double worst_tied = 0, worst_free = 0;
    for (int s = 0; s < cube.num_rotations(); ++s) worst_tied = std::max(worst_tied, tied[s]), worst_free = std::max(worst_free, free[s]);
    EXPECT_LT(worst_tied, 1e-12);
    EXPECT_GT(worst_free, 1e-3);  // the check sees a network that is not invariant
  }
}

TEST(Lattice3d, MirrorAlternatingLayersAreEquivariantUnderAll48) {
  const std::vector<graph::Ensemble> ensembles = random_polycubes(3, 20, 4);
  const std::vector<StencilConv> mr = random_layers(
      {spec(Tying::kMirrorSplit, 7, 1, 3), spec(Tying::kMirrorPair, 7, 3, 3), spec(Tying::kMirrorPair, 1, 3, 2)}, 5, torch::kDouble);
  for (const graph::Ensemble& e : ensembles) {
    const std::vector<double> errors = check_feature_equivariance(mr, e, cube);
    ASSERT_EQ(errors.size(), 48u);
    for (int s = 0; s < 48; ++s) EXPECT_LT(errors[s], 1e-12) << "symmetry " << s;
  }
  // The x and y blocks really differ (a chiral ensemble), so the exchange under reflections is seen.
  const GraphBatch batch = make_batch({&ensembles[0]}, 7, cube);
  const torch::Tensor h = extract_features(mr, batch, mr[0]->weight.options());
  EXPECT_GT((h.slice(0, 0, ensembles[0].size()) - h.slice(0, ensembles[0].size())).abs().max().item<double>(), 1e-6);
}

TEST(Lattice3d, Pivot3dPolicyEqualsItsDenseFormAndCountsItsParameters) {
  ModelConfig config;
  config.family = "cnn";
  config.kernel = 3;
  config.channels = {1, 8, 16, 4};
  config.swarm = "pivot3d";
  config.actions = 6;
  config.dimension = 3;
  PolicyNet net(config);
  orthogonal_init(*net, 7);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->named_parameters())
      if (p.key().find("bias") != std::string::npos) p.value().normal_(0, 0.5);
  }
  // cnn: one [C_in, C_out] matrix per offset of the 3×3×3 stencil, then the 1×1 layer and the heads.
  EXPECT_EQ(net->parameter_count(), (27 * 1 * 8 + 8) + (27 * 8 * 16 + 16) + (16 * 4 + 4) + (4 * 6 + 6) + (4 + 1));
  const std::vector<graph::Ensemble> ensembles = random_polycubes(5, 8, 6);
  torch::NoGradGuard no_grad;
  const PolicyOutput graph_out = net->forward(make_batch(views(ensembles), 3, cube));
  const PolicyOutput dense_out = dense_forward(*net, views(ensembles));
  ASSERT_EQ(graph_out.logits.size(1), 6);
  EXPECT_LE((graph_out.logits - dense_out.logits).abs().max().item<double>() / dense_out.logits.abs().max().item<double>(), 1e-5);
  EXPECT_LE((graph_out.value - dense_out.value).abs().max().item<double>() / dense_out.value.abs().max().item<double>(), 1e-5);
  // rot and mr tie the head to pivot2d's actions: refused for the 3D swarm, with the reason.
  config.family = "rot";
  EXPECT_THROW(config.validate(), std::invalid_argument);
  // The model config records its lattice.
  config.family = "cnn";
  EXPECT_EQ(ModelConfig::from_json(config.to_json()).dimension, 3);
  EXPECT_EQ(config.to_json()["dimension"], 3);
  // With runs (three inputs more: the runs along x, y and z, longest first, over N) the two still agree,
  // the dense reference counting them on the voxel grid.
  config.runs = true;
  config.channels.front() = 4;
  PolicyNet with_runs(config);
  orthogonal_init(*with_runs, 8);
  const PolicyOutput graph_runs = with_runs->forward(make_batch(views(ensembles), 3, cube));
  const PolicyOutput dense_runs = dense_forward(*with_runs, views(ensembles));
  EXPECT_LE((graph_runs.logits - dense_runs.logits).abs().max().item<double>() / dense_runs.logits.abs().max().item<double>(), 1e-5);
  EXPECT_LE((graph_runs.value - dense_runs.value).abs().max().item<double>() / dense_runs.value.abs().max().item<double>(), 1e-5);
}

}  // namespace
}  // namespace cubeswarm::gnn
