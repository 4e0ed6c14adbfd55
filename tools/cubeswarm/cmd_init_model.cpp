// cubeswarm init-model: a freshly initialised policy network saved as a model directory.
#include <iostream>
#include <stdexcept>

#include "cubeswarm/cli.hpp"
#include "gnn/model_files.hpp"

namespace cubeswarm {
namespace {

int run_init_model(int argc, char** argv) {
  cli::ArgParser args("init-model",
                      "Creates a policy network (SPEC §5) with orthogonal initialisation (SPEC §6) from a seed and\n"
                      "writes it as a model directory PATH holding model.pt (LibTorch archive) and model.json\n"
                      "(metadata). Prints the metadata as one JSON object.",
                      {{"family", "cnn|rot|mr", "weight tying: none, 90° rotation orbits, mirror-alternating (k >= 5)"},
                       {"kernel", "K", "odd stencil width of the k×k layers", "3"},
                       {"channels", "1,C1,...,CL,COUT", "channel layout: L k×k layers then one 1×1 layer"},
                       {"variant", "exact|paper", "mr pair-layer formula (paper: the paper's literal form)", "exact"},
                       {"seed", "S", "initialisation seed", "0"},
                       {"out", "PATH", "model directory to write (replaced if it holds a model)"}});
  if (!args.parse(argc, argv)) return 0;
  gnn::ModelConfig config;
  config.family = args.get("family");
  config.kernel = int(args.get_int("kernel"));
  for (const long long c : args.get_int_list("channels")) config.channels.push_back(c);
  config.variant = args.get("variant");
  const long long seed = args.get_int("seed");
  const std::string out = args.get("out");
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  std::cout << gnn::create_model(config, std::uint64_t(seed), out).dump() << "\n";
  return 0;
}

const bool registered =
    cli::register_command({"init-model", "create a freshly initialised policy network", run_init_model});

}  // namespace
}  // namespace cubeswarm
