#pragma once
// The paper's figures and tables drawn from a sweep's results table (results.json rows, see sweep.hpp):
//   fig4-success.svg, fig4-moves.svg, fig4-optimal-ratio.svg  success, moves per cube and moves / exact
//       optimum against the local radius, one panel per target, one series per family (Fig. 4);
//   fig5-return.svg, fig5-success.svg  training curves, median and quartiles over seeds (Fig. 5);
//   fig6-repair.svg  moves to repair m = 1, 3, 10 random moves, with the exact optimum (Fig. 6);
//   morph.svg  an animation chaining trained models (table → chair → line by default);
//   table1-model-sizes.md  the parameter counts of SPEC §5's layouts (Table 1), from the model files;
//   summary.md  one row per target and model: success, moves, optimal ratio, repair (medians over seeds).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ppo/evaluate.hpp"

namespace cubeswarm::study {

using ppo::ActionMode;

/// The paper's reported moves per cube of its best model (mr 5×5, two layers; paper.tex §3).
double paper_moves_per_cube(const std::string& target);  // NaN for other targets

struct StudyFigureOptions {
  std::string out_dir = "docs/figures";
  std::string runs_dir;  ///< the sweep's --out: run directories (metrics.csv, models) under run_subdir()
  std::vector<std::string> morph_targets{"table", "chair", "line"};  ///< start shape, then the models' targets
  std::string morph_model;   ///< model label (model_label()); empty = the label with the best mean success
  ActionMode morph_mode = ActionMode::kGreedy;
  double moves_min_success = 0.8;    ///< Fig. 4 shows moves only for runs at least this successful (paper)
  double repair_min_success = 0.99;  ///< Fig. 6 likewise (paper)
};

/// Writes the files listed above into options.out_dir and returns their paths. The morph is skipped
/// (and not listed) when the rows lack a trained model for one of its targets. Throws
/// std::invalid_argument for rows that lack the sweep's columns, std::runtime_error on I/O failure.
std::vector<std::string> write_study_figures(const std::vector<nlohmann::json>& rows, const StudyFigureOptions& options);

/// The scaling study's figures against the number of cubes N (issue 11, docs/SCALING.md), into out_dir:
///   scale-success.svg  greedy success; scale-moves.svg  moves per cube and per episode, with the line's
///       lower bound and planner, Sung et al. 2015's measured 0.68·n² and the O(n²) worst case (as n²);
///   scale-ratios.svg  moves / lower bound and moves / planner; scale-cost.svg  training steps and wall
///       time (rows that trained); scaling.md  every point as a table. The figures show N <= 100.
/// `rows` are sweep rows (runs on a size range are left out: their sizes are drawn by `zero_shot`);
/// `zero_shot` are `cubeswarm eval --out` results (with trained_target and the model's columns), one
/// series per training target and model. A series is one shape family (line:N, SHAPE*k) and one model.
/// Throws std::invalid_argument when a row lacks a column, or nothing is left to draw.
std::vector<std::string> write_scaling_figures(const std::vector<nlohmann::json>& rows,
                                               const std::vector<nlohmann::json>& zero_shot, const std::string& out_dir);

/// The decentralised runtime against N (issue 12, docs/swarm.md), into out_dir: swarm-parallelism.svg
/// (moves per round with a move, all episodes; success rate; makespan / moves over successes) with one
/// series per shape family and voting mode. `results` are `cubeswarm swarm` objects (target, cubes,
/// voting, gate when gated).
/// Throws std::invalid_argument when an object lacks those fields or there are none.
std::vector<std::string> write_swarm_figures(const std::vector<nlohmann::json>& results, const std::string& out_dir);

}  // namespace cubeswarm::study
