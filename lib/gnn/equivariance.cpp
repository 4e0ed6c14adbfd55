#include "gnn/equivariance.hpp"

#include <algorithm>
#include <stdexcept>
#include <memory>
#include <vector>

#include <torch/torch.h>

#include "gnn/policy_net.hpp"

namespace cubeswarm::gnn {

double SymmetryErrors::max_rotation() const {
  double m = 0;
  for (int s = 1; s < 4; ++s) m = std::max({m, logits[s], value[s]});
  return m;
}

double SymmetryErrors::max_mirror() const {
  double m = 0;
  for (int s = 4; s < graph::kNumSymmetries; ++s) m = std::max({m, logits[s], value[s]});
  return m;
}

SymmetryErrors check_equivariance(PolicyNetImpl& net, const graph::Ensemble& ensemble) {
  torch::NoGradGuard no_grad;
  std::vector<graph::Ensemble> images;
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    std::vector<graph::Cell> cells;
    for (const graph::Cell c : ensemble.positions()) cells.push_back(graph::apply_symmetry(s, c));
    images.emplace_back(cells);
  }
  std::vector<const graph::Ensemble*> views;
  for (const graph::Ensemble& e : images) views.push_back(&e);
  const PolicyOutput out = net.forward(make_batch(views, net.config().kernel));
  const std::int64_t n = ensemble.size();
  const torch::Tensor base = out.logits.slice(0, 0, n);
  SymmetryErrors errors;
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    const torch::Tensor expected = graph::is_mirror(s) ? base.flip({1}) : base;
    errors.logits[s] = (out.logits.slice(0, s * n, (s + 1) * n) - expected).abs().max().item<double>();
    errors.value[s] = (out.value[s] - out.value[0]).abs().item<double>();
  }
  return errors;
}

}  // namespace cubeswarm::gnn

namespace cubeswarm::gnn {

std::vector<double> check_feature_equivariance(const std::vector<StencilConv>& layers, const graph::Ensemble& ensemble,
                                               const graph::Lattice& lattice) {
  if (layers.empty()) throw std::invalid_argument("check_feature_equivariance: no layers");
  torch::NoGradGuard no_grad;
  std::vector<graph::Ensemble> images;
  for (int s = 0; s < lattice.num_symmetries(); ++s) {
    std::vector<graph::Cell> cells;
    for (const graph::Cell c : ensemble.positions()) cells.push_back(lattice.apply(s, c));
    images.emplace_back(cells);
  }
  std::vector<const graph::Ensemble*> views;
  for (const graph::Ensemble& e : images) views.push_back(&e);
  int kernel = 1;
  for (const StencilConv& layer : layers) kernel = std::max(kernel, layer->spec().kernel);
  const torch::Tensor h = extract_features(layers, make_batch(views, kernel, lattice), layers.front()->weight.options());
  const std::int64_t n = ensemble.size(), images_count = lattice.num_symmetries();
  const bool two_blocks = layers.back()->spec().output_blocks() == 2;
  // Rows [x of all images; y of all images] for two blocks: view as [blocks, images, n, C].
  const torch::Tensor blocks = h.view({two_blocks ? 2 : 1, images_count, n, -1});
  const torch::Tensor base = blocks.select(1, 0);
  std::vector<double> errors;
  for (int s = 0; s < lattice.num_symmetries(); ++s) {
    const torch::Tensor expected = lattice.is_reflection(s) && two_blocks ? base.flip({0}) : base;
    errors.push_back((blocks.select(1, s) - expected).abs().max().item<double>());
  }
  return errors;
}

}  // namespace cubeswarm::gnn
