#pragma once
// Model files: a model directory holding model.pt (LibTorch archive of the parameters) and model.json
// (metadata), and the cubeswarm-dense-v1 export of SPEC §5.
#include <string>

#include <c10/core/ScalarType.h>
#include <nlohmann/json.hpp>

#include "gnn/dense_reference.hpp"
#include "gnn/policy_net.hpp"

namespace cubeswarm::gnn {

/// {"family", "kernel", "channels", "variant", "parameters", "radius"}.
nlohmann::json model_metadata(const PolicyNetImpl& net);

/// Writes `dir`/model.pt and `dir`/model.json (parameters saved as float). The pair is written into a
/// fresh sibling directory and renamed into place, so `dir` never holds half of a model; an existing
/// model directory at `dir` is replaced. Throws std::runtime_error naming the path on failure.
void save_model(const PolicyNet& net, const std::string& dir);
/// Reads a model directory (float parameters). Throws std::invalid_argument naming the file and the
/// problem (missing, bad JSON, config invalid, archive not matching the config's parameters).
PolicyNet load_model(const std::string& dir);

/// The network in cubeswarm-dense-v1 (SPEC §5) plus "variant" (mr: which pair formula the kernels
/// are composed with; readers that ignore it assume "exact") and, for a model with memory, "memory":
/// "moved" (the first layer's input channels are then [presence, moved]), and for a model that reads
/// runs "runs": true (then d more input channels, the runs longest first over N: ModelConfig::runs).
nlohmann::json export_dense(const PolicyNetImpl& net);
/// Parses an export back into a DenseModel for dense_run. Throws std::invalid_argument naming the
/// offending field (format, shapes, kinds).
DenseModel dense_model_from_json(const nlohmann::json& exported, c10::ScalarType dtype = c10::kDouble);

}  // namespace cubeswarm::gnn
