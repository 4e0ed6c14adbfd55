// cubeswarm morph: start in one target shape and run the models of other targets one after the other
// (SPEC §7), writing the whole reconfiguration as one animation.
#include <iostream>
#include <sstream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/eval_options.hpp"
#include "cubeswarm/target_option.hpp"
#include "env/render.hpp"
#include "study/morph.hpp"

namespace cubeswarm {
namespace {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

int run_morph(int argc, char** argv) {
  std::vector<cli::Option> options = {{"from", "NAME|FILE", "the shape the ensemble starts in"},
                                      {"models", "A,B,...", "trained model directories, run in this order"},
                                      {"out", "FILE.svg", "animation of the whole chain"},
                                      cli::swarm_option()};
  for (cli::Option& o : cli::policy_run_options()) options.push_back(o);
  cli::ArgParser args("morph",
                      "Starts in the --from shape and runs each model (one episode, up to its target's S_max) from\n"
                      "where the previous one left the ensemble. Prints one JSON object with a row per stage\n"
                      "(target, success, moves) and writes the animation. A stage that fails ends the chain.\n"
                      "Every model must be for the --swarm of the start shape.",
                      options);
  if (!args.parse(argc, argv)) return 0;
  const env::Target from = cli::target_from_option(args.get("from"), cli::swarm_from_option(args));
  const std::vector<std::string> dirs = split_list(args.get("models"));
  if (dirs.empty()) throw cli::UsageError("--models needs at least one model directory");
  const std::string out = args.get("out");

  const ppo::EvalConfig config = cli::eval_config_from_args(args, -1);
  std::optional<int> radius;
  if (args.has("radius")) radius = config.radius;
  study::MorphResult morph;
  try {
    morph = study::morph_chain(from, dirs, config, radius);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  env::RenderOptions render;
  render.title = morph.title;
  render.seconds_per_frame = 0.25;
  render.isometric = from.swarm->lattice().dimension() == 3;
  cli::write_file_atomically(out, env::render_animation_svg(morph.frames, render));
  nlohmann::json stages = nlohmann::json::array();
  for (const study::MorphStage& s : morph.stages)
    stages.push_back({{"model", s.model_dir}, {"target", s.target}, {"success", s.success}, {"moves", s.moves}});
  std::cout << nlohmann::json{{"from", from.name}, {"stages", stages}, {"frames", morph.frames.size()}, {"out", out}}.dump()
            << "\n";
  return 0;
}

const bool registered =
    cli::register_command({"morph", "chain models of different targets and animate the morph (SPEC §7)", run_morph});

}  // namespace
}  // namespace cubeswarm
