// cubeswarm swarm: a trained model run by every cube on its own (lib/swarm, issue 12).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/render.hpp"
#include "gnn/model_files.hpp"
#include "graph/file_io.hpp"
#include "ppo/evaluate.hpp"
#include "ppo/trained_policy.hpp"
#include "swarm/dense_import.hpp"
#include "swarm/path_comparison.hpp"
#include "swarm/swarm_episodes.hpp"

namespace cubeswarm {
namespace {

int run_swarm(int argc, char** argv) {
  cli::ArgParser args(
      "swarm",
      "Runs a trained model (a `cubeswarm train` directory) as a swarm: every cube its own controller that\n"
      "only hears its face neighbours (messages to farther cubes are relayed), checks its own pivots with\n"
      "the local rule, and votes. Episodes start where `cubeswarm eval` with the same --episodes/--seed\n"
      "starts. Prints one JSON object: success_rate, moves_per_cube (sequential moves, successes),\n"
      "makespan_per_cube (rounds with a move), rounds_per_cube (message rounds included),\n"
      "messages_per_cube_per_decision, bytes_per_cube_per_decision, collisions, globally_illegal_moves.",
      {{"model", "DIR", "trained model directory"},
       {"target", "NAME|FILE", "run on this target instead of the model's"},
       {"voting", "global|local", "global: max-consensus (the centralised greedy); local: parallel moves", "global"},
       {"loss", "P", "probability that a link loses a transmission (sent again the next round)", "0"},
       {"relay-hops", "H", "discovery floods H faces (0: as many as the ensemble needs)", "0"},
       {"radius", "R", "connectivity radius of the cubes' legality check (default: the model's receptive radius)"},
       {"episodes", "N", "episodes", "500"},
       {"seed", "S", "seed of the initial configurations (as eval) and of the losses", "1000000"},
       {"compare-eval", "", "global voting: also run `eval` greedy on the same starts and compare move for move"},
       {"out", "FILE.svg", "animate the first episode, simultaneous moves in one frame"}});
  if (!args.parse(argc, argv)) return 0;
  const std::string dir = args.get("model");
  const ppo::TrainedPolicy model(dir);
  const bool own_target = !args.has("target");
  const env::Target target = own_target ? model.target() : cli::target_from_option(args.get("target"));

  swarm::SwarmRunConfig config;
  try {
    config.swarm.voting = swarm::parse_voting(args.get("voting"));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--voting: ") + e.what());
  }
  config.swarm.loss = args.get_double("loss");
  if (!(config.swarm.loss >= 0 && config.swarm.loss < 1)) throw cli::UsageError("--loss must be in [0, 1)");
  config.swarm.relay_hops = int(args.get_int("relay-hops"));
  if (config.swarm.relay_hops < 0) throw cli::UsageError("--relay-hops must be >= 0");
  config.swarm.connectivity_radius = args.has("radius") ? int(args.get_int("radius")) : model.receptive_radius();
  if (config.swarm.connectivity_radius < 0) throw cli::UsageError("--radius must be >= 0");
  config.episodes = int(args.get_int("episodes"));
  if (config.episodes <= 0) throw cli::UsageError("--episodes must be positive");
  config.seed = std::uint64_t(args.get_int("seed"));
  config.swarm.seed = config.seed;
  if (own_target) config.max_steps = model.config().episode_steps;  // as eval on the model's own target
  const bool compare = args.has("compare-eval");
  if (compare && config.swarm.voting != swarm::Voting::kGlobal) throw cli::UsageError("--compare-eval needs --voting global");
  config.record_paths = compare || args.has("out");

  const swarm::ControllerWeights weights = swarm::weights_from_dense_export(gnn::export_dense_file(dir + "/model"));
  const swarm::SwarmSummary summary = swarm::run_swarm(weights, target, config);
  nlohmann::json result = swarm::to_json(summary);
  result["model"] = dir;
  result["target"] = target.name;

  if (compare) {
    ppo::EvalConfig eval;
    eval.episodes = config.episodes;
    eval.seed = config.seed;
    eval.radius = config.swarm.connectivity_radius;
    eval.max_steps = config.max_steps;
    eval.optimal = false;
    eval.planner_episodes = 0;
    eval.record_paths = true;
    const ppo::EvalSummary centralised = model.evaluate_on(target, eval);
    std::vector<std::vector<std::vector<graph::Cell>>> eval_paths;
    for (const ppo::EpisodeResult& r : centralised.results) eval_paths.push_back(r.path);
    result["compare_eval"] = swarm::to_json(swarm::compare_paths(summary, eval_paths));
  }
  if (auto out = args.get_optional("out")) {
    env::RenderOptions options;
    options.target = target.cells;
    options.title = "swarm, " + swarm::to_string(config.swarm.voting) + " voting: episode 0";
    write_file_atomically(*out, env::render_animation_svg(summary.results.front().path, options));
  }
  std::cout << result.dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"swarm", "run a trained model as a decentralised swarm (issue 12)", run_swarm});

}  // namespace
}  // namespace cubeswarm
