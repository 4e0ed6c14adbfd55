#include "gnn/mirror.hpp"

#include <stdexcept>

#include <torch/torch.h>

namespace cubeswarm::gnn {

PolicyNet mirrored(const PolicyNetImpl& net) {
  const ModelConfig& config = net.config();
  if (config.family == "mr")
    throw std::invalid_argument("mirrored: mr networks are tied to mirrors already; only cnn and rot are mirrored");
  if (config.swarm != "pivot2d" || config.dimension != 2)
    throw std::invalid_argument("mirrored: pivot2d networks on the square lattice only, got " + config.swarm);
  torch::NoGradGuard no_grad;
  PolicyNet image(config);
  for (std::size_t l = 0; l < net.layers().size(); ++l) {
    const StencilConv& from = net.layers()[l];
    const StencilConv& to = image->layers()[l];
    const OffsetOrbits groups = from->spec().groups();
    const std::int64_t inputs = from->spec().in_channels;
    for (int t = 0; t < groups.num_orbits(); ++t)
      to->weight.slice(0, t * inputs, (t + 1) * inputs)
          .copy_(from->weight.slice(0, groups.mirror_orbit[t] * inputs, (groups.mirror_orbit[t] + 1) * inputs));
    to->bias.copy_(from->bias);
  }
  image->action_weight.copy_(net.action_weight.flip({1}));
  image->action_bias.copy_(net.action_bias.flip({0}));
  image->value_weight.copy_(net.value_weight);
  image->value_bias.copy_(net.value_bias);
  return image;
}

}  // namespace cubeswarm::gnn
