// cubeswarm init-model: a freshly initialised policy network saved as a model directory.
#include <iostream>
#include <stdexcept>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/model_options.hpp"
#include "gnn/model_files.hpp"

namespace cubeswarm {
namespace {

int run_init_model(int argc, char** argv) {
  cli::ArgParser args("init-model",
                      "Creates a policy network (SPEC §5) with orthogonal initialisation (SPEC §6) from a seed and\n"
                      "writes it as a model directory PATH holding model.pt (LibTorch archive) and model.json\n"
                      "(metadata). Prints the metadata as one JSON object.",
                      [] {
                        std::vector<cli::Option> options = cli::model_options({"", 3, {}, "exact"});
                        options.push_back({"seed", "S", "initialisation seed", "0"});
                        options.push_back({"out", "PATH", "model directory to write (replaced if it holds a model)"});
                        return options;
                      }());
  if (!args.parse(argc, argv)) return 0;
  const gnn::ModelConfig config = cli::model_config_from_args(args, {});
  const long long seed = args.get_int("seed");
  const std::string out = args.get("out");
  std::cout << gnn::create_model(config, std::uint64_t(seed), out).dump() << "\n";
  return 0;
}

const bool registered =
    cli::register_command({"init-model", "create a freshly initialised policy network", run_init_model});

}  // namespace
}  // namespace cubeswarm
