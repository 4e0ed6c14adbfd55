// The cubeswarm-dense-v1 export (export-dense, SPEC §5) read back: by LibTorch's dense reference
// (gnn::dense_model_from_json) and by the swarm's weight import (swarm::weights_from_dense_export).
// Contract of both: std::invalid_argument naming the field. Checked for every accepted export: the
// dense reference runs it on an ensemble (one logit pair per cube, one value), and a swarm of cubes
// carrying the imported weights decides on it.
#include <stdexcept>
#include <string>

#include <torch/torch.h>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/swarm_decision.hpp"
#include "gnn/model_io.hpp"
#include "swarm/dense_import.hpp"

namespace {
using namespace cubeswarm;
using fuzz::require;

const graph::Ensemble& ensemble() {
  static const graph::Ensemble three({{0, 0}, {1, 0}, {1, 1}});
  return three;
}

void check_dense_reference(const nlohmann::json& exported) {
  const gnn::DenseModel model = gnn::dense_model_from_json(exported);
  const gnn::PolicyOutput out = gnn::dense_run(model, {&ensemble()});
  require(out.logits.dim() == 2 && out.logits.size(0) == 3 && out.logits.size(1) == 2, "logits of the wrong shape");
  require(out.value.numel() == 1, "value of the wrong shape");
}

void check_swarm_import(const nlohmann::json& exported) {
  const swarm::ControllerWeights weights = swarm::weights_from_dense_export(exported);
  weights.validate();
  fuzz::require_swarm_decides(weights);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  torch::set_num_threads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json exported = nlohmann::json::parse(data, data + size, nullptr, false);
  if (exported.is_discarded()) return 0;  // not JSON: the callers' json::parse reports it
  fuzz::documented_errors_only<std::invalid_argument>([&] { check_dense_reference(exported); });
  fuzz::documented_errors_only<std::invalid_argument>([&] { check_swarm_import(exported); });
  return 0;
}
