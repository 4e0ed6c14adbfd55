#include "ppo/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <torch/torch.h>

#include "env/vec_env.hpp"
#include "gnn/model_io.hpp"
#include "gnn/policy_net.hpp"
#include "graph/file_io.hpp"

namespace cubeswarm::ppo {
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint file missing: '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Through memory, a temporary file and a rename, as every file a run writes: a kill leaves the old
// file or the new one, never part of one.
template <class Serialize>
void save_archive_atomically(const fs::path& path, Serialize&& serialize) {
  std::ostringstream bytes;
  serialize(bytes);
  write_file_atomically(path.string(), bytes.str());
}

}  // namespace

void write_json_file(const std::string& path, const nlohmann::json& j) { write_file_atomically(path, j.dump(2) + "\n"); }

void save_checkpoint(const std::string& out_dir, const TrainingState& state, gnn::PolicyNetImpl& net,
                     torch::optim::Optimizer& optimizer, const env::VecEnv& envs, const at::Generator& generator) {
  char name[32];
  std::snprintf(name, sizeof name, "update-%05d", state.update);
  const fs::path dir = fs::path(out_dir) / "checkpoints" / name;
  fs::create_directories(dir);
  save_archive_atomically(dir / "model.pt", [&](std::ostream& out) {
    torch::serialize::OutputArchive archive;
    net.save(archive);
    archive.save_to(out);
  });
  save_archive_atomically(dir / "optimizer.pt", [&](std::ostream& out) { torch::save(optimizer, out); });
  save_archive_atomically(dir / "generator.pt", [&](std::ostream& out) { torch::save(generator.get_state(), out); });
  write_file_atomically((dir / "environments.txt").string(), envs.save_state());
  write_file_atomically((dir / "curriculum.txt").string(), state.curriculum);
  write_file_atomically((dir / "greedy-environments.txt").string(), state.greedy_environments);
  write_json_file((dir / "state.json").string(), {{"update", state.update}, {"episode_start", state.episode_start}});
  // Written last: a checkpoint counts only once everything above is in place.
  write_file_atomically((fs::path(out_dir) / "checkpoints" / "latest").string(), std::string(name) + "\n");
}

bool has_checkpoint(const std::string& out_dir) { return fs::exists(fs::path(out_dir) / "checkpoints" / "latest"); }

void remove_checkpoints(const std::string& out_dir) { fs::remove_all(fs::path(out_dir) / "checkpoints"); }

TrainingState load_latest_checkpoint(const std::string& out_dir, gnn::PolicyNetImpl& net,
                                     torch::optim::Optimizer& optimizer, env::VecEnv& envs, at::Generator& generator) {
  const fs::path root = fs::path(out_dir) / "checkpoints";
  std::string name = read_text(root / "latest");
  while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
  const fs::path dir = root / name;
  const nlohmann::json j = nlohmann::json::parse(read_text(dir / "state.json"));
  TrainingState state{j.at("update").get<int>(), j.at("episode_start").get<std::vector<std::uint8_t>>(),
                      read_text(dir / "curriculum.txt"), read_text(dir / "greedy-environments.txt")};
  if (int(state.episode_start.size()) != envs.num_envs())
    throw std::runtime_error("checkpoint " + dir.string() + " holds " + std::to_string(state.episode_start.size()) +
                             " environments, the config asks for " + std::to_string(envs.num_envs()));
  {
    torch::serialize::InputArchive archive;
    archive.load_from((dir / "model.pt").string());
    net.load(archive);
  }
  torch::load(optimizer, (dir / "optimizer.pt").string());
  torch::Tensor generator_state;
  torch::load(generator_state, (dir / "generator.pt").string());
  generator.set_state(generator_state);
  envs.load_state(read_text(dir / "environments.txt"));
  return state;
}

std::string trained_model_dir(const std::string& out_dir) { return (fs::path(out_dir) / "model").string(); }

void save_trained_model(const std::string& out_dir, const gnn::PolicyNet& net) {
  gnn::save_model(net, trained_model_dir(out_dir));
}

TrainConfig load_train_config(const std::string& out_dir) {
  const fs::path path = fs::path(out_dir) / "config.json";
  try {
    nlohmann::json saved = nlohmann::json::parse(read_text(path));
    // to_json omits reversal_coef exactly when it is 0 (also in runs from before it existed).
    if (saved.is_object() && !saved.contains("reversal_coef")) saved["reversal_coef"] = 0;
    return train_config_from_json(saved);
  } catch (const std::exception& e) {
    throw std::runtime_error("'" + path.string() + "' is not a training config: " + e.what());
  }
}

}  // namespace cubeswarm::ppo
