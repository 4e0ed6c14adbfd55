#include "ppo/flops.hpp"

#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {

double forward_flops(const gnn::PolicyNetImpl& net, std::int64_t num_nodes) {
  double flops = 0;
  std::int64_t width = 0;
  for (const gnn::StencilConv& layer : net.layers()) {
    const gnn::LayerSpec& spec = layer->spec();
    const std::int64_t rows = spec.output_blocks() * num_nodes;
    const std::int64_t cols = (layer->plain_matmul() ? 1 : spec.groups().num_orbits()) * spec.input_blocks() *
                              spec.in_channels;
    flops += 2.0 * double(rows) * double(cols) * double(spec.out_channels);
    width = spec.output_blocks() * spec.out_channels;
  }
  return flops + 2.0 * double(num_nodes) * double(width) * 3;  // action (2 outputs) and value heads
}

}  // namespace cubeswarm::ppo
