// cubeswarm eval: the evaluation protocol of SPEC §7 for a trained model.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/eval_options.hpp"
#include "env/target.hpp"
#include "ppo/trained_policy.hpp"
#include "ppo/evaluate.hpp"

namespace cubeswarm {
namespace {

int run_eval(int argc, char** argv) {
  cli::ArgParser args(
      "eval",
      "Runs a trained model (a directory written by `cubeswarm train`) on seeded random initial\n"
      "configurations of its target and prints one JSON object: success_rate, moves_per_cube (successes),\n"
      "optimal_ratio (mean moves / exact optimum over successes, N <= 11), globally_illegal_moves, ...\n"
      "Masks come from the local connectivity check at the model's receptive-field radius unless --radius.",
      [] {
        std::vector<cli::Option> options = {
            {"model", "DIR", "trained model directory"},
            {"episodes", "N", "episodes", "500"},
            {"perturb", "M", "start from the target perturbed by M random moves instead of random growth"},
            {"out", "FILE.json", "also write the result (with per-episode results) to this file"}};
        for (cli::Option& o : cli::policy_run_options()) options.push_back(o);
        return options;
      }());
  if (!args.parse(argc, argv)) return 0;
  const ppo::TrainedPolicy model(args.get("model"));
  const env::Target& target = model.target();

  ppo::EvalConfig config = cli::eval_config_from_args(args, model.receptive_radius());
  config.episodes = int(args.get_int("episodes"));
  if (args.has("perturb")) config.start = env::StartDistribution::perturbed(int(args.get_int("perturb")));
  if (config.episodes <= 0) throw cli::UsageError("--episodes must be positive");

  const ppo::EvalSummary summary = model.evaluate(config);
  nlohmann::json result = ppo::to_json(summary);
  result["model"] = args.get("model");
  result["target"] = target.name;
  if (auto out = args.get_optional("out")) {
    nlohmann::json full = result;
    for (const ppo::EpisodeResult& r : summary.results)
      full["results"].push_back({{"success", r.success}, {"moves", r.moves}, {"optimal", r.optimal},
                                 {"stuck", r.stuck}, {"globally_illegal", r.globally_illegal}});
    write_file_atomically(*out, full.dump(1) + "\n");
  }
  std::cout << result.dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"eval", "evaluate a trained model (SPEC §7)", run_eval});

}  // namespace
}  // namespace cubeswarm
