#include "gnn/gather_sum.hpp"

#include <algorithm>
#include <stdexcept>

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <torch/csrc/autograd/custom_function.h>

namespace cubeswarm::gnn {
namespace {

// Work below this many scalar additions per task is not worth a thread hand-off.
constexpr std::int64_t kGrainAdds = 1 << 15;

struct TableView {
  const std::int32_t* index;
  const std::int64_t* slot_start;
  std::int64_t rows, positions, slots;
};

template <typename T>
void gather_rows(const TableView& t, const T* h, std::int64_t channels, T* out) {
  const std::int64_t grain = std::max<std::int64_t>(1, kGrainAdds / std::max<std::int64_t>(1, t.positions * channels));
  at::parallel_for(0, t.rows, grain, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t r = begin; r < end; ++r) {
      const std::int32_t* row_index = t.index + r * t.positions;
      T* out_row = out + r * t.slots * channels;
      for (std::int64_t s = 0; s < t.slots; ++s) {
        T* dst = out_row + s * channels;
        bool written = false;
        for (std::int64_t p = t.slot_start[s]; p < t.slot_start[s + 1]; ++p) {
          const std::int32_t src = row_index[p];
          if (src < 0) continue;
          const T* in = h + std::int64_t(src) * channels;
          if (written) {
            for (std::int64_t c = 0; c < channels; ++c) dst[c] += in[c];
          } else {
            std::copy(in, in + channels, dst);
            written = true;
          }
        }
        if (!written) std::fill(dst, dst + channels, T(0));
      }
    }
  });
}

// Threads own disjoint channel ranges, so the scatter needs no atomics.
template <typename T>
void scatter_rows(const TableView& t, const T* grad_out, std::int64_t channels, T* grad_h) {
  const std::int64_t grain = std::max<std::int64_t>(8, kGrainAdds / std::max<std::int64_t>(1, t.rows * t.positions));
  at::parallel_for(0, channels, grain, [&](std::int64_t c0, std::int64_t c1) {
    for (std::int64_t r = 0; r < t.rows; ++r) {
      const std::int32_t* row_index = t.index + r * t.positions;
      const T* g_row = grad_out + r * t.slots * channels;
      for (std::int64_t s = 0; s < t.slots; ++s) {
        const T* g = g_row + s * channels;
        for (std::int64_t p = t.slot_start[s]; p < t.slot_start[s + 1]; ++p) {
          const std::int32_t dst = row_index[p];
          if (dst < 0) continue;
          T* out = grad_h + std::int64_t(dst) * channels;
          for (std::int64_t c = c0; c < c1; ++c) out[c] += g[c];
        }
      }
    }
  });
}

TableView view_of(const at::Tensor& index, const at::Tensor& slot_start) {
  return {index.data_ptr<std::int32_t>(), slot_start.data_ptr<std::int64_t>(), index.size(0), index.size(1),
          slot_start.numel() - 1};
}

class GatherSumFunction : public torch::autograd::Function<GatherSumFunction> {
 public:
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, const at::Tensor& h, const at::Tensor& index,
                            const at::Tensor& slot_start) {
    ctx->save_for_backward({index, slot_start});
    ctx->saved_data["input_rows"] = h.size(0);
    const at::Tensor input = h.contiguous();
    const TableView t = view_of(index, slot_start);
    const std::int64_t channels = input.size(1);
    at::Tensor out = at::empty({t.rows, t.slots * channels}, input.options());
    AT_DISPATCH_FLOATING_TYPES(input.scalar_type(), "gather_sum", [&] {
      gather_rows<scalar_t>(t, input.data_ptr<scalar_t>(), channels, out.data_ptr<scalar_t>());
    });
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const TableView t = view_of(saved[0], saved[1]);
    const at::Tensor grad_out = grads[0].contiguous();
    const std::int64_t channels = grad_out.size(1) / std::max<std::int64_t>(1, t.slots);
    at::Tensor grad_h = at::zeros({ctx->saved_data["input_rows"].toInt(), channels}, grad_out.options());
    AT_DISPATCH_FLOATING_TYPES(grad_out.scalar_type(), "gather_sum_backward", [&] {
      scatter_rows<scalar_t>(t, grad_out.data_ptr<scalar_t>(), channels, grad_h.data_ptr<scalar_t>());
    });
    return {grad_h, at::Tensor(), at::Tensor()};
  }
};

}  // namespace

at::Tensor gather_sum(const at::Tensor& h, const GatherTable& table) {
  if (h.dim() != 2 || h.size(0) != table.input_rows)
    throw std::invalid_argument("gather_sum: input must be [" + std::to_string(table.input_rows) + ", C]");
  const at::Tensor slot_start = at::tensor(table.slot_start, at::kLong);
  return GatherSumFunction::apply(h, table.index, slot_start);
}

}  // namespace cubeswarm::gnn
