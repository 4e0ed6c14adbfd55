#pragma once
// Checkpoints of a training run at update boundaries, holding everything the next update depends on
// (parameters, Adam's moments, the environments mid-episode with their random streams, the sampling
// generator), so that a resumed run continues exactly as the uninterrupted one would.
#include <cstdint>
#include <string>
#include <vector>

#include <ATen/core/Generator.h>
#include <nlohmann/json.hpp>

#include "ppo/config.hpp"

namespace torch::optim {
class Optimizer;
}
namespace cubeswarm::env {
class VecEnv;
}
namespace cubeswarm::gnn {
class PolicyNetImpl;
class PolicyNet;
}

namespace cubeswarm::ppo {

struct TrainingState {
  int update = 0;                          ///< updates completed
  std::vector<std::uint8_t> episode_start; ///< per environment: its current observation starts an episode
  std::string curriculum;                  ///< StartCurriculum::save_state()
  std::string greedy_environments;         ///< the greedy shadow environment (VecEnv::save_state())
  std::string self_imitation = {};         ///< the self-imitation replay (SuccessReplay::save_state(); "": none)
  int selected_update = 0;                 ///< model selection (select_every): the best policy's update (0: none yet)
  double selected_success = 0;             ///< its validation success
  bool selected_average = false;           ///< the selected weights are that update's weight average (select_average)
};

/// Writes out_dir/checkpoints/update-NNNNN/ and then points out_dir/checkpoints/latest at it; `selected`,
/// when given and state.selected_update > 0, the weights model selection keeps (selected.pt); `average`,
/// when given, the running weight average of select_average (average.pt).
void save_checkpoint(const std::string& out_dir, const TrainingState& state, gnn::PolicyNetImpl& net,
                     torch::optim::Optimizer& optimizer, const env::VecEnv& envs, const at::Generator& generator,
                     gnn::PolicyNetImpl* selected = nullptr, gnn::PolicyNetImpl* average = nullptr);
/// True when out_dir/checkpoints/latest exists (a run killed before its first checkpoint has none).
bool has_checkpoint(const std::string& out_dir);
/// Removes out_dir/checkpoints: a run started afresh must not leave an earlier run's checkpoints where a
/// later resume would take them for its own (before its first checkpoint, `latest` would name theirs).
void remove_checkpoints(const std::string& out_dir);
/// Restores the latest checkpoint into the given objects (built from the same config), its selected
/// weights into `selected` when it has them, and its weight average into `average` when given (then it
/// must hold one); throws std::runtime_error naming what is missing or inconsistent.
TrainingState load_latest_checkpoint(const std::string& out_dir, gnn::PolicyNetImpl& net,
                                     torch::optim::Optimizer& optimizer, env::VecEnv& envs, at::Generator& generator,
                                     gnn::PolicyNetImpl* selected = nullptr, gnn::PolicyNetImpl* average = nullptr);

/// The trained model, a gnn model directory (model.pt + model.json) at out_dir/model, which
/// `cubeswarm info/policy/export-dense --model` read directly.
std::string trained_model_dir(const std::string& out_dir);
void save_trained_model(const std::string& out_dir, const gnn::PolicyNet& net);
/// The training config saved beside the model (out_dir/config.json); throws std::runtime_error naming
/// the file when it is missing or malformed.
TrainConfig load_train_config(const std::string& out_dir);

void write_json_file(const std::string& path, const nlohmann::json& j);  // atomically

}  // namespace cubeswarm::ppo
