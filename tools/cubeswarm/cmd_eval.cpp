// cubeswarm eval: the evaluation protocol of SPEC §7 for a trained model.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/eval_options.hpp"
#include "cubeswarm/target_option.hpp"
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
      "Masks come from the local connectivity check at the model's receptive-field radius unless --radius.\n"
      "--target runs the model unchanged on another target of any size; above 11 cubes (no optimum) it\n"
      "reports lower_bound_ratio (moves / admissible bound, every success) and planner_ratio (moves / the\n"
      "planner's, the first --planner-episodes starts), and counts frozen_starts (no legal move at all).",
      [] {
        std::vector<cli::Option> options = {
            {"model", "DIR", "trained run directory, or a model directory of one (RUN/model, RUN/last-model)"},
            {"ensemble", "DIR,DIR...", "more trained models acting with --model as one policy on their mean logits (a product of\n"
                                      "experts; the check's radius is the largest member's)"},
            {"target", "NAME|FILE", "evaluate on this target instead of the model's (line:N, rect:WxH, SHAPE*k, ...)"},
            {"swarm", "NAME", "the model's swarm (default; another is refused with an error)"},
            {"planner-episodes", "K", "starts also solved by the planner, above 11 cubes", "50"},
            {"end-loops", "", "greedy: end an episode as failed when it returns to a configuration it had"},
            {"incremental", "", "greedy: recompute after each move only what it changed (large N; episodes one by one)"},
            {"episodes", "N", "episodes", "500"},
            {"perturb", "M", "start from the target perturbed by M random moves instead of random growth"},
            {"out", "FILE.json", "also write the result (with per-episode results) to this file"},
            {"write-starts", "", "with --out: each episode's start as {\"cells\": [[x, y], ...]} (the input of bound, plan, render)"}};
        for (cli::Option& o : cli::policy_run_options()) options.push_back(o);
        return options;
      }());
  if (!args.parse(argc, argv)) return 0;
  const std::vector<std::string> ensemble = args.has("ensemble") ? args.get_list("ensemble") : std::vector<std::string>{};
  const ppo::TrainedPolicy model(args.get("model"), ensemble);
  const env::SwarmModel& swarm = *model.target().swarm;
  if (args.has("swarm") && args.get("swarm") != swarm.name())
    throw cli::UsageError("--swarm " + args.get("swarm") + ": the model " + args.get("model") + " is for swarm " +
                          swarm.name());
  const env::Target target = args.has("target") ? cli::target_from_option(args.get("target"), swarm) : model.target();

  ppo::EvalConfig config = cli::eval_config_from_args(args, model.receptive_radius());
  config.episodes = int(args.get_int("episodes"));
  if (args.has("perturb")) config.start = env::StartDistribution::perturbed(int(args.get_int("perturb")));
  if (config.episodes <= 0) throw cli::UsageError("--episodes must be positive");
  config.planner_episodes = int(std::min<long long>(args.get_int("planner-episodes"), config.episodes));
  if (config.planner_episodes < 0) throw cli::UsageError("--planner-episodes must be >= 0");
  config.end_loops = args.has("end-loops");
  config.incremental = args.has("incremental");
  config.record_starts = args.has("write-starts");
  if (config.record_starts && !args.has("out")) throw cli::UsageError("--write-starts needs --out");
  if (config.incremental && config.mode != ppo::ActionMode::kGreedy) throw cli::UsageError("--incremental needs --mode greedy");

  const ppo::EvalSummary summary =
      args.has("target") ? model.evaluate_on(target, config) : model.evaluate(config);
  nlohmann::json result = ppo::to_json(summary);
  result["model"] = args.get("model");
  if (!ensemble.empty()) result["ensemble"] = ensemble;
  result["target"] = target.name;
  // Self-describing result files (zero-shot studies draw them beside sweep rows).
  result["trained_target"] = model.config().target;
  result.update(model.config().model.to_json());  // family, kernel, channels, variant
  if (auto out = args.get_optional("out")) {
    nlohmann::json full = result;
    for (const ppo::EpisodeResult& r : summary.results) {
      nlohmann::json episode = {{"success", r.success}, {"moves", r.moves}, {"optimal", r.optimal},
                                {"lower_bound", r.lower_bound}, {"planner", r.planner}, {"stuck", r.stuck},
                                {"looped", r.looped}, {"loop_length", r.loop_length}, {"loop_cubes", r.loop_cubes}, {"locked", r.locked}, {"frozen", r.frozen},
                                {"globally_illegal", r.globally_illegal}};
      if (config.record_starts) {
        nlohmann::json cells = nlohmann::json::array();
        for (graph::Cell c : r.start) cells.push_back(cli::cell_json(c, swarm.lattice().dimension()));
        episode["start"] = {{"cells", cells}};
      }
      full["results"].push_back(episode);
    }
    write_file_atomically(*out, full.dump(1) + "\n");
  }
  std::cout << result.dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"eval", "evaluate a trained model (SPEC §7)", run_eval});

}  // namespace
}  // namespace cubeswarm
