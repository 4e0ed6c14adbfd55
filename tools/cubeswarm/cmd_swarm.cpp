// cubeswarm swarm: a trained model run by every cube on its own (lib/swarm, issue 12).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/render.hpp"
#include "gnn/model_files.hpp"
#include "graph/file_io.hpp"
#include "ppo/evaluate.hpp"
#include "ppo/trained_policy.hpp"
#include "swarm/async_swarm.hpp"
#include "swarm/dense_import.hpp"
#include "swarm/path_comparison.hpp"
#include "swarm/swarm_episodes.hpp"

namespace cubeswarm {
namespace {

// One frame per round with moves (simultaneous moves together), the target's outline at the end.
void write_animation(const std::string& path, const std::vector<std::vector<graph::Cell>>& frames, const env::Target& target,
                     const std::string& title) {
  env::RenderOptions options;
  options.target = target.cells;
  options.title = title;
  write_file_atomically(path, env::render_animation_svg(frames, options));
}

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
       {"vote-distance", "D", "local voting: a cube moves when it beats every cube within D (0: the smallest safe D)", "0"},
       {"gate", "G", "local voting: a winner moves only if its logit is within G of the best (a consensus flood); -1: off", "-1"},
       {"no-return", "", "a cube does not vote to undo its own last move (local or global voting)"},
       {"no-revisit", "", "a cube does not vote to go back into a cell it held during its current walk (as eval --no-revisit walk)"},
       {"stale-ties", "", "of equal best scores the cube that moved least recently wins (as eval --ties stale)"},
       {"relay-hops", "H", "discovery floods H faces (0: as many as the ensemble needs)", "0"},
       {"radius", "R", "connectivity radius of the cubes' legality check (default: the model's receptive radius)"},
       {"episodes", "N", "episodes", "500"},
       {"seed", "S", "seed of the initial configurations (as eval) and of the losses", "1000000"},
       {"async", "", "no global clock: cubes wake at random times and move while holding locks on the cubes around them (local voting)"},
       {"wake-rate", "W", "--async: wake-ups per cube per time unit", "0.05"},
       {"jitter", "J", "--async: mean extra delay of a hop (exponential; a hop takes 1 + that)", "0.5"},
       {"retries", "K", "--async: resends of a lost transmission before it is gone", "3"},
       {"failed", "F", "--async: cubes whose actuator fails at the start (drawn per episode)", "0"},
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
  config.swarm.vote_distance = int(args.get_int("vote-distance"));
  config.swarm.gate = args.get_double("gate");
  config.swarm.no_return = args.has("no-return");
  config.swarm.stale_ties = args.has("stale-ties");
  config.swarm.no_revisit = args.has("no-revisit");
  if (config.swarm.vote_distance < 0) throw cli::UsageError("--vote-distance must be >= 0");
  config.swarm.connectivity_radius = args.has("radius") ? int(args.get_int("radius")) : model.receptive_radius();
  if (config.swarm.connectivity_radius < 0) throw cli::UsageError("--radius must be >= 0");
  if (const int safe = swarm::local_vote_distance(config.swarm.connectivity_radius); config.swarm.vote_distance && config.swarm.vote_distance < safe)
    throw cli::UsageError("--vote-distance " + std::to_string(config.swarm.vote_distance) + " is below the smallest safe distance " +
                          std::to_string(safe) + " for radius " + std::to_string(config.swarm.connectivity_radius));
  config.episodes = int(args.get_int("episodes"));
  if (config.episodes <= 0) throw cli::UsageError("--episodes must be positive");
  config.seed = std::uint64_t(args.get_int("seed"));
  config.swarm.seed = config.seed;
  if (own_target) config.max_steps = model.config().episode_steps;  // as eval on the model's own target
  const bool compare = args.has("compare-eval");
  if (compare && config.swarm.voting != swarm::Voting::kGlobal) throw cli::UsageError("--compare-eval needs --voting global");
  config.record_paths = compare || args.has("out");
  config.end_loops = !compare;  // eval's greedy runs a loop to the step limit: so must the path it is compared with

  const swarm::ControllerWeights weights = swarm::weights_from_dense_export(gnn::export_dense_file(dir + "/model"));
  if (args.has("async")) {
    if (compare || config.swarm.gate >= 0) throw cli::UsageError("--async votes locally: no --gate, no --compare-eval");
    config.swarm.voting = swarm::Voting::kLocal;
    swarm::AsyncConfig async;
    async.wake_rate = args.get_double("wake-rate");
    async.jitter = args.get_double("jitter");
    async.retries = int(args.get_int("retries"));
    async.failed_cubes = int(args.get_int("failed"));
    if (!(async.wake_rate > 0) || async.jitter < 0 || async.retries < 0 || async.failed_cubes < 0)
      throw cli::UsageError("--wake-rate must be positive; --jitter, --retries and --failed must be >= 0");
    const swarm::AsyncSummary summary = swarm::run_async_swarm(weights, target, config, async);
    nlohmann::json result = swarm::to_json(summary);
    result["model"] = dir;
    result["target"] = target.name;
    if (auto out = args.get_optional("out")) write_animation(*out, summary.results.front().path, target, "asynchronous swarm: episode 0");
    std::cout << result.dump() << "\n";
    return 0;
  }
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
    eval.ties = config.swarm.stale_ties ? ppo::TieBreak::kStale : ppo::TieBreak::kFirst;
    eval.no_revisit = config.swarm.no_revisit ? ppo::NoRevisit::kWalk : ppo::NoRevisit::kOff;
    const ppo::EvalSummary centralised = model.evaluate_on(target, eval);
    std::vector<std::vector<std::vector<graph::Cell>>> eval_paths;
    for (const ppo::EpisodeResult& r : centralised.results) eval_paths.push_back(r.path);
    result["compare_eval"] = swarm::to_json(swarm::compare_paths(summary, eval_paths));
  }
  if (auto out = args.get_optional("out"))
    write_animation(*out, summary.results.front().path, target, "swarm, " + swarm::to_string(config.swarm.voting) + " voting: episode 0");
  std::cout << result.dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"swarm", "run a trained model as a decentralised swarm (issue 12)", run_swarm});

}  // namespace
}  // namespace cubeswarm
