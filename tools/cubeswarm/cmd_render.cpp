// cubeswarm render: configurations from stdin to an SVG picture (one line) or animation (several lines).
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/render.hpp"

namespace cubeswarm {
namespace {

int run_render(int argc, char** argv) {
  cli::ArgParser args("render",
                      "Reads JSON lines {\"cells\": [[x, y], ...]} on stdin and writes an SVG with cube indices:\n"
                      "one line gives a picture, several lines (the same cubes, e.g. one line per move) an\n"
                      "animation with one frame per line. With --swarm pivot3d cells are [x, y, z] and the\n"
                      "picture is isometric. Any bad line is reported as 'line L: ...' with exit status 2 and\n"
                      "no file is written.",
                      {{"out", "FILE.svg", "where to write the SVG"},
                       {"target", "NAME|FILE", std::string(cli::kTargetHelp) + "; its outline is drawn (optional)"},
                       {"seconds-per-frame", "S", "animation speed", "0.6"},
                       {"title", "TEXT", "a caption above the picture"},
                       cli::swarm_option()});
  if (!args.parse(argc, argv)) return 0;
  const std::string out = args.get("out");
  env::RenderOptions options;
  options.seconds_per_frame = args.get_double("seconds-per-frame");
  if (!(options.seconds_per_frame > 0)) throw cli::UsageError("--seconds-per-frame must be positive");
  if (auto title = args.get_optional("title")) options.title = *title;
  const env::SwarmModel& swarm = cli::swarm_from_option(args);
  const int dimension = swarm.lattice().dimension();
  options.isometric = dimension == 3;
  if (auto target = args.get_optional("target")) options.target = cli::target_from_option(*target, swarm).cells;

  std::vector<std::vector<graph::Cell>> frames;
  std::string line;
  for (long long number = 1; std::getline(std::cin, line); ++number) {
    const std::string where = "line " + std::to_string(number) + ": ";
    try {
      frames.push_back(cli::ensemble_from_json(nlohmann::json::parse(line), dimension).positions());
    } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number beyond double
      std::cerr << "cubeswarm render: error: " << where << "not valid JSON (" << e.what() << ")\n";
      return 2;
    } catch (const cli::InputError& e) {
      std::cerr << "cubeswarm render: error: " << where << e.what() << "\n";
      return 2;
    }
    if (frames.back().size() != frames.front().size()) {
      std::cerr << "cubeswarm render: error: " << where << frames.back().size() << " cubes, but line 1 has "
                << frames.front().size() << " (an animation shows the same cubes in every frame)\n";
      return 2;
    }
  }
  if (frames.empty()) {
    std::cerr << "cubeswarm render: error: no configuration on stdin\n";
    return 2;
  }
  cli::write_file_atomically(out, env::render_animation_svg(frames, options));
  std::cerr << "render: wrote " << out << " (" << frames.size() << (frames.size() == 1 ? " frame)\n" : " frames)\n");
  return 0;
}

const bool registered =
    cli::register_command({"render", "configurations (JSON lines) to an SVG picture or animation", run_render});

}  // namespace
}  // namespace cubeswarm
