#pragma once
// Torch-free entry points for the command line, so tools/ compiles without LibTorch headers.
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "gnn/model_config.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::gnn {

/// A freshly initialised model (orthogonal_init with `seed`) saved as a model directory (save_model).
/// Returns its metadata.
nlohmann::json create_model(const ModelConfig& config, std::uint64_t seed, const std::string& dir);
/// model_metadata of the model directory (loads it, so a broken model is reported).
nlohmann::json model_info(const std::string& dir);
/// export_dense of the model directory.
nlohmann::json export_dense_file(const std::string& dir);

/// Loads a model once and answers queries: {"logits": [[ccw, cw], ...] (input order; one entry per action
/// of the model's swarm), "value": v}.
class PolicyEvaluator {
 public:
  explicit PolicyEvaluator(const std::string& dir);
  ~PolicyEvaluator();
  /// `moved`: the cubes' moved flags for a model with memory (empty: none has moved, an episode's
  /// start); ignored by a model without. Throws std::invalid_argument when its length is not N.
  nlohmann::json evaluate(const graph::Ensemble& ensemble, const std::vector<std::uint8_t>& moved = {}) const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
};

}  // namespace cubeswarm::gnn
