// cubeswarm legal: every legal move of each configuration read from stdin (SPEC §2).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/moves.hpp"

namespace cubeswarm {
namespace {

int run_legal(int argc, char** argv) {
  cli::ArgParser args("legal",
                      "Reads JSON lines {\"cells\": [[x, y], ...]} on stdin and writes one line per input line:\n"
                      "{\"moves\": [[i, d, x, y], ...]}, every legal move sorted by cube index i then action d\n"
                      "(pivot2d: 0 ccw, 1 cw; slide2d: 0-3 slide E, N, W, S, 4-7 convex NE, NW, SW, SE) with\n"
                      "its destination (x, y), or {\"error\": \"line L: ...\"}. With --swarm pivot3d cells are\n"
                      "[x, y, z] and moves [i, a, x, y, z], a as ESA's code numbers them: plane a / 2 (0 x-y,\n"
                      "1 y-z, 2 x-z), a % 2 = 0 counter-clockwise, 1 clockwise. Exit status 0 when every line\n"
                      "was answered, 2 when any was rejected.",
                      {{"radius", "R", "local connectivity check within Chebyshev radius R (default: global check)"},
                       cli::swarm_option()});
  if (!args.parse(argc, argv)) return 0;
  const env::SwarmModel& swarm = cli::swarm_from_option(args);
  env::Connectivity connectivity = env::Connectivity::global();
  if (args.has("radius")) {
    const long long r = args.get_int("radius");
    if (r < 0 || r > 1000) throw cli::UsageError("--radius must be in [0, 1000], got " + std::to_string(r));
    connectivity = env::Connectivity::local(int(r));
  }
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    const int dimension = swarm.lattice().dimension();
    const graph::Ensemble ensemble = cli::ensemble_from_json(query, dimension);
    nlohmann::json moves = nlohmann::json::array();
    for (const env::Move& m : swarm.legal_moves(ensemble, connectivity)) {
      nlohmann::json move = {m.cube, m.direction};
      for (const auto& coordinate : cli::cell_json(m.to, dimension)) move.push_back(coordinate);
      moves.push_back(move);
    }
    return nlohmann::json{{"moves", moves}};
  });
}

const bool registered = cli::register_command({"legal", "list the legal moves of configurations (JSON lines)", run_legal});

}  // namespace
}  // namespace cubeswarm
