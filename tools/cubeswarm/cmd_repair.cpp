// cubeswarm repair: how many moves a trained model needs to restore its target after m random moves
// (SPEC §7, the paper's Fig. 6).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/eval_options.hpp"
#include "env/target.hpp"
#include "ppo/trained_policy.hpp"

namespace cubeswarm {
namespace {

int run_repair(int argc, char** argv) {
  std::vector<cli::Option> options = {{"model", "DIR", "trained model directory"},
                                      {"perturb", "LIST", "numbers of random moves away from the target", "1,3,10"},
                                      {"episodes", "N", "episodes per perturbation", "500"}};
  for (cli::Option& o : cli::policy_run_options()) options.push_back(o);
  cli::ArgParser args("repair",
                      "Perturbs the model's target by m uniformly drawn legal moves (global check; draws that land\n"
                      "back on the target are redrawn) and runs the model until the target is restored. Prints one\n"
                      "JSON object with a row per m: success_rate, moves (mean over successes), moves_per_cube,\n"
                      "optimal_ratio (moves / exact optimum).",
                      options);
  if (!args.parse(argc, argv)) return 0;
  const ppo::TrainedPolicy model(args.get("model"));
  const env::Target& target = model.target();
  ppo::EvalConfig config = cli::eval_config_from_args(args, model.receptive_radius());
  config.episodes = int(args.get_int("episodes"));
  if (config.episodes <= 0) throw cli::UsageError("--episodes must be positive");

  std::vector<int> perturbations;
  for (long long m : args.get_int_list("perturb")) {
    if (m <= 0) throw cli::UsageError("--perturb values must be positive, got " + std::to_string(m));
    perturbations.push_back(int(m));
  }
  const nlohmann::json rows = model.repair(config, perturbations);
  for (const nlohmann::json& row : rows)
    std::cerr << "[repair] m = " << row["perturbation"] << ": success " << row["success_rate"] << ", moves "
              << row["moves"] << "\n";
  std::cout << nlohmann::json{{"model", args.get("model")}, {"target", target.name}, {"repairs", rows}}.dump() << "\n";
  return 0;
}

const bool registered =
    cli::register_command({"repair", "moves a model needs to repair its perturbed target (SPEC §7)", run_repair});

}  // namespace
}  // namespace cubeswarm
