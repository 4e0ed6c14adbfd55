// cubeswarm policy: logits and value of a model for ensembles given as JSON lines.
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "cubeswarm/cli.hpp"
#include "gnn/model_files.hpp"

namespace cubeswarm {
namespace {

int run_policy(int argc, char** argv) {
  cli::ArgParser args("policy",
                      "Reads JSON lines {\"cells\": [[x, y], ...]} from stdin and answers each with\n"
                      "{\"logits\": [[ccw, cw], ...], \"value\": v}, one row per cube in input order (graph path,\n"
                      "unmasked logits). For a model with memory a line may add \"moved\": [0 or 1 per cube] (which\n"
                      "cubes have moved in the episode; without it none has). A bad line is answered\n"
                      "{\"error\": \"line L: ...\"}; exit status 2 if any was.",
                      {{"model", "PATH", "model directory"}});
  if (!args.parse(argc, argv)) return 0;
  const gnn::PolicyEvaluator evaluator(args.get("model"));
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    std::vector<std::uint8_t> moved;
    if (query.contains("moved")) {
      const nlohmann::json& flags = query.at("moved");
      if (!flags.is_array()) throw std::invalid_argument("\"moved\" must be an array of 0 and 1");
      for (const nlohmann::json& f : flags) {
        if (f != 0 && f != 1) throw std::invalid_argument("\"moved\" entries must be 0 or 1, got " + f.dump());
        moved.push_back(std::uint8_t(f.get<int>()));
      }
    }
    return evaluator.evaluate(cli::ensemble_from_json(query), moved);
  });
}

const bool registered = cli::register_command({"policy", "evaluate a policy network on JSON-lines queries", run_policy});

}  // namespace
}  // namespace cubeswarm
