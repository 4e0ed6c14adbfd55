#include "gnn/stencil_conv.hpp"

#include <stdexcept>
#include <string>

#include <torch/torch.h>


namespace cubeswarm::gnn {

int LayerSpec::input_blocks() const {
  return tying == Tying::kMirrorPair || tying == Tying::kMirrorPairPaper ? 2 : 1;
}
int LayerSpec::output_blocks() const { return tying == Tying::kNone || tying == Tying::kRotation ? 1 : 2; }
OffsetOrbits LayerSpec::groups() const {
  return tying == Tying::kNone ? singleton_groups(kernel, *lattice) : offset_orbits(kernel, *lattice);
}

GatherTable make_gather_table(const LayerSpec& spec, const GraphBatch& batch) {
  if (spec.kernel > batch.kernel)
    throw std::invalid_argument("a " + std::to_string(spec.kernel) + "x" + std::to_string(spec.kernel) +
                                " layer needs a batch built with kernel >= " + std::to_string(spec.kernel) +
                                ", got " + std::to_string(batch.kernel));
  if (spec.lattice->dimension() != batch.dimension)
    throw std::invalid_argument("a layer on the " + spec.lattice->name() + " lattice needs a batch of that lattice, got a " +
                                std::to_string(batch.dimension) + "D one");
  const graph::Lattice& lattice = *spec.lattice;
  const OffsetOrbits groups = spec.groups();
  const int k = spec.kernel, blocks_in = spec.input_blocks(), blocks_out = spec.output_blocks();
  const std::int64_t n = batch.num_nodes(), width = batch.neighbours.size(1);
  // Column of the batch's neighbour index holding each layer offset (the batch may have a wider stencil).
  std::vector<std::int64_t> column(lattice.stencil_width(k));
  for (int o = 0; o < int(column.size()); ++o) column[o] = lattice.stencil_index(batch.kernel, lattice.stencil_offset(k, o));

  GatherTable table;
  table.input_rows = blocks_in * n;
  table.slot_start.assign(1, 0);
  for (int t = 0; t < groups.num_orbits(); ++t)
    for (int s = 0; s < blocks_in; ++s) table.slot_start.push_back(table.slot_start.back() + std::int64_t(groups.members[t].size()));
  const std::int64_t positions = table.slot_start.back();
  table.index = at::empty({blocks_out * n, positions}, at::kInt);
  std::int32_t* out = table.index.data_ptr<std::int32_t>();
  const std::int64_t* nb = batch.neighbours.data_ptr<std::int64_t>();
  for (int b = 0; b < blocks_out; ++b) {
    // Output block y (b = 1) sees the mirror image: mirrored offsets (except the paper's pair formula)
    // and, for pair layers, the input blocks swapped.
    const bool mirrored = b == 1 && spec.tying != Tying::kMirrorPairPaper;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t* row = nb + i * width;
      for (int t = 0; t < groups.num_orbits(); ++t)
        for (int s = 0; s < blocks_in; ++s) {
          const std::int64_t source_block = b == 0 ? s : blocks_in - 1 - s;
          for (const int o : groups.members[t]) {
            const std::int64_t j = row[column[mirrored ? groups.mirror_offset[o] : o]];
            *out++ = j == n ? -1 : std::int32_t(source_block * n + j);
          }
        }
    }
  }
  return table;
}

StencilConvImpl::StencilConvImpl(const LayerSpec& spec) : spec_(spec) {
  const OffsetOrbits groups = spec.groups();
  orbit_of_offset_.assign(groups.orbit_of_offset.begin(), groups.orbit_of_offset.end());
  weight = register_parameter(
      "weight", torch::zeros({groups.num_orbits() * spec.input_blocks() * spec.in_channels, spec.out_channels}));
  bias = register_parameter("bias", torch::zeros({spec.out_channels}));
}

bool StencilConvImpl::plain_matmul() const {
  return spec_.kernel == 1 && spec_.input_blocks() == 1 && spec_.output_blocks() == 1;
}

torch::Tensor StencilConvImpl::forward(const torch::Tensor& h, const GatherTable& table) const {
  const double scale = spec_.input_blocks() == 2 ? 0.5 : 1.0;
  if (plain_matmul()) return torch::addmm(bias, h, weight);
  return torch::addmm(bias, gather_sum(h, table), weight, 1.0, scale);
}

std::vector<torch::Tensor> StencilConvImpl::kernels() const {
  const std::int64_t k = spec_.kernel, blocks = spec_.input_blocks();
  const torch::Tensor per_orbit = weight.view({-1, blocks, spec_.in_channels, spec_.out_channels});
  const torch::Tensor expand = torch::tensor(orbit_of_offset_, torch::kLong);
  std::vector<std::int64_t> shape = {spec_.out_channels, spec_.in_channels};
  for (int d = 0; d < spec_.lattice->dimension(); ++d) shape.push_back(k);
  std::vector<torch::Tensor> result;
  for (std::int64_t s = 0; s < blocks; ++s)
    result.push_back(per_orbit.select(1, s).index_select(0, expand).permute({2, 1, 0}).reshape(shape));
  return result;
}

}  // namespace cubeswarm::gnn
