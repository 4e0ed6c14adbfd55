#pragma once
// Options shared by the subcommands that run trained models (eval, repair, morph).
#include <string>
#include <vector>

#include "cubeswarm/cli.hpp"
#include "ppo/evaluate.hpp"

namespace cubeswarm::cli {

inline std::vector<Option> policy_run_options() {
  return {{"mode", "greedy|sample|unstuck", "action choice", "greedy"},
          {"radius", "global|R", "connectivity check of the test-time masks (default: the model's receptive-field radius)"},
          {"ties", "first|random|stale", "arg-max among equal best moves: the lowest index, uniformly at random (seeded per episode), or the cube that moved least recently", "first"},
          {"no-revisit", "off|walk|configuration", "greedy: no move back into a cell held during the walking cube's last moves (walk), or to any configuration the episode had (configuration)", "off"},
          {"seed", "S", "seed of the initial configurations and of sampling", "1000000"}};
}

/// Mode, tie rule, radius (default `model_radius`), seed and the no-revisit rule from the options of policy_run_options().
inline ppo::EvalConfig eval_config_from_args(const ArgParser& args, int model_radius) {
  ppo::EvalConfig config;
  try {
    config.mode = ppo::parse_action_mode(args.get("mode"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--mode: ") + e.what());
  }
  try {
    config.ties = ppo::parse_tie_break(args.get("ties"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--ties: ") + e.what());
  }
  config.radius = model_radius;
  if (auto radius = args.get_optional("radius")) config.radius = *radius == "global" ? -1 : int(args.get_int("radius"));
  if (config.radius < -1) throw UsageError("--radius must be 'global' or a non-negative integer");
  config.seed = std::uint64_t(args.get_int("seed"));
  try {
    config.no_revisit = ppo::parse_no_revisit(args.get("no-revisit"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--no-revisit: ") + e.what());
  }
  if (config.no_revisit != ppo::NoRevisit::kOff && config.mode != ppo::ActionMode::kGreedy)
    throw UsageError("--no-revisit " + args.get("no-revisit") + " needs --mode greedy");
  return config;
}

}  // namespace cubeswarm::cli
