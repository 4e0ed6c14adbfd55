// cubeswarm export-dense: a model in the framework-neutral cubeswarm-dense-v1 JSON format.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "gnn/model_files.hpp"

namespace cubeswarm {
namespace {

int run_export_dense(int argc, char** argv) {
  cli::ArgParser args("export-dense",
                      "Writes the model as cubeswarm-dense-v1 JSON (SPEC §5): full [out][in][k][k] conv kernels\n"
                      "derived from the tied coefficients, so any CNN framework can run it on occupancy images.",
                      {{"model", "PATH", "model directory"}, {"out", "FILE.json", "file to write"}});
  if (!args.parse(argc, argv)) return 0;
  const std::string out = args.get("out");
  cli::write_file_atomically(out, gnn::export_dense_file(args.get("model")).dump() + "\n");
  std::cout << "wrote " << out << "\n";
  return 0;
}

const bool registered =
    cli::register_command({"export-dense", "export a policy network as cubeswarm-dense-v1 JSON", run_export_dense});

}  // namespace
}  // namespace cubeswarm
