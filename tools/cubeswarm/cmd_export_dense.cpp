// cubeswarm export-dense: a model in the framework-neutral cubeswarm-dense-v1 JSON format.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "gnn/model_files.hpp"
#include "swarm/dense_import.hpp"

namespace cubeswarm {
namespace {

int run_export_dense(int argc, char** argv) {
  cli::ArgParser args("export-dense",
                      "Writes the model as cubeswarm-dense-v1 JSON (SPEC §5): full [out][in][k][k] conv kernels\n"
                      "derived from the tied coefficients, so any CNN framework can run it on occupancy images.",
                      {{"model", "PATH", "model directory"},
                       {"out", "FILE", "file to write"},
                       {"format", "dense-v1|controller", "controller: the compact float32 weights a cube carries (lib/swarm, "
                        "read by build/bin/cube_controller)", "dense-v1"}});
  if (!args.parse(argc, argv)) return 0;
  const std::string out = args.get("out"), format = args.get("format");
  if (format != "dense-v1" && format != "controller") throw cli::UsageError("--format must be dense-v1 or controller");
  const nlohmann::json exported = gnn::export_dense_file(args.get("model"));
  if (format == "controller") swarm::save_controller_weights(out, swarm::weights_from_dense_export(exported));
  else cli::write_file_atomically(out, exported.dump() + "\n");
  std::cout << "wrote " << out << "\n";
  return 0;
}

const bool registered =
    cli::register_command({"export-dense", "export a policy network as cubeswarm-dense-v1 JSON", run_export_dense});

}  // namespace
}  // namespace cubeswarm
