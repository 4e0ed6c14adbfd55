#include "ppo/checkpoint.hpp"

#include <climits>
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
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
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
                     torch::optim::Optimizer& optimizer, const env::VecEnv& envs, const at::Generator& generator,
                     gnn::PolicyNetImpl* selected, gnn::PolicyNetImpl* average) {
  char name[32];
  std::snprintf(name, sizeof name, "update-%05d", state.update);
  const fs::path dir = fs::path(out_dir) / "checkpoints" / name;
  fs::create_directories(dir);
  auto save_weights = [](const fs::path& path, gnn::PolicyNetImpl& weights) {
    save_archive_atomically(path, [&](std::ostream& out) {
      torch::serialize::OutputArchive archive;
      weights.save(archive);
      archive.save_to(out);
    });
  };
  save_weights(dir / "model.pt", net);
  const bool has_selected = selected && state.selected_update > 0;
  if (has_selected) save_weights(dir / "selected.pt", *selected);
  if (average) save_weights(dir / "average.pt", *average);
  save_archive_atomically(dir / "optimizer.pt", [&](std::ostream& out) { torch::save(optimizer, out); });
  save_archive_atomically(dir / "generator.pt", [&](std::ostream& out) { torch::save(generator.get_state(), out); });
  write_file_atomically((dir / "environments.txt").string(), envs.save_state());
  write_file_atomically((dir / "curriculum.txt").string(), state.curriculum);
  write_file_atomically((dir / "greedy-environments.txt").string(), state.greedy_environments);
  if (!state.self_imitation.empty()) write_file_atomically((dir / "self-imitation.bin").string(), state.self_imitation);
  nlohmann::json state_json = {{"update", state.update}, {"episode_start", state.episode_start}};
  if (has_selected) state_json["selected_update"] = state.selected_update, state_json["selected_success"] = state.selected_success;
  if (has_selected && state.selected_average) state_json["selected_average"] = true;
  write_json_file((dir / "state.json").string(), state_json);
  // Written last: a checkpoint counts only once everything above is in place.
  write_file_atomically((fs::path(out_dir) / "checkpoints" / "latest").string(), std::string(name) + "\n");
}

bool has_checkpoint(const std::string& out_dir) { return fs::exists(fs::path(out_dir) / "checkpoints" / "latest"); }

void remove_checkpoints(const std::string& out_dir) { fs::remove_all(fs::path(out_dir) / "checkpoints"); }

namespace {

// state.json: {"update": u, "episode_start": [0 or 1, ...]} (and with model selection "selected_update",
// "selected_success", and "selected_average": true when that is the weight average), read without letting
// a number wrap.
TrainingState read_state_json(const fs::path& path) {
  const nlohmann::json j = nlohmann::json::parse(read_text(path));
  const auto bad = [&](const std::string& what) { return std::runtime_error(path.string() + ": " + what); };
  if (!j.is_object() || !j.contains("update") || !j.contains("episode_start"))
    throw bad("expected {\"update\": u, \"episode_start\": [...]}");
  auto count = [&](const char* key) {
    const nlohmann::json& v = j[key];
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > INT_MAX ||
        (v.is_number_unsigned() && v.get<unsigned long long>() > INT_MAX))
      throw bad(std::string("\"") + key + "\" must be a whole number >= 0, got " + v.dump());
    return v.get<int>();
  };
  TrainingState state;
  state.update = count("update");
  if (j.contains("selected_update")) {
    state.selected_update = count("selected_update");
    if (!j.contains("selected_success") || !j["selected_success"].is_number())
      throw bad("\"selected_update\" needs a number \"selected_success\"");
    state.selected_success = j["selected_success"].get<double>();
    if (j.contains("selected_average")) {
      if (!j["selected_average"].is_boolean()) throw bad("\"selected_average\" must be true or false");
      state.selected_average = j["selected_average"].get<bool>();
    }
  }
  if (!j["episode_start"].is_array()) throw bad("\"episode_start\" must be an array of 0 and 1");
  for (const nlohmann::json& flag : j["episode_start"]) {
    if (flag != 0 && flag != 1) throw bad("\"episode_start\" must be an array of 0 and 1, holds " + flag.dump());
    state.episode_start.push_back(flag == 1);
  }
  return state;
}

}  // namespace

TrainingState load_latest_checkpoint(const std::string& out_dir, gnn::PolicyNetImpl& net,
                                     torch::optim::Optimizer& optimizer, env::VecEnv& envs, at::Generator& generator,
                                     gnn::PolicyNetImpl* selected, gnn::PolicyNetImpl* average) {
  const fs::path root = fs::path(out_dir) / "checkpoints";
  std::string name = read_text(root / "latest");
  while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
  const fs::path dir = root / name;
  // The parsers below throw their own exception types (JSON, LibTorch's c10::Error, invalid_argument);
  // a damaged checkpoint is one std::runtime_error naming the checkpoint.
  try {
    TrainingState state = read_state_json(dir / "state.json");
    state.curriculum = read_text(dir / "curriculum.txt");
    state.greedy_environments = read_text(dir / "greedy-environments.txt");
    if (fs::exists(dir / "self-imitation.bin")) state.self_imitation = read_text(dir / "self-imitation.bin");
    if (int(state.episode_start.size()) != envs.num_envs())
      throw std::runtime_error("checkpoint " + dir.string() + " holds " + std::to_string(state.episode_start.size()) +
                               " environments, the config asks for " + std::to_string(envs.num_envs()));
    auto load_weights = [](const fs::path& path, gnn::PolicyNetImpl& weights) {
      if (!fs::exists(path)) throw std::runtime_error("checkpoint file missing: '" + path.string() + "'");
      torch::serialize::InputArchive archive;
      archive.load_from(path.string());
      weights.load(archive);
    };
    load_weights(dir / "model.pt", net);
    if (selected && state.selected_update > 0) load_weights(dir / "selected.pt", *selected);
    if (average) load_weights(dir / "average.pt", *average);
    torch::load(optimizer, (dir / "optimizer.pt").string());
    torch::Tensor generator_state;
    torch::load(generator_state, (dir / "generator.pt").string());
    generator.set_state(generator_state);
    envs.load_state(read_text(dir / "environments.txt"));
    return state;
  } catch (const std::runtime_error&) {
    throw;
  } catch (const c10::Error& e) {
    throw std::runtime_error("checkpoint " + dir.string() + " is damaged: " + e.what_without_backtrace());
  } catch (const std::exception& e) {
    throw std::runtime_error("checkpoint " + dir.string() + " is damaged: " + e.what());
  }
}

std::string trained_model_dir(const std::string& out_dir) { return (fs::path(out_dir) / "model").string(); }

void save_trained_model(const std::string& out_dir, const gnn::PolicyNet& net) {
  gnn::save_model(net, trained_model_dir(out_dir));
}

TrainConfig load_train_config(const std::string& out_dir) {
  const fs::path path = fs::path(out_dir) / "config.json";
  if (!fs::exists(path))
    throw std::runtime_error("'" + out_dir + "' has no config.json: not a run directory of cubeswarm train");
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
