// cubeswarm figures: the paper's figures and tables (Fig. 4, 5, 6, a morph, Table 1) from a sweep's
// results table.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cubeswarm/cli.hpp"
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
      "summary.md. Training curves and the morph read the run directories (metrics.csv, model/) under --runs.\n"
      "--scaling draws the figures against the number of cubes instead (scale-*.svg, scaling.md; docs/SCALING.md)\n"
      "from one or more results tables and the `cubeswarm eval --out` files in --zero-shot.\n"
      "Prints {\"written\": [paths]} on stdout.",
      {{"results", "FILE.json[,…]", "results.json written by cubeswarm sweep (several with --scaling)", "runs/sweep/results.json"},
       {"scaling", "", "figures against N: success, moves, moves / lower bound and / planner, training cost"},
       {"swarm", "DIR", "the decentralised runtime against N from the `cubeswarm swarm` results DIR/scale-*.json (docs/swarm.md)"},
       {"zero-shot", "DIR", "with --scaling: eval results (eval --out) of models run on other sizes, *.json"},
       {"runs", "DIR", "the sweep's --out holding the run directories (default: the folder of --results)"},
       {"out", "DIR", "where the figures go", "docs/figures"},
       {"morph", "FROM,T1,...", "start shape (name or file) and the target names whose models run in turn ('none': no morph)", "table,chair,line"},
       {"morph-model", "LABEL", "model label of the morph (e.g. cnn3-1-64-512-32; default: best mean success)"},
       {"mode", "greedy|sample|unstuck", "action choice of the morph", "greedy"}});
  if (!args.parse(argc, argv)) return 0;
  auto read_json = [](const std::string& path, const std::string& what) {
    try {
      return nlohmann::json::parse(cli::read_file(path));
    } catch (const nlohmann::json::exception& e) {
      throw cli::InputError(what + " " + path + " is not valid JSON: " + e.what());
    }
  };
  auto rows_of = [&](const std::string& path) {
    const nlohmann::json results = read_json(path, "--results");
    if (!results.is_object() || !results.contains("rows") || !results["rows"].is_array())
      throw cli::InputError("--results " + path + " has no \"rows\" array (is it a sweep's results.json?)");
    return results["rows"].get<std::vector<nlohmann::json>>();
  };
  if (auto dir = args.get_optional("swarm")) {
    std::vector<std::string> paths;
    for (const auto& entry : std::filesystem::directory_iterator(*dir))
      if (entry.path().extension() == ".json" && entry.path().filename().string().rfind("scale-", 0) == 0) paths.push_back(entry.path().string());
    std::sort(paths.begin(), paths.end());
    std::vector<nlohmann::json> results;
    for (const std::string& path : paths) results.push_back(read_json(path, "--swarm file"));
    std::vector<std::string> written;
    try {
      written = study::write_swarm_figures(results, args.get("out"));
    } catch (const std::invalid_argument& e) {
      throw cli::InputError(std::string("--swarm: ") + e.what());
    }
    std::cout << nlohmann::json{{"written", written}}.dump() << "\n";
    return 0;
  }
  if (args.has("scaling")) {
    std::vector<nlohmann::json> rows, zero_shot;
    std::stringstream list(args.get("results"));
    for (std::string path; std::getline(list, path, ',');)
      for (nlohmann::json& row : rows_of(path)) rows.push_back(std::move(row));
    if (args.has("zero-shot")) {
      std::vector<std::string> paths;
      for (const auto& entry : std::filesystem::directory_iterator(args.get("zero-shot")))
        if (entry.path().extension() == ".json") paths.push_back(entry.path().string());
      std::sort(paths.begin(), paths.end());
      for (const std::string& path : paths) zero_shot.push_back(read_json(path, "--zero-shot file"));
    }
    std::vector<std::string> written;
    try {
      written = study::write_scaling_figures(rows, zero_shot, args.get("out"));
    } catch (const std::invalid_argument& e) {
      throw cli::InputError(std::string("--scaling: ") + e.what());
    }
    std::cout << nlohmann::json{{"written", written}}.dump() << "\n";
    return 0;
  }
  const std::string results_path = args.get("results");
  const std::vector<nlohmann::json> rows = rows_of(results_path);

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
  std::vector<std::string> written;
  try {
    written = study::write_study_figures(rows, options);
  } catch (const std::invalid_argument& e) {
    throw cli::InputError("--results " + results_path + ": " + e.what());
  }
  std::cout << nlohmann::json{{"written", written}}.dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"figures", "draw the study's figures and tables from sweep results", run_figures});

}  // namespace
}  // namespace cubeswarm
