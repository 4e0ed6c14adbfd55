#pragma once
// The message-passing gather: per output row and slot, the sum of a few input rows (autograd-capable).
#include <cstdint>
#include <vector>

#include <ATen/core/Tensor.h>

namespace cubeswarm::gnn {

/// Which input rows feed which output slot. Row r of the output has S slots; slot s sums the input rows
/// index[r, p] for positions p in [slot_start[s], slot_start[s+1]); an entry -1 means "no cube" (adds 0).
struct GatherTable {
  at::Tensor index;                       // [R, P] int32, entries in [-1, M)
  std::vector<std::int64_t> slot_start;   // [S + 1], slot_start[0] = 0, slot_start[S] = P
  std::int64_t input_rows = 0;            // M, the number of rows of h the table refers to
  std::int64_t num_slots() const { return std::int64_t(slot_start.size()) - 1; }
};

/// out[r, s*C + c] = Σ_{p in slot s} h[index[r, p], c]   (h: [M, C] float or double, out: [R, S*C]).
/// Differentiable in h: the backward scatters, grad_h[index[r, p], c] += grad_out[r, s*C + c].
/// Hand-written loops (rows in parallel forward, channel blocks in parallel backward): no [R, P, C]
/// intermediate as index_select + sum would allocate.
at::Tensor gather_sum(const at::Tensor& h, const GatherTable& table);

}  // namespace cubeswarm::gnn
