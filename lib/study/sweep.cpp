#include "study/sweep.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <ATen/Parallel.h>

#include "env/target.hpp"
#include "graph/file_io.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/metrics.hpp"
#include "ppo/trained_policy.hpp"
#include "ppo/trainer.hpp"

namespace cubeswarm::study {

using namespace cubeswarm::ppo;  // the layer below: configs, training, evaluation
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("sweep grid: " + what);
}

void require_known_keys(const json& object, const std::string& where, const std::set<std::string>& known) {
  require(object.is_object(), where + " must be a JSON object");
  for (const auto& [key, value] : object.items())
    require(known.count(key) > 0, "unknown key \"" + key + "\" in " + where);
}

int positive_int(const json& j, const std::string& where) {
  require(j.is_number_integer() && j.get<long long>() > 0 && j.get<long long>() < (1LL << 31),
          where + " must be a positive integer");
  return j.get<int>();
}

const json& non_empty_array(const json& grid, const std::string& key) {
  require(grid.contains(key), "missing \"" + key + "\"");
  const json& a = grid.at(key);
  require(a.is_array() && !a.empty(), "\"" + key + "\" must be a non-empty array");
  return a;
}

// A file or directory name made of the target's name (which may come from a user's file stem).
std::string path_safe(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return s;
}

template <class Json = json>
Json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  try {
    return Json::parse(in);
  } catch (const typename Json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

// What result.json records besides the training config, so that changing the evaluation settings
// of a grid re-evaluates its runs.
json evaluation_settings(const SweepGrid& grid) {
  constexpr int kRowFormat = 3;  // bump when the row's columns change, so that finished runs are re-tabled
  json modes = json::array();
  for (ActionMode m : grid.eval_modes) modes.push_back(to_string(m));
  json settings = {{"row_format", kRowFormat},
                   {"episodes", grid.eval_episodes},
                   {"modes", modes},
                   {"repair_perturbations", grid.repair_perturbations},
                   {"repair_episodes", grid.repair_episodes}};
  // Only when not the defaults, so that grids without them keep their finished runs' records.
  if (grid.eval_end_loops) settings["end_loops"] = true;
  if (grid.eval_planner_episodes != SweepGrid{}.eval_planner_episodes) settings["planner_episodes"] = grid.eval_planner_episodes;
  return settings;
}

// The first key whose values differ, for the message about a directory holding another run.
std::string first_difference(const json& stored, const json& planned) {
  for (const auto& [key, value] : planned.items())
    if (!stored.contains(key) || stored.at(key) != value)
      return key + " is " + (stored.contains(key) ? stored.at(key).dump() : "missing") + ", the grid has " + value.dump();
  return "extra keys";
}

bool is_file(const std::string& path) { return fs::is_regular_file(path); }

// dir/eval-<mode>.json, reused when it was written for the same settings.
json evaluation(const TrainedPolicy& policy, const SweepRun& run, const SweepGrid& grid, ActionMode mode) {
  const std::string path = run.dir + "/eval-" + to_string(mode) + ".json";
  if (is_file(path)) {
    const json stored = read_json_file(path);
    if (stored.value("episodes", -1) == grid.eval_episodes && stored.value("mode", "") == to_string(mode) &&
        stored.value("end_loops", false) == grid.eval_end_loops &&
        stored.value("planner_episodes", SweepGrid{}.eval_planner_episodes) == grid.eval_planner_episodes)
      return stored;
  }
  EvalConfig config;
  config.episodes = grid.eval_episodes;
  config.mode = mode;
  config.radius = policy.receptive_radius();
  config.end_loops = grid.eval_end_loops;
  config.planner_episodes = std::min(grid.eval_planner_episodes, grid.eval_episodes);
  json result = to_json(policy.evaluate(config));
  result["target"] = run.target;
  if (grid.eval_end_loops) result["end_loops"] = true;
  if (grid.eval_planner_episodes != SweepGrid{}.eval_planner_episodes) result["planner_episodes"] = grid.eval_planner_episodes;
  write_json_file(path, result);
  return result;
}

json repair_test(const TrainedPolicy& policy, const SweepRun& run, const SweepGrid& grid) {
  const std::string path = run.dir + "/repair.json";
  const json settings = {{"episodes", grid.repair_episodes}, {"perturbations", grid.repair_perturbations}};
  if (is_file(path)) {
    const json stored = read_json_file(path);
    if (stored.value("settings", json()) == settings) return stored;
  }
  EvalConfig config;
  config.episodes = grid.repair_episodes;
  config.mode = grid.eval_modes.front();
  config.radius = policy.receptive_radius();
  const json result = {{"settings", settings}, {"target", run.target}, {"repairs", policy.repair(config, grid.repair_perturbations)}};
  write_json_file(path, result);
  return result;
}

std::string csv_cell(const ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string quoted = "\"";
    for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  }
  return v.dump();
}

}  // namespace

