#pragma once
// The --family/--kernel/--channels/--variant/--memory/--runs options shared by init-model and train.
#include <sstream>
#include <string>
#include <vector>

#include "cubeswarm/cli.hpp"
#include "gnn/model_config.hpp"

namespace cubeswarm::cli {

/// The six options, showing `defaults` in --help (an empty family or channel list: no default).
inline std::vector<Option> model_options(const gnn::ModelConfig& defaults) {
  std::ostringstream channels;
  for (std::size_t i = 0; i < defaults.channels.size(); ++i) channels << (i ? "," : "") << defaults.channels[i];
  return {{"family", "cnn|rot|mr", "weight tying: none, 90° rotation orbits, mirror-alternating (k >= 5)", defaults.family},
          {"kernel", "K", "odd stencil width of the k×k layers", std::to_string(defaults.kernel)},
          {"channels", "1,C1,...,CL,COUT", "channel layout: L k×k layers then one 1×1 layer", channels.str()},
          {"variant", "exact|paper", "mr pair-layer formula (paper: the paper's literal form)", defaults.variant},
          {"memory", "none|moved", "what each cube remembers of its episode, as a second input (moved: whether it has "
           "moved; channels then start with 2)", defaults.memory},
          {"runs", "on|off", "each cube also reads the straight lines of cubes through it (their lengths over N, "
           "longest first; one more input per axis)", defaults.runs ? "on" : "off"}};
}

/// `base` with the options given on the command line applied, then validated. An empty family or
/// channel list left in `base` makes that option required; any problem is a UsageError.
inline gnn::ModelConfig model_config_from_args(const ArgParser& args, gnn::ModelConfig base) {
  if (args.has("family")) base.family = args.get("family");
  if (args.has("kernel")) base.kernel = int(args.get_int("kernel"));
  if (args.has("channels")) {
    const std::vector<long long> channels = args.get_int_list("channels");
    base.channels.assign(channels.begin(), channels.end());
  }
  if (args.has("variant")) base.variant = args.get("variant");
  if (args.has("memory")) base.memory = args.get("memory");
  if (args.has("runs")) base.runs = args.get_on_off("runs");
  // The default layout follows the inputs; a layout given on the command line must say them itself.
  if ((args.has("memory") || args.has("runs")) && !args.has("channels") && !base.channels.empty())
    base.channels.front() = base.input_channels();
  if (base.family.empty()) throw UsageError("option --family is required (see --help)");
  if (base.channels.empty()) throw UsageError("option --channels is required (see --help)");
  try {
    base.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return base;
}

}  // namespace cubeswarm::cli
