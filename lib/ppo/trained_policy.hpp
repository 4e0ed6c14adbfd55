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
  /// `ensemble`: more such directories whose networks act with dir's as one policy, on their mean logits
  /// (gnn/policy_ensemble.hpp); config() and target() stay dir's, and the members must act for its swarm.
  explicit TrainedPolicy(const std::string& dir, const std::vector<std::string>& ensemble = {});
  ~TrainedPolicy();

  const TrainConfig& config() const;
  const env::Target& target() const;
  int receptive_radius() const;  // the largest member's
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

/// The mirror image of the network of `dir` (a run directory or a model directory of one, as
/// TrainedPolicy reads it; gnn/mirror.hpp) written as a run directory: out_dir/config.json (the run's)
/// and out_dir/model. Returns the model's metadata. Throws as TrainedPolicy, and std::invalid_argument
/// for a network that has no mirror image to derive (mr, other swarms).
nlohmann::json write_mirrored_run(const std::string& dir, const std::string& out_dir);

}  // namespace cubeswarm::ppo
