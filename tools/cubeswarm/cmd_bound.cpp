// cubeswarm bound: an admissible lower bound on the moves from each configuration to a target, any N.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/lower_bound.hpp"

namespace cubeswarm {
namespace {

int run_bound(int argc, char** argv) {
  cli::ArgParser args(
      "bound",
      "Reads JSON lines {\"cells\": [[x, y], ...]} on stdin and writes one line per input line:\n"
      "{\"lower_bound\": k, \"method\": \"assignment\"|\"separable\"}, a number of moves no legal sequence to the\n"
      "target can beat, or {\"error\": \"line L: ...\"}. Every move displaces one cube by Chebyshev distance 1,\n"
      "so k is the cheapest assignment of cubes to the cells of the target's best placement under that\n"
      "distance (up to --assignment-cubes cubes; beyond, a weaker separable bound). Exit status 0 when every\n"
      "line was answered, 2 when any was rejected.",
      {{"target", "NAME|FILE", cli::kTargetHelp},
       {"assignment-cubes", "N", "largest ensemble bounded by the exact assignment",
        std::to_string(env::MoveLowerBound::kDefaultMaxAssignmentCubes)}});
  if (!args.parse(argc, argv)) return 0;
  const env::Target target = cli::target_from_option(args.get("target"));
  const long long assignment_cubes = args.get_int("assignment-cubes");
  if (assignment_cubes < 0) throw cli::UsageError("--assignment-cubes must be >= 0");
  env::MoveLowerBound bound(target.cells, int(std::min<long long>(assignment_cubes, env::kMaxGeneratedCubes)));
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    const env::MoveBound b = bound(cli::ensemble_for_target(query, target).positions());
    return nlohmann::json{{"lower_bound", b.moves}, {"method", b.exact_assignment ? "assignment" : "separable"}};
  });
}

const bool registered =
    cli::register_command({"bound", "lower bound on the moves to a target, any N (JSON lines)", run_bound});

}  // namespace
}  // namespace cubeswarm
