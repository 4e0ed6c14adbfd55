#pragma once
// The cubeswarm-dense-v1 export (SPEC §5) as the weights a cube carries. Simulator side: needs JSON.
#include <nlohmann/json.hpp>

#include "swarm/controller_weights.hpp"

namespace cubeswarm::swarm {

/// Converts an export (as `cubeswarm export-dense` writes it). Throws std::invalid_argument naming the
/// offending field.
ControllerWeights weights_from_dense_export(const nlohmann::json& exported);

}  // namespace cubeswarm::swarm
