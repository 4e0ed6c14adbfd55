// cubeswarm figures: the paper's figures and tables (Fig. 4, 5, 6, a morph, Table 1) from a sweep's
// results table; the figures against N and training curves. The line charts come from
// scripts/plot_figures.py (matplotlib), the tables and the morph from lib/study.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/plot_script.hpp"
#include "study/study_figures.hpp"

namespace cubeswarm {
namespace {

int run_figures(int argc, char** argv) {
  cli::ArgParser args(
      "figures",
      "Draws the study's figures from the results table of `cubeswarm sweep` into --out: fig4-success.svg,\n"
      "fig4-moves.svg, fig4-optimal-ratio.svg (against the local radius), fig5-return.svg, fig5-success.svg\n"
      "(training curves, median and quartiles over seeds), fig6-repair.svg (repair moves for each m),\n"
      "morph.svg (the --morph chain with the best run of --morph-model per target), table1-model-sizes.md and\n"
      "summary.md. Training curves read the run directories' metrics.csv under --runs, the morph their models.\n"
      "--scaling draws the figures against the number of cubes instead (scale-*.svg, scaling.md; docs/SCALING.md)\n"
      "from one or more results tables and the `cubeswarm eval --out` files in --zero-shot; --swarm the\n"
      "decentralised runtime; --curve a training run's curve.svg from its metrics.csv; --compare runs side by\n"
      "side (greedy validation and sampled random-growth success against steps, labelled by the settings that\n"
      "differ) into --out/NAME.svg.\n"
      "The line charts are drawn by scripts/plot_figures.py with matplotlib (Debian's python3-matplotlib,\n"
      "installed by scripts/setup; CUBESWARM_PYTHON names another Python); the tables and the morph by cubeswarm.\n"
      "Prints {\"written\": [paths]} on stdout.",
      {{"results", "FILE.json[,…]", "results.json written by cubeswarm sweep (several with --scaling)", "runs/sweep/results.json"},
       {"scaling", "", "figures against N: success, moves, moves / lower bound and / planner, training cost"},
       {"swarm", "DIR", "the decentralised runtime against N from the `cubeswarm swarm` results DIR/scale-*.json (docs/swarm.md)"},
       {"curve", "RUN[,…]", "RUN/curve.svg (success, return, episode length, validations of model selection, demonstrations, start distribution) from RUN/metrics.csv"},
       {"compare", "RUN,RUN[,…]", "training runs side by side into --out/NAME.svg (seeds or settings of one study)"},
       {"name", "NAME", "with --compare: the figure's file name without .svg", "compare"},
       {"zero-shot", "DIR", "with --scaling: eval results (eval --out) of models run on other sizes, *.json"},
       {"runs", "DIR", "the sweep's --out holding the run directories (default: the folder of --results)"},
       {"out", "DIR", "where the figures go", "docs/figures"},
       {"morph", "FROM,T1,...", "start shape (name or file) and the target names whose models run in turn ('none': no morph)", "table,chair,line"},
       {"morph-model", "LABEL", "model label of the morph (e.g. cnn3-1-64-512-32; default: best mean success)"},
       {"mode", "greedy|sample|unstuck", "action choice of the morph", "greedy"}});
  if (!args.parse(argc, argv)) return 0;
  auto print_written = [](const std::vector<std::string>& written) {
    std::cout << nlohmann::json{{"written", written}}.dump() << "\n";
    return 0;
  };
  // The script's arguments, then the run directories of a comma-separated list.
  auto draw_runs = [&](std::vector<std::string> arguments, const std::string& runs) {
    std::stringstream list(runs);
    for (std::string run; std::getline(list, run, ',');) arguments.push_back(run);
    return print_written(cli::run_plot_script(arguments));
  };
  if (auto runs = args.get_optional("curve")) return draw_runs({"curve"}, *runs);
  if (auto runs = args.get_optional("compare"))
    return draw_runs({"compare", "--out", args.get("out"), "--name", args.get("name")}, *runs);
  if (auto dir = args.get_optional("swarm"))
    return print_written(cli::run_plot_script({"swarm", "--results", *dir, "--out", args.get("out")}));
  if (args.has("scaling")) {
    std::vector<std::string> arguments{"scaling", "--results", args.get("results"), "--out", args.get("out")};
    if (args.has("zero-shot")) arguments.insert(arguments.end(), {"--zero-shot", args.get("zero-shot")});
    return print_written(cli::run_plot_script(arguments));
  }
  const std::string results_path = args.get("results");
  nlohmann::json results;
  try {
    results = nlohmann::json::parse(cli::read_file(results_path));
  } catch (const nlohmann::json::exception& e) {
    throw cli::InputError("--results " + results_path + " is not valid JSON: " + e.what());
  }
  if (!results.is_object() || !results.contains("rows") || !results["rows"].is_array())
    throw cli::InputError("--results " + results_path + " has no \"rows\" array (is it a sweep's results.json?)");
  const std::vector<nlohmann::json> rows = results["rows"].get<std::vector<nlohmann::json>>();

  study::StudyFigureOptions options;
  options.out_dir = args.get("out");
  options.runs_dir = args.has("runs") ? args.get("runs") : std::filesystem::path(results_path).parent_path().string();
  if (options.runs_dir.empty()) options.runs_dir = ".";
  options.morph_targets.clear();
  if (args.get("morph") != "none") {
    std::stringstream list(args.get("morph"));
    for (std::string t; std::getline(list, t, ',');) options.morph_targets.push_back(t);
    if (options.morph_targets.size() < 2) throw cli::UsageError("--morph needs a start shape and at least one target");
  }
  if (args.has("morph-model")) options.morph_model = args.get("morph-model");
  try {
    options.morph_mode = ppo::parse_action_mode(args.get("mode"));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--mode: ") + e.what());
  }
  // The charts first: without the plotting tool (or with rows it cannot draw) nothing is written.
  std::vector<std::string> written =
      cli::run_plot_script({"study", "--results", results_path, "--runs", options.runs_dir, "--out", options.out_dir});
  try {
    for (const std::string& path : study::write_study_figures(rows, options)) written.push_back(path);
  } catch (const std::invalid_argument& e) {
    throw cli::InputError("--results " + results_path + ": " + e.what());
  }
  return print_written(written);
}

const bool registered = cli::register_command({"figures", "draw the study's figures and tables from sweep results", run_figures});

}  // namespace
}  // namespace cubeswarm