std::string model_label(const gnn::ModelConfig& model) {
  std::string label = model.family + std::to_string(model.kernel);
  for (std::int64_t c : model.channels) label += "-" + std::to_string(c);
  if (model.variant != "exact") label += "-" + model.variant;
  if (model.reads_memory()) label += "-" + model.memory;
  if (model.runs) label += "-runs";
  return label;
}

std::string run_subdir(const std::string& target, const gnn::ModelConfig& model, std::uint64_t seed) {
  return path_safe(target) + "/" + model_label(model) + "/seed-" + std::to_string(seed);
}

SweepGrid sweep_grid_from_json(const json& j) {
  require_known_keys(j, "the grid", {"targets", "models", "seeds", "steps", "train", "eval", "repair"});
  SweepGrid grid;
  std::set<std::string> names;
  // The grid's swarm is its train block's (every model of the grid is for it).
  const env::SwarmModel* swarm = &env::pivot2d();
  if (j.contains("train") && j["train"].is_object() && j["train"].contains("swarm")) {
    require(j["train"]["swarm"].is_string(), "train.swarm must be a string");
    try {
      swarm = &env::swarm_model(j["train"]["swarm"].get<std::string>());
    } catch (const std::invalid_argument& e) {
      require(false, std::string("train.swarm: ") + e.what());
    }
  }
  for (std::size_t i = 0; i < non_empty_array(j, "targets").size(); ++i) {
    const json& t = j["targets"][i];
    const std::string where = "targets[" + std::to_string(i) + "]";
    require(t.is_string(), where + " must be a string (a built-in name or a shape file)");
    std::string name;
    try {
      const std::vector<env::Target> sizes = env::resolve_targets(t.get<std::string>(), *swarm);
      name = sizes.size() == 1 ? sizes.front().name : t.get<std::string>();
    } catch (const std::invalid_argument& e) {
      require(false, where + ": " + e.what());
    }
    require(names.insert(name).second, where + ": target \"" + name + "\" appears twice");
    grid.targets.push_back(t.get<std::string>());
  }
  std::set<std::string> labels;
  for (std::size_t i = 0; i < non_empty_array(j, "models").size(); ++i) {
    const std::string where = "models[" + std::to_string(i) + "]";
    try {
      grid.models.push_back(gnn::ModelConfig::from_json(j["models"][i]));
    } catch (const std::invalid_argument& e) {
      require(false, where + ": " + e.what());
    }
    require(labels.insert(model_label(grid.models.back())).second, where + " appears twice");
  }
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < non_empty_array(j, "seeds").size(); ++i) {
    const json& s = j["seeds"][i];
    require(s.is_number_integer() && s.get<long long>() >= 0, "seeds[" + std::to_string(i) + "] must be a non-negative integer");
    require(seeds.insert(s.get<std::uint64_t>()).second, "seed " + s.dump() + " appears twice");
    grid.seeds.push_back(s.get<std::uint64_t>());
  }
  if (j.contains("steps")) {
    const json& steps = j["steps"];
    if (steps.is_number()) {
      const int n = positive_int(steps, "\"steps\"");
      for (const std::string& name : names) grid.steps[name] = n;
    } else {
      require(steps.is_object(), "\"steps\" must be a number or an object {target name: steps}");
      for (const auto& [name, n] : steps.items()) {
        require(names.count(name) > 0, "\"steps\" names \"" + name + "\", which is not among the targets");
        grid.steps[name] = positive_int(n, "steps." + name);
      }
    }
  }
  if (j.contains("train")) {
    grid.train = j["train"];
    require(grid.train.is_object(), "\"train\" must be an object of training config keys");
    for (const char* key : {"target", "model", "seed", "total_steps"})
      require(!grid.train.contains(key), std::string("\"train\" must not set \"") + key +
                                             "\" (the grid sets it per run; use targets, models, seeds, steps)");
    try {
      validate(train_config_from_json(grid.train));
    } catch (const std::invalid_argument& e) {
      require(false, std::string("\"train\": ") + e.what());
    }
  }
  if (j.contains("eval")) {
    const json& e = j["eval"];
    require_known_keys(e, "\"eval\"", {"episodes", "modes", "end_loops", "planner_episodes"});
    if (e.contains("episodes")) grid.eval_episodes = positive_int(e["episodes"], "eval.episodes");
    if (e.contains("end_loops")) {
      require(e["end_loops"].is_boolean(), "eval.end_loops must be true or false");
      grid.eval_end_loops = e["end_loops"].get<bool>();
    }
    if (e.contains("planner_episodes")) {
      require(e["planner_episodes"].is_number_integer() && e["planner_episodes"].get<long long>() >= 0 &&
                  e["planner_episodes"].get<long long>() <= 1000000,
              "eval.planner_episodes must be a whole number >= 0");
      grid.eval_planner_episodes = e["planner_episodes"].get<int>();
    }
    if (e.contains("modes")) {
      require(e["modes"].is_array() && !e["modes"].empty(), "eval.modes must be a non-empty array");
      grid.eval_modes.clear();
      for (const json& m : e["modes"]) {
        require(m.is_string(), "eval.modes holds " + m.dump() + ", not a mode name");
        try {
          grid.eval_modes.push_back(parse_action_mode(m.get<std::string>()));
        } catch (const std::invalid_argument& error) {
          require(false, std::string("eval.modes: ") + error.what());
        }
      }
    }
  }
  if (j.contains("repair")) {
    const json& r = j["repair"];
    require_known_keys(r, "\"repair\"", {"perturbations", "episodes"});
    if (r.contains("episodes")) grid.repair_episodes = positive_int(r["episodes"], "repair.episodes");
    if (r.contains("perturbations")) {
      require(r["perturbations"].is_array(), "repair.perturbations must be an array (empty: no repair test)");
      grid.repair_perturbations.clear();
      for (const json& m : r["perturbations"]) grid.repair_perturbations.push_back(positive_int(m, "repair.perturbations[]"));
    }
  }
  return grid;
}

