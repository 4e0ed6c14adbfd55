#include "gnn/masked_categorical.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include <ATen/ATen.h>

namespace cubeswarm::gnn {

MaskedCategorical::MaskedCategorical(const at::Tensor& logits, const at::Tensor& mask, const GraphBatch& batch) {
  const std::int64_t n = batch.num_nodes(), graphs = batch.num_graphs();
  const std::int64_t per_node = n > 0 && logits.numel() % n == 0 ? logits.numel() / n : 0;
  if (per_node == 0 || mask.numel() != logits.numel())
    throw std::invalid_argument("MaskedCategorical: logits and mask need the same whole number of entries per node (" +
                                std::to_string(n) + " nodes), got " + std::to_string(logits.numel()) + " and " +
                                std::to_string(mask.numel()));
  const at::Tensor flat_logits = logits.reshape({-1});
  const at::Tensor flat_mask = mask.reshape({-1}).to(at::kBool);
  at::Tensor padded_logits;
  if (batch.uniform()) {
    padded_logits = flat_logits.view({graphs, -1});
    mask_ = flat_mask.view({graphs, -1});
  } else {
    std::int64_t largest = 0;
    for (std::int64_t g = 0; g < graphs; ++g) largest = std::max(largest, batch.graph_size(g));
    const std::int64_t width = per_node * largest;
    at::Tensor slots = at::empty({per_node * n}, at::kLong);  // padded position of each flat action
    std::int64_t* s = slots.data_ptr<std::int64_t>();
    for (std::int64_t g = 0; g < graphs; ++g)
      for (std::int64_t a = 0; a < per_node * batch.graph_size(g); ++a) *s++ = g * width + a;
    padded_logits = at::zeros({graphs * width}, logits.options()).index_copy(0, slots, flat_logits).view({graphs, width});
    mask_ = at::zeros({graphs * width}, at::kBool).index_copy(0, slots, flat_mask).view({graphs, width});
  }
  const at::Tensor legal = mask_.any(1);
  if (!legal.all().item<bool>()) {
    const std::int64_t g = at::logical_not(legal).nonzero()[0][0].item<std::int64_t>();
    throw std::invalid_argument("graph " + std::to_string(g) + " of the batch (" + std::to_string(batch.graph_size(g)) +
                                " cubes) has no legal action");
  }
  const double minus_inf = -std::numeric_limits<double>::infinity();
  log_probs_ = at::log_softmax(at::where(mask_, padded_logits, at::scalar_tensor(minus_inf, logits.options())), 1);
}

at::Tensor MaskedCategorical::log_prob(const at::Tensor& actions) const {
  return log_probs_.gather(1, actions.view({-1, 1}).to(at::kLong)).squeeze(1);
}

at::Tensor MaskedCategorical::entropy() const {
  // Masked entries get log p := 0, so p log p = exp(0) * 0 = 0 in value and gradient (never 0 * -inf).
  const at::Tensor safe = at::where(mask_, log_probs_, at::zeros({}, log_probs_.options()));
  return -(safe.exp() * safe).sum(1);
}

at::Tensor MaskedCategorical::sample(std::optional<at::Generator> generator) const {
  return sample({0, log_probs_.size(0), log_probs_.size(1)}, generator);
}

at::Tensor MaskedCategorical::sample(const BatchRows& rows, std::optional<at::Generator> generator) const {
  const std::int64_t graphs = log_probs_.size(0), width = log_probs_.size(1);
  if (rows.first_row < 0 || rows.first_row + graphs > rows.total_rows || width > rows.total_width)
    throw std::invalid_argument("MaskedCategorical::sample: " + std::to_string(graphs) + " rows of width " +
                                std::to_string(width) + " do not fit at row " + std::to_string(rows.first_row) +
                                " of a batch of " + std::to_string(rows.total_rows) + " × " +
                                std::to_string(rows.total_width));
  at::Tensor whole = at::zeros({rows.total_rows, rows.total_width}, log_probs_.options());
  whole.select(1, 0).fill_(1);  // placeholder rows: the first action for sure
  at::Tensor mine = whole.narrow(0, rows.first_row, graphs);
  mine.zero_();
  mine.narrow(1, 0, width).copy_(log_probs_.detach().exp());
  return at::multinomial(whole, 1, false, generator ? c10::optional<at::Generator>(*generator) : c10::nullopt)
      .squeeze(1)
      .narrow(0, rows.first_row, graphs);
}

at::Tensor MaskedCategorical::mode() const { return log_probs_.detach().argmax(1); }

}  // namespace cubeswarm::gnn
