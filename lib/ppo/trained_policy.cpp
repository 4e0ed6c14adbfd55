#include "ppo/trained_policy.hpp"

#include <filesystem>

#include "gnn/model_io.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/checkpoint.hpp"

namespace cubeswarm::ppo {
namespace fs = std::filesystem;

struct TrainedPolicy::Impl {
  TrainConfig config;
  env::Target target;
  gnn::PolicyNet net;
};

TrainedPolicy::TrainedPolicy(const std::string& dir) {
  // A run directory, or a model directory of one (RUN/model, RUN/last-model) with the run's config.
  fs::path model_dir(dir);
  if (!model_dir.has_filename()) model_dir = model_dir.parent_path();  // "RUN/last-model/"
  const bool in_run = fs::exists(model_dir / "model.json");
  const std::string run_dir = in_run ? model_dir.parent_path().string() : dir;
  TrainConfig config = load_train_config(run_dir.empty() ? "." : run_dir);
  // A model trained on a range of sizes opens with its largest (eval --target picks any other).
  env::Target target = env::largest_target(env::resolve_targets(config.target, env::swarm_model(config.swarm)));
  impl_ = std::make_unique<Impl>(
      Impl{std::move(config), std::move(target), gnn::load_model(in_run ? model_dir.string() : trained_model_dir(dir))});
}

TrainedPolicy::~TrainedPolicy() = default;

const TrainConfig& TrainedPolicy::config() const { return impl_->config; }
const env::Target& TrainedPolicy::target() const { return impl_->target; }
int TrainedPolicy::receptive_radius() const { return impl_->net->receptive_radius(); }

EvalSummary TrainedPolicy::evaluate(EvalConfig config) const {
  if (config.max_steps == 0) config.max_steps = impl_->config.episode_steps;
  return evaluate_on(impl_->target, config);
}

EvalSummary TrainedPolicy::evaluate_on(const env::Target& target, const EvalConfig& config) const {
  return ppo::evaluate(*impl_->net, target, config);
}

nlohmann::json TrainedPolicy::repair(EvalConfig config, const std::vector<int>& perturbations) const {
  nlohmann::json rows = nlohmann::json::array();
  for (int m : perturbations) {
    if (m <= 0) throw std::invalid_argument("repair perturbations must be positive, got " + std::to_string(m));
    config.start = env::StartDistribution::perturbed(m);
    nlohmann::json row = to_json(evaluate(config));
    row["moves"] = row["moves_per_cube"].is_number()
                       ? nlohmann::json(row["moves_per_cube"].get<double>() * impl_->target.size())
                       : nlohmann::json(nullptr);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace cubeswarm::ppo