std::vector<SweepRun> plan_sweep(const std::vector<SweepGrid>& grids, const std::string& out_dir) {
  std::vector<SweepRun> runs;
  std::map<std::string, std::size_t> grid_of_dir;
  for (std::size_t g = 0; g < grids.size(); ++g) {
    const auto grid = std::make_shared<const SweepGrid>(grids[g]);
    const TrainConfig base = train_config_from_json(grid->train);
    for (const std::string& target_spec : grid->targets) {
      const std::vector<env::Target> sizes = env::resolve_targets(target_spec, env::swarm_model(base.swarm));
      const std::string target_name = sizes.size() == 1 ? sizes.front().name : target_spec;
      for (const gnn::ModelConfig& model : grid->models)
        for (std::uint64_t seed : grid->seeds) {
          SweepRun run;
          run.index = int(runs.size());
          run.target = target_name;
          run.dir = out_dir + "/" + run_subdir(target_name, model, seed);
          run.config = base;
          run.config.target = target_spec;
          run.config.model = model;
          set_swarm(run.config, base.swarm);
          run.config.seed = seed;
          const auto steps = grid->steps.find(target_name);
          run.config.total_steps = steps == grid->steps.end() ? 0 : steps->second;
          run.config = with_target_budget(run.config, sizes);
          run.grid = grid;
          // Two grids evaluating one directory with different settings would redo each other's work.
          // (Within a grid, sweep_grid_from_json already refuses repeated targets, models and seeds.)
          if (const auto [it, inserted] = grid_of_dir.emplace(run.dir, g); !inserted)
            throw std::invalid_argument("grids " + std::to_string(it->second + 1) + " and " + std::to_string(g + 1) +
                                        " both plan " + run.dir + " (a run belongs to one grid)");
          runs.push_back(std::move(run));
        }
    }
  }
  return runs;
}

