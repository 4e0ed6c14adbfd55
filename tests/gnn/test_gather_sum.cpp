#include <gtest/gtest.h>
#include <torch/torch.h>

#include <ATen/CPUGeneratorImpl.h>
#include <random>

#include "gnn/gather_sum.hpp"

namespace cubeswarm::gnn {
namespace {

// A random table: R rows, slots of sizes 1..4, entries -1 (no cube) about a fifth of the time.
GatherTable random_table(std::int64_t rows, std::int64_t input_rows, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  GatherTable table;
  table.input_rows = input_rows;
  table.slot_start = {0};
  for (int s = 0; s < 5; ++s) table.slot_start.push_back(table.slot_start.back() + 1 + std::int64_t(rng() % 4));
  const std::int64_t positions = table.slot_start.back();
  table.index = torch::empty({rows, positions}, torch::kInt);
  for (std::int64_t i = 0; i < rows * positions; ++i)
    table.index.data_ptr<std::int32_t>()[i] = rng() % 5 == 0 ? -1 : std::int32_t(rng() % input_rows);
  return table;
}

// The same sum by index_select on h with an appended zero row.
torch::Tensor reference(const torch::Tensor& h, const GatherTable& table) {
  const torch::Tensor padded = torch::cat({h, torch::zeros({1, h.size(1)}, h.options())});
  torch::Tensor index = table.index.to(torch::kLong);
  index = torch::where(index < 0, torch::full_like(index, h.size(0)), index);
  const torch::Tensor gathered = padded.index_select(0, index.reshape({-1})).view({index.size(0), index.size(1), -1});
  std::vector<torch::Tensor> slots;
  for (std::int64_t s = 0; s < table.num_slots(); ++s)
    slots.push_back(gathered.slice(1, table.slot_start[s], table.slot_start[s + 1]).sum(1));
  return torch::cat(slots, 1);
}

TEST(GatherSum, ForwardAndBackwardEqualIndexSelect) {
  for (const auto dtype : {torch::kFloat, torch::kDouble})
    for (const std::int64_t channels : {1, 7, 64}) {
      const GatherTable table = random_table(300, 120, std::uint64_t(channels));
      at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(1);
      const torch::Tensor h = at::randn({120, channels}, gen, torch::TensorOptions(dtype)).requires_grad_();
      const torch::Tensor out = gather_sum(h, table), expected = reference(h, table);
      const double tol = dtype == torch::kDouble ? 1e-12 : 1e-5;
      EXPECT_LT((out - expected).abs().max().item<double>(), tol);
      const torch::Tensor weights = at::randn(out.sizes(), gen, torch::TensorOptions(dtype));
      const torch::Tensor grad = torch::autograd::grad({(out * weights).sum()}, {h})[0];
      const torch::Tensor expected_grad = torch::autograd::grad({(expected * weights).sum()}, {h})[0];
      EXPECT_LT((grad - expected_grad).abs().max().item<double>(), tol * 10) << channels;
    }
}

TEST(GatherSum, RejectsWrongInputRows) {
  const GatherTable table = random_table(4, 10, 1);
  EXPECT_THROW(gather_sum(torch::zeros({9, 2}), table), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::gnn
