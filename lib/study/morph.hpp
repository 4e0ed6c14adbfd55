#pragma once
// Morphing (SPEC §7): start in one shape and run trained models of other targets one after the other,
// each from where the previous one left the ensemble.
#include <optional>
#include <string>
#include <vector>

#include "env/target.hpp"
#include "graph/cell.hpp"
#include "ppo/evaluate.hpp"

namespace cubeswarm::study {

using ppo::EvalConfig;

struct MorphStage {
  std::string model_dir, target;
  bool success = false;
  int moves = 0;
};

struct MorphResult {
  std::vector<std::vector<graph::Cell>> frames;  ///< every configuration, the start included
  std::vector<MorphStage> stages;                ///< one per model run (the chain stops at a failure)
  std::string title;                             ///< "table → chair (14) → line (12)"
};

/// One episode per model (up to its target's S_max) with `config`'s mode and seed; masks at `radius`,
/// or at each model's receptive-field radius when it is not given. Throws std::invalid_argument when a
/// model's target has a different number of cubes than `from`.
MorphResult morph_chain(const env::Target& from, const std::vector<std::string>& model_dirs, EvalConfig config,
                        std::optional<int> radius);

}  // namespace cubeswarm::study
