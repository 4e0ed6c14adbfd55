#include "ppo/trained_policy.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "gnn/mirror.hpp"
#include "gnn/model_io.hpp"
#include "gnn/policy_ensemble.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/checkpoint.hpp"

namespace cubeswarm::ppo {
namespace fs = std::filesystem;

namespace {

// A run directory, or a model directory of one (RUN/model, RUN/last-model) with the run's config.
std::pair<TrainConfig, gnn::PolicyNet> open_run(const std::string& dir) {
  fs::path model_dir(dir);
  if (!model_dir.has_filename()) model_dir = model_dir.parent_path();  // "RUN/last-model/"
  const bool in_run = fs::exists(model_dir / "model.json");
  const std::string run_dir = in_run ? model_dir.parent_path().string() : dir;
  TrainConfig config = load_train_config(run_dir.empty() ? "." : run_dir);
  return {std::move(config), gnn::load_model(in_run ? model_dir.string() : trained_model_dir(dir))};
}

}  // namespace

struct TrainedPolicy::Impl {
  TrainConfig config;
  env::Target target;
  std::vector<gnn::PolicyNet> nets;  // dir's first
  gnn::PolicyEnsemble policy() const {
    std::vector<gnn::PolicyNetImpl*> members;
    for (const gnn::PolicyNet& net : nets) members.push_back(net.ptr().get());
    return gnn::PolicyEnsemble(std::move(members));
  }
};

TrainedPolicy::TrainedPolicy(const std::string& dir, const std::vector<std::string>& ensemble) {
  auto [config, net] = open_run(dir);
  // A model trained on a range of sizes opens with its largest (eval --target picks any other).
  env::Target target = env::largest_target(env::resolve_targets(config.target, env::swarm_model(config.swarm)));
  impl_ = std::make_unique<Impl>(Impl{std::move(config), std::move(target), {std::move(net)}});
  for (const std::string& member : ensemble) impl_->nets.push_back(open_run(member).second);
  impl_->policy();  // checks that the networks can act as one (one swarm, one lattice)
}

TrainedPolicy::~TrainedPolicy() = default;

const TrainConfig& TrainedPolicy::config() const { return impl_->config; }
const env::Target& TrainedPolicy::target() const { return impl_->target; }
int TrainedPolicy::receptive_radius() const { return impl_->policy().receptive_radius(); }

EvalSummary TrainedPolicy::evaluate(EvalConfig config) const {
  if (config.max_steps == 0) config.max_steps = impl_->config.episode_steps;
  return evaluate_on(impl_->target, config);
}

EvalSummary TrainedPolicy::evaluate_on(const env::Target& target, const EvalConfig& config) const {
  return ppo::evaluate(impl_->policy(), target, config);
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

nlohmann::json write_mirrored_run(const std::string& dir, const std::string& out_dir) {
  const auto [config, net] = open_run(dir);
  const gnn::PolicyNet image = gnn::mirrored(*net);
  fs::create_directories(out_dir);
  save_trained_model(out_dir, image);
  write_json_file((fs::path(out_dir) / "config.json").string(), to_json(config));
  return gnn::model_metadata(*image);
}

}  // namespace cubeswarm::ppo
