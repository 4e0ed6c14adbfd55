#include "ppo/config.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "env/solver.hpp"
#include "env/target.hpp"

namespace cubeswarm::gnn {
// ModelConfig has its own validated JSON form; adapt it for the TrainConfig macro below.
inline void to_json(nlohmann::json& j, const ModelConfig& m) { j = m.to_json(); }
inline void from_json(const nlohmann::json& j, ModelConfig& m) { m = ModelConfig::from_json(j); }
}  // namespace cubeswarm::gnn

namespace cubeswarm::ppo {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(TrainConfig, swarm, target, episode_steps, total_steps, num_envs, end_loops, mask_radius, model, path, n_steps, batch_size, n_epochs,
                                                learning_rate, anneal_lr, adam_eps, gamma, gae_lambda, clip_range, ent_coef,
                                                vf_coef, max_grad_norm, target_kl, curriculum, curriculum_max,
                                                curriculum_window, curriculum_floor, curriculum_random_min,
                                                curriculum_random_max, curriculum_steps_per_move, curriculum_gated, curriculum_full_budget_reward, imitation_coef,
                                                imitation_decay, imitation_greedy_rows, imitation_source, reversal_coef, revisit_window, greedy_revisit_rows, greedy_advantage_coef, greedy_end_loops, greedy_random_starts, self_imitation_coef, self_imitation_rows, self_imitation_capacity, select_every, select_episodes, select_seed, select_average, shaping_coef, init_model, seed, threads, checkpoint_every)

void validate(const TrainConfig& c) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("invalid training config: " + what);
  };
  require(c.episode_steps >= 0, "episode_steps must be non-negative (0 = the target's)");
  require(c.total_steps >= 0, "total_steps must be non-negative (0 = the target's)");
  c.model.validate();
  const env::SwarmModel& swarm = env::swarm_model(c.swarm);  // throws for an unknown name
  require(c.model.swarm == c.swarm && c.model.actions == swarm.actions_per_cube(),
          "the model is for swarm " + c.model.swarm + " with " + std::to_string(c.model.actions) +
              " actions per cube, the run for " + c.swarm + " with " + std::to_string(swarm.actions_per_cube()));
  require(c.num_envs > 0, "num_envs must be positive");
  require(c.path == "graph" || c.path == "dense", "path must be graph or dense, got '" + c.path + "'");
  require(c.n_steps > 0 && c.batch_size > 0 && c.n_epochs > 0, "n_steps, batch_size and n_epochs must be positive");
  const long long rollout = static_cast<long long>(c.n_steps) * c.num_envs;  // int would overflow
  require(rollout <= (1LL << 24), "n_steps * num_envs must be at most 16777216 (the rollout is held in memory)");
  require(c.batch_size <= rollout, "batch_size must not exceed n_steps * num_envs");
  require(c.learning_rate > 0 && c.adam_eps > 0, "learning_rate and adam_eps must be positive");
  require(c.gamma > 0 && c.gamma <= 1 && c.gae_lambda >= 0 && c.gae_lambda <= 1, "gamma in (0, 1], gae_lambda in [0, 1]");
  require(c.clip_range > 0, "clip_range must be positive");
  require(c.max_grad_norm > 0, "max_grad_norm must be positive");
  require(c.target_kl >= 0, "target_kl must be non-negative (0 = off)");
  require(c.curriculum_max >= 1 && c.curriculum_max <= kMaxCurriculumLevel &&
              (c.curriculum_max & (c.curriculum_max - 1)) == 0,
          "curriculum_max must be a power of two from 1 to " + std::to_string(kMaxCurriculumLevel) +
              " (the levels are 1, 2, 4, …, curriculum_max)");
  require(c.curriculum_window >= 1, "curriculum_window must be positive");
  require(c.curriculum_floor > 0, "curriculum_floor must be positive");
  require(c.curriculum_random_min >= 0 && c.curriculum_random_min <= c.curriculum_random_max &&
              c.curriculum_random_max <= 1,
          "need 0 <= curriculum_random_min <= curriculum_random_max <= 1");
  require(c.curriculum_steps_per_move >= 0, "curriculum_steps_per_move must be non-negative");
  require(c.imitation_coef >= 0, "imitation_coef must be non-negative");
  require(c.imitation_greedy_rows >= 0, "imitation_greedy_rows must be non-negative");
  require(c.imitation_greedy_rows == 0 || c.imitation_coef > 0, "imitation_greedy_rows needs imitation_coef > 0");
  require(c.imitation_source == "solver" || c.imitation_source == "planner" || c.imitation_source == "planner-revisits",
          "imitation_source must be solver, planner or planner-revisits, got '" + c.imitation_source + "'");
  const bool from_planner = c.imitation_source != "solver";
  require(!from_planner || c.imitation_greedy_rows > 0,
          "imitation_source " + c.imitation_source + " labels the greedy shadow's states: it needs imitation_greedy_rows > 0");
  require(!from_planner || c.swarm == "pivot2d",
          "imitation_source " + c.imitation_source + " needs the pivot2d planner (env/planner.hpp); swarm " + c.swarm + " has none");
  require(c.imitation_source != "planner-revisits" || c.greedy_revisit_rows > 0,
          "imitation_source planner-revisits labels the shadow's moves back: it needs greedy_revisit_rows > 0");
  require(c.reversal_coef >= 0, "reversal_coef must be non-negative");
  require(c.revisit_window >= 1 && c.revisit_window <= 64, "revisit_window must be from 1 to 64");
  require(c.greedy_revisit_rows >= 0, "greedy_revisit_rows must be non-negative");
  require(c.greedy_revisit_rows == 0 || c.reversal_coef > 0, "greedy_revisit_rows needs reversal_coef > 0");
  require(c.greedy_advantage_coef >= 0, "greedy_advantage_coef must be non-negative");
  require(c.greedy_advantage_coef == 0 || c.greedy_revisit_rows > 0,
          "greedy_advantage_coef needs greedy_revisit_rows > 0 (the shadow rows it trains on)");
  require(!c.greedy_end_loops || c.greedy_revisit_rows > 0, "greedy_end_loops needs greedy_revisit_rows > 0");
  require(!c.greedy_random_starts || c.greedy_revisit_rows > 0, "greedy_random_starts needs greedy_revisit_rows > 0");
  require(c.self_imitation_coef >= 0, "self_imitation_coef must be non-negative");
  require(c.self_imitation_rows >= 1 && c.self_imitation_capacity >= 1,
          "self_imitation_rows and self_imitation_capacity must be positive");
  require(c.select_every >= 0, "select_every must be non-negative (0 = no model selection)");
  require(c.select_episodes >= 1, "select_episodes must be positive");
  require(c.select_average >= 0 && c.select_average < 1, "select_average must be in [0, 1) (0 = no weight average)");
  require(c.select_average == 0 || c.select_every > 0, "select_average needs select_every > 0 (it is validated beside the policy)");
  require(c.shaping_coef >= 0, "shaping_coef must be non-negative");
  require(c.shaping_coef == 0 || c.swarm == "pivot2d",
          "shaping_coef needs the pivot2d move bound (env/lower_bound.hpp); swarm " + c.swarm + " has none");
  require(c.mask_radius >= -1, "mask_radius must be -1 (global) or a radius >= 0");
  require(c.threads > 0, "threads must be positive");
  require(c.checkpoint_every >= 0, "checkpoint_every must be non-negative");
}

