// cubeswarm policy: logits and value of a model for ensembles given as JSON lines.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "gnn/model_files.hpp"

namespace cubeswarm {
namespace {

int run_policy(int argc, char** argv) {
  cli::ArgParser args("policy",
                      "Reads JSON lines {\"cells\": [[x, y], ...]} from stdin and answers each with\n"
                      "{\"logits\": [[ccw, cw], ...], \"value\": v}, one row per cube in input order (graph path,\n"
                      "unmasked logits). A bad line is answered {\"error\": \"line L: ...\"}; exit status 2 if any was.",
                      {{"model", "PATH", "model directory"}});
  if (!args.parse(argc, argv)) return 0;
  const gnn::PolicyEvaluator evaluator(args.get("model"));
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    return evaluator.evaluate(cli::ensemble_from_json(query));
  });
}

const bool registered = cli::register_command({"policy", "evaluate a policy network on JSON-lines queries", run_policy});

}  // namespace
}  // namespace cubeswarm
