#pragma once
// The study's tables and its morph animation, from a sweep's results table (results.json rows, see
// sweep.hpp):
//   morph.svg  an animation chaining trained models (table → chair → line by default);
//   table1-model-sizes.md  the parameter counts of SPEC §5's layouts (Table 1), from the model files;
//   summary.md  one row per target and model: success, moves, optimal ratio, repair (medians over seeds).
// The line charts (Fig. 4–6, the figures against N, training curves) are drawn by scripts/plot_figures.py
// with matplotlib; `cubeswarm figures` runs both.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ppo/evaluate.hpp"

namespace cubeswarm::study {

using ppo::ActionMode;

struct StudyFigureOptions {
  std::string out_dir = "docs/figures";
  std::string runs_dir;  ///< the sweep's --out: run directories (models) under run_subdir()
  std::vector<std::string> morph_targets{"table", "chair", "line"};  ///< start shape, then the models' targets
  std::string morph_model;   ///< model label (model_label()); empty = the label with the best mean success
  ActionMode morph_mode = ActionMode::kGreedy;
};

/// Writes the files listed above into options.out_dir and returns their paths. The morph is skipped
/// (and not listed) when the rows lack a trained model for one of its targets. Throws
/// std::invalid_argument for rows that lack the sweep's columns, std::runtime_error on I/O failure.
std::vector<std::string> write_study_figures(const std::vector<nlohmann::json>& rows, const StudyFigureOptions& options);

}  // namespace cubeswarm::study
