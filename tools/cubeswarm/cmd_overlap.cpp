// cubeswarm overlap: the overlap of each configuration read from stdin with a target (SPEC §3).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/overlap.hpp"

namespace cubeswarm {
namespace {

int run_overlap(int argc, char** argv) {
  cli::ArgParser args("overlap",
                      "Reads JSON lines {\"cells\": [[x, y], ...]} on stdin and writes one line per input line:\n"
                      "{\"overlap\": k}, the most cubes that coincide with the target over its 8 symmetries and\n"
                      "all translations, or {\"error\": \"line L: ...\"}. Exit status 0 when every line was\n"
                      "answered, 2 when any was rejected.",
                      {{"target", "NAME|FILE", cli::kTargetHelp}});
  if (!args.parse(argc, argv)) return 0;
  const env::Target target = cli::target_from_option(args.get("target"));
  env::OverlapTracker tracker(target.cells);
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    tracker.reset(cli::ensemble_for_target(query, target).positions());
    return nlohmann::json{{"overlap", tracker.value()}};
  });
}

const bool registered =
    cli::register_command({"overlap", "overlap of configurations with a target (JSON lines)", run_overlap});

}  // namespace
}  // namespace cubeswarm