// The run's row when dir/result.json was written for this grid's settings (one read for the check and the row).
std::optional<ordered_json> finished_row(const SweepRun& run) {
  const std::string path = run.dir + "/result.json";
  if (!is_file(path)) return std::nullopt;
  const ordered_json stored = read_json_file<ordered_json>(path);
  if (stored.value("train_config", ordered_json()) != ordered_json(to_json(run.config)) ||
      stored.value("evaluation", ordered_json()) != ordered_json(evaluation_settings(*run.grid)))
    return std::nullopt;
  return stored.at("row");
}

bool run_finished(const SweepRun& run) { return finished_row(run).has_value(); }

void execute_run(const SweepRun& run, bool progress) {
  const SweepGrid& grid = *run.grid;
  // Evaluations at the run's thread count too, also when an earlier process did the training:
  // results are reproducible per thread count, and a resumed sweep must give the same table.
  at::set_num_threads(run.config.threads);
  const json planned = to_json(run.config);
  const std::string config_path = run.dir + "/config.json";
  const bool trained = is_file(trained_model_dir(run.dir) + "/model.json");
  if (is_file(config_path)) {
    const json stored = read_json_file(config_path);
    if (stored != planned)
      throw std::runtime_error(run.dir + " holds a run with a different training config (" +
                               first_difference(stored, planned) + "); move it away or use another --out");
  }
  if (!trained) {
    TrainOptions options;
    options.out_dir = run.dir;
    options.resume = fs::exists(run.dir + "/checkpoints/latest");
    options.progress = progress;
    if (progress) std::fprintf(stderr, "[sweep] run %d: %s training in %s\n", run.index, options.resume ? "resumes" : "starts", run.dir.c_str());
    train(run.config, options);
  }

  if (progress) std::fprintf(stderr, "[sweep] run %d: evaluating %s\n", run.index, run.dir.c_str());
  const TrainedPolicy policy(run.dir);
  const json model = read_json_file(trained_model_dir(run.dir) + "/model.json");
  const std::vector<UpdateLog> log = read_metrics_csv(run.dir + "/metrics.csv", 1 << 30);
  const gnn::ModelConfig& m = run.config.model;
  std::string channels;
  for (std::int64_t c : m.channels) channels += (channels.empty() ? "" : "-") + std::to_string(c);
  ordered_json row = {{"target", run.target},
              {"cubes", policy.target().size()},
              {"family", m.family},
              {"kernel", m.kernel},
              {"channels", channels},
              {"variant", m.variant},
              {"memory", m.memory},
              {"runs", m.runs},
              {"layers", m.num_kxk_layers()},
              {"radius", policy.receptive_radius()},
              {"parameters", model.at("parameters")},
              {"seed", run.config.seed},
              {"steps", run.config.total_steps},
              {"threads", run.config.threads},
              {"train_seconds", log.empty() ? json(nullptr) : json(log.back().seconds)},
              {"labelled_states", log.empty() ? json(nullptr) : json(log.back().labelled_states)}};
  // With model selection (select_every) the evaluated model is the update it chose.
  if (fs::exists(run.dir + "/selection.json")) {
    const json selection = read_json_file(run.dir + "/selection.json");
    row["selected_update"] = selection.at("selected_update");
    row["validation_success"] = selection.at("selected_success");
    if (selection.contains("selected_from")) row["selected_from"] = selection.at("selected_from");  // select_average
  }
  for (std::size_t k = 0; k < grid.eval_modes.size(); ++k) {
    const json e = evaluation(policy, run, grid, grid.eval_modes[k]);
    if (k == 0) {
      for (const char* key : {"success_rate", "moves_per_cube", "optimal_moves_per_cube", "optimal_ratio",
                              "optimal_move_share", "globally_illegal_moves", "stuck_episodes"})
        row[key] = e.at(key);
      // Above 11 cubes: against the lower bound and the planner (docs/env.md).
      for (const char* key : {"lower_bound_ratio", "planner_ratio", "planner_moves_per_cube",
                              "moves_per_cube_planner_starts", "planner_starts",
                              "planner_failures", "frozen_starts", "looped_episodes"})
        if (e.contains(key)) row[key] = e.at(key);
    } else {
      const std::string suffix = "_" + to_string(grid.eval_modes[k]);
      for (const char* key : {"success_rate", "moves_per_cube", "optimal_ratio"}) row[key + suffix] = e.at(key);
    }
  }
  if (!grid.repair_perturbations.empty()) {
    const double N = policy.target().size();
    const json repairs = repair_test(policy, run, grid);
    for (const json& r : repairs.at("repairs")) {
      const std::string m_suffix = "_m" + r.at("perturbation").dump();
      row["repair_success" + m_suffix] = r.at("success_rate");
      row["repair_moves" + m_suffix] = r.at("moves");
      row["repair_optimal_moves" + m_suffix] =
          r.at("optimal_moves_per_cube").is_number() ? json(r.at("optimal_moves_per_cube").get<double>() * N) : json(nullptr);
      row["repair_ratio" + m_suffix] = r.at("optimal_ratio");
    }
  }
  row["dir"] = run.dir;
  const ordered_json result = {{"train_config", planned}, {"evaluation", evaluation_settings(grid)}, {"row", row}};
  write_file_atomically(run.dir + "/result.json", result.dump(1) + "\n");
  if (progress)
    std::fprintf(stderr, "[sweep] run %d done: success %.1f%%, %s moves per cube\n", run.index,
                 100 * row["success_rate"].get<double>(), row["moves_per_cube"].dump().c_str());
}

