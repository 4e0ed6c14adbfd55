#pragma once
// One categorical distribution per ensemble over its K·N actions (K per cube), illegal actions masked out (SPEC §6).
#include <cstdint>
#include <optional>

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include "gnn/graph_batch.hpp"

namespace cubeswarm::gnn {

/// Graph g's actions are a = K·i + d for its local cube i and the cube's action d (pivot2d: 0 = ccw, 1 = cw),
/// i.e. its rows of logits [num_nodes, K] flattened. With all graphs of equal size this is a view [B, K·N]; otherwise the
/// rows are padded to the largest graph, padding masked. Masked logits become -inf before log_softmax:
///   log p_g(a) = l_a - log Σ_{legal b} exp(l_b)   (legal a),   -inf (masked a)
///   H_g = -Σ_{legal a} p_g(a) log p_g(a)          (masked actions contribute exactly 0, no NaN, also in
///                                                  the gradient)
class MaskedCategorical {
 public:
  /// `mask`: bool or uint8 [num_nodes * K] (or [num_nodes, K]), true = legal. Throws std::invalid_argument
  /// naming the first graph without a legal action, or on shape mismatch.
  MaskedCategorical(const at::Tensor& logits, const at::Tensor& mask, const GraphBatch& batch);

  at::Tensor log_prob(const at::Tensor& actions) const;  // actions [B] int64 local index -> [B]
  at::Tensor entropy() const;                            // [B]
  at::Tensor sample(std::optional<at::Generator> generator = std::nullopt) const;  // [B] int64
  /// These B graphs as rows [first_row, first_row + B) of a batch of `total_rows` graphs whose widest has
  /// `total_width` actions (one rank's environments of a data-parallel rollout).
  struct BatchRows {
    std::int64_t first_row = 0, total_rows = 0, total_width = 0;
  };
  /// The actions sample() would draw for these rows if it sampled the whole batch: at::multinomial draws
  /// its noise for every entry of the [total_rows, total_width] probabilities in order, and a row's draw
  /// depends only on that noise and the row, so the other rows get a placeholder distribution (test
  /// MaskedCategorical.RowsOfALargerBatchSampleAsTheWholeBatch). The whole batch ({0, B, width}) draws
  /// exactly what sample() draws.
  at::Tensor sample(const BatchRows& rows, std::optional<at::Generator> generator) const;  // [B] int64
  at::Tensor mode() const;                               // [B] int64, arg-max legal action
  const at::Tensor& log_probs() const { return log_probs_; }  // [B, width]
  const at::Tensor& mask() const { return mask_; }            // [B, width] bool

 private:
  at::Tensor log_probs_, mask_;
};

}  // namespace cubeswarm::gnn
