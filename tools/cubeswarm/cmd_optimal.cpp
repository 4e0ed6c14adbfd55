// cubeswarm optimal: the exact minimum number of moves from each configuration to a target (SPEC §4).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/solver.hpp"

namespace cubeswarm {
namespace {

int run_optimal(int argc, char** argv) {
  cli::ArgParser args("optimal",
                      "Reads JSON lines {\"cells\": [[x, y], ...]} on stdin and writes one line per input line:\n"
                      "{\"moves\": n}, the minimum number of moves to the target (null when unreachable), or\n"
                      "{\"error\": \"line L: ...\"}. Targets of at most 11 cubes: the whole state space is\n"
                      "searched once (statistics on stderr). Exit status 0 when every line was answered, 2 when\n"
                      "any was rejected.",
                      {{"target", "NAME|FILE", cli::kTargetHelp}, cli::swarm_option()});
  if (!args.parse(argc, argv)) return 0;
  const env::Target target = cli::target_from_option(args.get("target"), cli::swarm_from_option(args));
  if (target.size() > env::max_solver_cubes(target))
    throw cli::UsageError("target '" + target.name + "' has " + std::to_string(target.size()) +
                          " cubes; the optimal solver handles at most " + std::to_string(env::max_solver_cubes(target)));
  const std::shared_ptr<const env::OptimalSolver> solver = env::cached_solver(target);
  std::cerr << "optimal: target '" << target.name << "', " << solver->num_states() << " configurations, longest "
            << solver->max_distance() << " moves, searched in " << solver->build_seconds() << " s\n";
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    const std::optional<int> moves = solver->distance(cli::ensemble_for_target(query, target).positions());
    return nlohmann::json{{"moves", moves ? nlohmann::json(*moves) : nlohmann::json(nullptr)}};
  });
}

const bool registered =
    cli::register_command({"optimal", "minimum moves to a target, N <= 11 (JSON lines)", run_optimal});

}  // namespace
}  // namespace cubeswarm
