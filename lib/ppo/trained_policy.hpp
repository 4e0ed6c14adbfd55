#pragma once
// A trained model directory (written by train()) opened for evaluation, behind an interface free of
// LibTorch so that the command-line tools compile without its headers.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/target.hpp"
#include "ppo/config.hpp"
#include "ppo/evaluate.hpp"

namespace cubeswarm::ppo {

class TrainedPolicy {
 public:
  /// Reads dir/config.json and the model in dir/model; or, for a model directory of a run (RUN/model,
  /// RUN/last-model: it holds model.json), that model with RUN/config.json. Throws std::runtime_error or
  /// std::invalid_argument naming the missing or malformed file.
  explicit TrainedPolicy(const std::string& dir);
  ~TrainedPolicy();

  const TrainConfig& config() const;
  const env::Target& target() const;
  int receptive_radius() const;
  /// evaluate() on the model's own target; config.max_steps = 0 takes the training episode length.
  EvalSummary evaluate(EvalConfig config) const;
  /// evaluate() on any target (the network takes any number of cubes with the same weights);
  /// config.max_steps = 0 takes that target's S_max.
  EvalSummary evaluate_on(const env::Target& target, const EvalConfig& config) const;
  /// The repair test (SPEC §7, the paper's Fig. 6): for each m, `config` from the target perturbed by m
  /// random moves. One to_json(summary) row per m, plus "moves" (mean over successes, null if none).
  nlohmann::json repair(EvalConfig config, const std::vector<int>& perturbations) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cubeswarm::ppo
