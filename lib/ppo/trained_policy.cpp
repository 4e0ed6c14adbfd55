#include "ppo/trained_policy.hpp"

#include <algorithm>

#include "gnn/model_io.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/checkpoint.hpp"

namespace cubeswarm::ppo {

struct TrainedPolicy::Impl {
  TrainConfig config;
  env::Target target;
  gnn::PolicyNet net;
};

TrainedPolicy::TrainedPolicy(const std::string& dir) {
  TrainConfig config = load_train_config(dir);
  // A model trained on a range of sizes opens with its largest (eval --target picks any other).
  std::vector<env::Target> sizes = env::resolve_targets(config.target, env::swarm_model(config.swarm));
  env::Target target = std::move(*std::max_element(
      sizes.begin(), sizes.end(), [](const env::Target& a, const env::Target& b) { return a.size() < b.size(); }));
  impl_ = std::make_unique<Impl>(Impl{std::move(config), std::move(target), gnn::load_model(trained_model_dir(dir))});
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
