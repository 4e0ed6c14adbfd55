// cubeswarm demo: a random ensemble solved optimally, written as an animation.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/describe.hpp"
#include "env/initial.hpp"
#include "env/render.hpp"
#include "env/solver.hpp"

namespace cubeswarm {
namespace {

int run_demo(int argc, char** argv) {
  cli::ArgParser args("demo",
                      "Draws a random ensemble with as many cubes as the target (SPEC §3 random growth, seeded),\n"
                      "solves it optimally (exact breadth-first search, targets of at most 11 cubes), prints the\n"
                      "number of moves and writes an animated SVG of the optimal path.",
                      {{"target", "NAME|FILE", cli::kTargetHelp, "chair"},
                       cli::swarm_option(),
                       {"seed", "N", "random seed", "1"},
                       {"out", "FILE.svg", "where to write the animation", "demo.svg"}});
  if (!args.parse(argc, argv)) return 0;
  const env::Target target = cli::target_from_option(args.get("target"), cli::swarm_from_option(args));
  if (target.size() > env::max_solver_cubes(target))
    throw cli::UsageError("target '" + target.name + "' has " + std::to_string(target.size()) +
                          " cubes; the optimal solver handles at most " + std::to_string(env::max_solver_cubes(target)));
  const long long seed = args.get_int("seed");
  const std::string out = args.get("out");

  env::Rng rng(static_cast<std::uint64_t>(seed));
  const std::vector<graph::Cell> start = env::random_growth(target, rng);
  const std::shared_ptr<const env::OptimalSolver> solver = env::cached_solver(target);
  const std::vector<env::Move> path = solver->optimal_path(start);

  std::vector<std::vector<graph::Cell>> frames{start};
  for (const env::Move& m : path) {
    frames.push_back(frames.back());
    frames.back()[m.cube] = m.to;
  }
  env::RenderOptions options;
  options.target = target.cells;
  options.isometric = target.swarm->lattice().dimension() == 3;
  options.title = std::to_string(target.size()) + " cubes to the " + target.name + ": " +
                  std::to_string(path.size()) + " moves (optimal)";
  cli::write_file_atomically(out, env::render_animation_svg(frames, options));

  std::cout << "random " << target.size() << "-cube ensemble (seed " << seed << "): " << env::describe_cells(start)
            << "\n"
            << "optimal solution to '" << target.name << "': " << path.size() << " moves ("
            << double(path.size()) / target.size() << " moves per cube)\n"
            << "wrote " << out << " (" << frames.size() << " frames)\n";
  std::cerr << "demo: searched " << solver->num_states() << " configurations in " << solver->build_seconds() << " s\n";
  return 0;
}

const bool registered =
    cli::register_command({"demo", "solve a random ensemble optimally and animate it as SVG", run_demo});

}  // namespace
}  // namespace cubeswarm
