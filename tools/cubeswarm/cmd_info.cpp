// cubeswarm info: the metadata of a model directory.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "gnn/model_files.hpp"

namespace cubeswarm {
namespace {

int run_info(int argc, char** argv) {
  cli::ArgParser args("info",
                      "Loads a model directory and prints one JSON object: family, kernel, channels, variant,\n"
                      "parameters, radius (receptive-field radius L*(k/2)).",
                      {{"model", "PATH", "model directory (from init-model or train)"}});
  if (!args.parse(argc, argv)) return 0;
  std::cout << gnn::model_info(args.get("model")).dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"info", "describe a saved policy network", run_info});

}  // namespace
}  // namespace cubeswarm