TrainConfig with_target_budget(TrainConfig config, const env::Target& target) {
  if (config.episode_steps == 0) config.episode_steps = target.max_steps;
  if (config.total_steps == 0) config.total_steps = target.train_steps;
  if (config.imitation_source == "solver" && target.size() > env::max_solver_cubes(target))
    config.imitation_coef = 0, config.imitation_greedy_rows = 0;
  return config;
}

TrainConfig with_target_budget(TrainConfig config, const std::vector<env::Target>& targets) {
  if (targets.size() == 1) return with_target_budget(std::move(config), targets.front());
  if (config.imitation_source != "solver")
    throw std::invalid_argument("invalid training config: imitation_source " + config.imitation_source +
                                " trains on one target, not a range");
  if (config.total_steps == 0) config.total_steps = env::largest_target(targets).train_steps;
  config.imitation_coef = 0, config.imitation_greedy_rows = 0;
  return config;
}

void set_swarm(TrainConfig& config, const std::string& swarm) {
  config.model.actions = env::swarm_model(swarm).actions_per_cube();
  config.model.dimension = env::swarm_model(swarm).lattice().dimension();
  config.swarm = config.model.swarm = swarm;
}

nlohmann::json to_json(const TrainConfig& config) {
  nlohmann::json j;
  to_json(j, config);
  if (config.swarm == "pivot2d") j.erase("swarm");
  if (config.init_model.empty()) j.erase("init_model");
  // Omitted exactly when 0, so the config.json of runs from before it existed (and grids that pin 0) stay
  // what sweeps plan; load_train_config reads a missing key back as 0.
  if (config.reversal_coef == 0) j.erase("reversal_coef");
  if (config.shaping_coef == 0) j.erase("shaping_coef");
  if (config.revisit_window == 1) j.erase("revisit_window");
  if (config.greedy_revisit_rows == 0) j.erase("greedy_revisit_rows");
  if (config.greedy_advantage_coef == 0) j.erase("greedy_advantage_coef");
  if (config.target_kl == 0) j.erase("target_kl");
  if (!config.curriculum_gated) j.erase("curriculum_gated");
  if (!config.curriculum_full_budget_reward) j.erase("curriculum_full_budget_reward");
  if (!config.greedy_end_loops) j.erase("greedy_end_loops");
  if (!config.end_loops) j.erase("end_loops");
  if (config.mask_radius == -1) j.erase("mask_radius");
  if (!config.greedy_random_starts) j.erase("greedy_random_starts");
  if (config.imitation_source == "solver") j.erase("imitation_source");
  if (config.select_every == 0)
    for (const char* key : {"select_every", "select_episodes", "select_seed"}) j.erase(key);
  if (config.select_average == 0) j.erase("select_average");
  if (config.self_imitation_coef == 0)
    for (const char* key : {"self_imitation_coef", "self_imitation_rows", "self_imitation_capacity"}) j.erase(key);
  return j;
}