std::vector<ordered_json> collect_results(const std::vector<SweepRun>& runs) {
  std::vector<ordered_json> rows;
  for (const SweepRun& run : runs)
    if (std::optional<ordered_json> row = finished_row(run)) rows.push_back(std::move(*row));
  return rows;
}

void write_results(const std::string& out_dir, const std::vector<ordered_json>& rows, int runs_planned) {
  // Columns in the order of first appearance, so that every row's keys are present.
  std::vector<std::string> columns;
  std::set<std::string> seen;
  for (const ordered_json& row : rows)
    for (const auto& [key, value] : row.items())
      if (seen.insert(key).second) columns.push_back(key);
  std::ostringstream csv;
  for (std::size_t c = 0; c < columns.size(); ++c) csv << (c ? "," : "") << columns[c];
  csv << "\n";
  for (const ordered_json& row : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      csv << (c ? "," : "") << (row.contains(columns[c]) ? csv_cell(row.at(columns[c])) : "");
    csv << "\n";
  }
  fs::create_directories(out_dir);
  write_file_atomically(out_dir + "/results.csv", csv.str());
  const ordered_json table = {{"runs_planned", runs_planned}, {"runs_finished", rows.size()}, {"rows", rows}};
  write_file_atomically(out_dir + "/results.json", table.dump(1) + "\n");
}

std::string slurm_script(const std::string& command, const std::string& out_dir, int runs, int threads) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# cubeswarm sweep as a Slurm job array: one task per run (finished runs return at once).\n"
    << "# Submit with `sbatch " << out_dir << "/sweep.slurm`; when all tasks are done, run\n"
    << "#   " << command << " --collect\n"
    << "# to write " << out_dir << "/results.csv and results.json.\n"
    << "#SBATCH --job-name=cubeswarm-sweep\n"
    << "#SBATCH --array=0-" << runs - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << threads << "\n"
    << "#SBATCH --output=" << out_dir << "/slurm/%A_%a.log\n"
    << "set -euo pipefail\n"
    << "exec " << command << " --only \"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

}  // namespace cubeswarm::study
