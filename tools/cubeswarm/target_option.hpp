#pragma once
// The --target NAME|FILE and --swarm NAME options shared by the environment subcommands.
#include <string>

#include "cubeswarm/cli.hpp"
#include "env/target.hpp"

namespace cubeswarm::cli {

inline const char* kTargetHelp = "built-in target (line, table, chair, sunshield) or an ASCII-art / JSON file";

inline Option swarm_option() {
  return {"swarm", "NAME", "swarm model: pivot2d (SPEC's pivoting cubes), slide2d (sliding squares) or pivot3d (ESA's 3D programmable cubes)", "pivot2d"};
}

/// The --swarm option's model (an unknown name is a usage error).
inline const env::SwarmModel& swarm_from_option(const ArgParser& args) {
  try {
    return env::swarm_model(args.get("swarm"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--swarm: ") + e.what());
  }
}

/// Resolves the option's value for `swarm`; a bad name or file is a usage error (exit status 2) with the
/// reason.
inline env::Target target_from_option(const std::string& value, const env::SwarmModel& swarm = env::pivot2d()) {
  try {
    return env::resolve_target(value, swarm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--target: ") + e.what());
  }
}

/// The query's ensemble, which must have as many cubes as the target.
inline graph::Ensemble ensemble_for_target(const nlohmann::json& query, const env::Target& target) {
  graph::Ensemble ensemble = ensemble_from_json(query, target.swarm->lattice().dimension());
  if (ensemble.size() != target.size())
    throw InputError("wrong shape: " + std::to_string(ensemble.size()) + " cubes, but target '" + target.name +
                     "' has " + std::to_string(target.size()));
  return ensemble;
}

}  // namespace cubeswarm::cli
