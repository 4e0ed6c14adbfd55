#pragma once
// The --target NAME|FILE option shared by the environment subcommands.
#include <string>

#include "cubeswarm/cli.hpp"
#include "env/target.hpp"

namespace cubeswarm::cli {

inline const char* kTargetHelp = "built-in target (line, table, chair, sunshield) or an ASCII-art / JSON file";

/// Resolves the option's value; a bad name or file is a usage error (exit status 2) with the reason.
inline env::Target target_from_option(const std::string& value) {
  try {
    return env::resolve_target(value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--target: ") + e.what());
  }
}

/// The query's ensemble, which must have as many cubes as the target.
inline graph::Ensemble ensemble_for_target(const nlohmann::json& query, const env::Target& target) {
  graph::Ensemble ensemble = ensemble_from_json(query);
  if (ensemble.size() != target.size())
    throw InputError("wrong shape: " + std::to_string(ensemble.size()) + " cubes, but target '" + target.name +
                     "' has " + std::to_string(target.size()));
  return ensemble;
}

}  // namespace cubeswarm::cli