namespace {

// Equal as integers; nlohmann's == compares a signed with an unsigned value after a cast (-1 == 2^64 - 1).
bool same_integer(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_number_integer() || !b.is_number_integer()) return false;
  const bool a_negative = !a.is_number_unsigned() && a.get<std::int64_t>() < 0;
  const bool b_negative = !b.is_number_unsigned() && b.get<std::int64_t>() < 0;
  if (a_negative || b_negative) return a_negative && b_negative && a.get<std::int64_t>() == b.get<std::int64_t>();
  return a.get<std::uint64_t>() == b.get<std::uint64_t>();
}

}  // namespace

TrainConfig train_config_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("training config must be a JSON object");
  nlohmann::json known;
  to_json(known, TrainConfig{});
  // Keys of the doubling curriculum that the adaptive one replaced: older runs' config.json stay readable.
  static const char* const kRetired[] = {"curriculum_start", "curriculum_success"};
  nlohmann::json current = j;
  for (const char* key : kRetired) current.erase(key);
  for (const auto& [key, value] : current.items()) {
    if (!known.contains(key)) throw std::invalid_argument("unknown training config key \"" + key + "\"");
    // get<int>() of 2.5 would quietly be 2 (and of 1e300 undefined).
    if (known[key].is_number_integer() && !value.is_number_integer())
      throw std::invalid_argument("training config \"" + key + "\" must be a whole number, got " + value.dump());
  }
  TrainConfig config;
  try {
    config = current.get<TrainConfig>();
  } catch (const nlohmann::json::exception& e) {  // ModelConfig::from_json throws invalid_argument itself
    throw std::invalid_argument(std::string("training config has a value of the wrong type: ") + e.what());
  }
  if (current.contains("swarm") && !(current.contains("model") && current["model"].contains("swarm")))
    set_swarm(config, config.swarm);
  // A whole number that does not fit its field wraps (2^32 + 16 for an int reads as 16, -1 for the seed as
  // 2^64 - 1): what was read must be what was given.
  nlohmann::json read;
  to_json(read, config);
  for (const auto& [key, value] : current.items())
    if (known[key].is_number_integer() && !same_integer(read[key], value))
      throw std::invalid_argument("training config \"" + key + "\" = " + value.dump() + " is out of range");
  return config;
}

}  // namespace cubeswarm::ppo
