#pragma once
// A grid of training runs (target × model × seed) with their evaluations (SPEC §7), each run in its
// own directory, resumable at any point, and one results table for the whole grid. The command line
// (`cubeswarm sweep`) runs the plan in-process, in parallel child processes, or as a Slurm job array.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gnn/model_config.hpp"
#include "ppo/config.hpp"
#include "ppo/evaluate.hpp"

namespace cubeswarm::study {

using ppo::ActionMode;
using ppo::TrainConfig;

/// The grid file, e.g.
///   {"targets": ["line", "table"], "seeds": [0, 1, 2],
///    "models": [{"family": "cnn", "kernel": 3, "channels": [1, 64, 512, 32]}],
///    "steps": {"line": 40000}, "train": {"threads": 1},
///    "eval": {"episodes": 500, "modes": ["greedy", "sample"]},
///    "repair": {"perturbations": [1, 3, 10], "episodes": 500}}
/// Only targets, models and seeds are required.
struct SweepGrid {
  std::vector<std::string> targets;          ///< what `train --target` takes (names, specs, files, line:A-B)
  std::vector<gnn::ModelConfig> models;
  std::vector<std::uint64_t> seeds;
  std::map<std::string, long long> steps;    ///< per target; absent = the target's budget (SPEC §3)
  nlohmann::json train = nlohmann::json::object();  ///< TrainConfig keys shared by every run (not target, model, seed)
  int eval_episodes = 500;
  std::vector<ActionMode> eval_modes{ActionMode::kGreedy};  ///< the first gives the table's main columns
  bool eval_end_loops = false;                ///< EvalConfig::end_loops (eval.end_loops)
  int eval_planner_episodes = 50;             ///< EvalConfig::planner_episodes above 11 cubes (eval.planner_episodes)
  std::vector<int> repair_perturbations{1, 3, 10};  ///< m of the repair test (empty: none)
  int repair_episodes = 500;
};

/// Parses and checks a grid; throws std::invalid_argument naming the field (unknown keys included).
SweepGrid sweep_grid_from_json(const nlohmann::json& j);

/// "cnn3-1-64-512-32" (and "-paper" for the paper's mr variant): the model's directory name.
std::string model_label(const gnn::ModelConfig& model);

/// "<target>/<model label>/seed-<s>": where a run lives under the sweep's output directory (the target's
/// name with characters other than letters, digits, '-', '_' and '.' replaced by '_').
std::string run_subdir(const std::string& target, const gnn::ModelConfig& model, std::uint64_t seed);

struct SweepRun {
  int index = 0;          ///< position in the plan (the Slurm array index)
  std::string dir;        ///< OUT/<target>/<model label>/seed-<s>
  std::string target;     ///< the target's name
  TrainConfig config;     ///< with the target's budgets filled in (as config.json holds it)
  std::shared_ptr<const SweepGrid> grid;  ///< the grid that planned it: its evaluation settings
};

/// Every run of the grids, one grid after the other (a study made of several grids, e.g. a first grid
/// and its extension, shares one results table); within a grid targets outermost, then models, then
/// seeds. Throws std::invalid_argument when two grids plan the same run directory.
std::vector<SweepRun> plan_sweep(const std::vector<SweepGrid>& grids, const std::string& out_dir);

/// The run's row is in dir/result.json, for its grid's evaluation settings.
bool run_finished(const SweepRun& run);

/// Trains the run (resuming from its latest checkpoint, or skipping when the model is already there),
/// evaluates it in every mode, runs the repair test and writes dir/result.json last. Throws
/// std::runtime_error when dir holds a run with a different training config.
void execute_run(const SweepRun& run, bool progress);

/// The rows of the finished runs, in plan order. A row has target, cubes, family, kernel, channels,
/// variant, layers, radius, parameters, seed, steps, threads, train_seconds, labelled_states (with model
/// selection then selected_update and validation_success); for the first mode
/// success_rate, moves_per_cube, optimal_moves_per_cube, optimal_ratio, globally_illegal_moves,
/// stuck_episodes; for the others success_rate_<mode>, moves_per_cube_<mode>, optimal_ratio_<mode>;
/// per repair m: repair_success_m<m>, repair_moves_m<m>, repair_optimal_moves_m<m>, repair_ratio_m<m>;
/// and dir, in that order. Missing numbers (no success, no optimum) are null.
std::vector<nlohmann::ordered_json> collect_results(const std::vector<SweepRun>& runs);

/// out_dir/results.csv and out_dir/results.json ({"runs_planned", "runs_finished", "rows"}), atomically.
void write_results(const std::string& out_dir, const std::vector<nlohmann::ordered_json>& rows, int runs_planned);

/// A Slurm job-array script: one array task per run, each `<command> --only $SLURM_ARRAY_TASK_ID`,
/// with `threads` CPUs per task and logs in out_dir/slurm/.
std::string slurm_script(const std::string& command, const std::string& out_dir, int runs, int threads);

}  // namespace cubeswarm::study
