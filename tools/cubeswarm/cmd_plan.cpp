// cubeswarm plan: a legal move sequence from each configuration to a target, any N (an upper bound).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/planner.hpp"

namespace cubeswarm {
namespace {

int run_plan(int argc, char** argv) {
  cli::ArgParser args(
      "plan",
      "Reads JSON lines {\"cells\": [[x, y], ...]} on stdin and writes one line per input line:\n"
      "{\"moves\": [[i, d], ...], \"length\": L}, moves (cube index in the input's order, d the cube's action as\n"
      "in `legal`: pivot2d 0 ccw, 1 cw) that,\n"
      "applied in sequence, are legal and reach the target, or {\"error\": \"line L: ...\"} where the planner\n"
      "fails (it says why). The planner walks one cube at a time over the others into the target's best\n"
      "placements; up to --search-cubes cubes a bounded A* search competes (env/planner.hpp). Exit status 0\n"
      "when every line was answered, 2 when any was not.",
      {{"target", "NAME|FILE", cli::kTargetHelp},
       cli::swarm_option(),
       {"search-cubes", "N", "largest ensemble also planned by A* search", "16"},
       {"max-moves", "M", "give up beyond M moves (0: 4·S_max of the target)", "0"}});
  if (!args.parse(argc, argv)) return 0;
  const env::Target target = cli::target_from_option(args.get("target"), cli::swarm_from_option(args));
  env::PlannerOptions options;
  options.search_cubes = int(std::min<long long>(args.get_int("search-cubes"), env::kMaxGeneratedCubes));
  options.max_moves = args.get_int("max-moves");
  if (options.max_moves < 0) throw cli::UsageError("--max-moves must be >= 0");
  env::Planner planner(target, options);
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    const env::Plan plan = planner.plan(cli::ensemble_for_target(query, target).positions());
    if (!plan.reached) throw cli::InputError("no plan: " + plan.failure);
    nlohmann::json moves = nlohmann::json::array();
    for (const env::Move& m : plan.moves) moves.push_back({m.cube, m.direction});
    return nlohmann::json{{"moves", std::move(moves)}, {"length", plan.moves.size()}};
  });
}

const bool registered =
    cli::register_command({"plan", "a legal move sequence to a target, any N (JSON lines)", run_plan});

}  // namespace
}  // namespace cubeswarm
