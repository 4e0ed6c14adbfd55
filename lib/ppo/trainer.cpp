#include "ppo/trainer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>

#include <torch/torch.h>

#include "env/planner.hpp"
#include "env/solver.hpp"
#include "env/target.hpp"
#include "env/vec_env.hpp"
#include "gnn/masked_categorical.hpp"
#include "gnn/model_io.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/evaluate.hpp"
#include "ppo/communicator.hpp"
#include "ppo/flops.hpp"
#include "ppo/gae.hpp"
#include "ppo/metrics.hpp"
#include "ppo/actor_critic.hpp"
#include "ppo/reversals.hpp"
#include "ppo/rollout.hpp"
#include "ppo/rollout_buffer.hpp"
#include "ppo/start_curriculum.hpp"
#include "ppo/success_replay.hpp"
#include "ppo/timing.hpp"
#include "ppo/weights.hpp"

namespace cubeswarm::ppo {
namespace {

namespace fs = std::filesystem;

double explained_variance(const std::vector<float>& values, const std::vector<float>& returns) {
  double mean_r = 0, mean_d = 0;
  const double n = double(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) mean_r += returns[i], mean_d += returns[i] - values[i];
  mean_r /= n, mean_d /= n;
  double var_r = 0, var_d = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    var_r += (returns[i] - mean_r) * (returns[i] - mean_r);
    const double d = returns[i] - values[i] - mean_d;
    var_d += d * d;
  }
  return var_r == 0 ? std::nan("") : 1.0 - var_d / var_r;
}

CurriculumSettings curriculum_settings(const TrainConfig& c) {
  return {c.curriculum_max,        c.curriculum_window,         c.curriculum_floor, c.curriculum_random_min,
          c.curriculum_random_max, c.curriculum_steps_per_move, c.curriculum_gated};
}

// The shares of a start distribution, per logged level.
void log_start_distribution(const env::StartDistribution& d, UpdateLog& log) {
  log.start_random_share = d.random_growth_share;
  double total = 0;
  for (double w : d.weights) total += w;
  log.start_share.fill(0);
  for (std::size_t k = 0; k < d.moves.size(); ++k)
    for (int level = 0; level < kLoggedLevels; ++level)
      if (d.moves[k] == 1 << level) log.start_share[level] = (1 - d.random_growth_share) * d.weights[k] / total;
}

// A level with no episode yet is logged as NaN, not as the 0 its sampling weight assumes.
void log_curriculum_estimates(const StartCurriculum& curriculum, UpdateLog& log) {
  log.level_success.fill(std::nan(""));
  for (std::size_t k = 0; k < curriculum.levels().size(); ++k)
    for (int level = 0; level < kLoggedLevels; ++level)
      if (curriculum.levels()[k] == 1 << level && curriculum.level_played(int(k)))
        log.level_success[level] = curriculum.level_success(int(k));
  log.random_growth_success = curriculum.random_growth_success();
}

// Every rank's arrays [n_steps][its environments] as the arrays [n_steps][total_envs] of the whole
// rollout, in sample order (step · total_envs + env); several arrays in one exchange.
std::vector<std::vector<float>> whole_rollout(Communicator& ranks, const std::vector<const std::vector<float>*>& mine,
                                              int n_steps, int total_envs) {
  std::string bytes;
  for (const std::vector<float>* array : mine)
    bytes.append(reinterpret_cast<const char*>(array->data()), array->size() * sizeof(float));
  const std::vector<std::string> all = ranks.all_gather(bytes);
  std::vector<std::vector<float>> whole(mine.size(), std::vector<float>(std::size_t(n_steps) * total_envs));
  for (int r = 0; r < int(all.size()); ++r) {
    const EnvShare share = env_share(total_envs, r, int(all.size()));
    const char* from = all[r].data();
    for (std::vector<float>& array : whole)
      for (int step = 0; step < n_steps; ++step, from += share.count * sizeof(float))
        std::memcpy(&array[std::size_t(step) * total_envs + share.first], from, share.count * sizeof(float));
  }
  return whole;
}

// The episodes all ranks finished during the rollout (EpisodeStats::env the global environment), in
// the order one process stepping every environment finishes them: by step, then environment. The
// curriculum's success windows depend on that order.
std::vector<env::EpisodeStats> episodes_of_all_ranks(Communicator& ranks, const RolloutResult& rollout,
                                                     const EnvShare& share) {
  constexpr int kFields = 8;
  std::vector<double> mine;
  for (std::size_t k = 0; k < rollout.finished.size(); ++k) {
    const env::EpisodeStats& e = rollout.finished[k];
    mine.insert(mine.end(), {double(rollout.finished_steps[k]), double(share.first + e.env), e.return_, double(e.length),
                             double(e.success), double(e.looped), double(e.final_overlap), double(e.start_moves)});
  }
  std::vector<std::pair<int, env::EpisodeStats>> all;  // (step, episode)
  for (const std::string& bytes : ranks.all_gather(std::string(reinterpret_cast<const char*>(mine.data()),
                                                               mine.size() * sizeof(double)))) {
    std::vector<double> fields(bytes.size() / sizeof(double));
    if (!bytes.empty()) std::memcpy(fields.data(), bytes.data(), bytes.size());  // data() of none is null
    for (std::size_t f = 0; f < fields.size(); f += kFields)
      all.push_back({int(fields[f]),
                     {int(fields[f + 1]), fields[f + 2], int(fields[f + 3]), fields[f + 4] != 0, fields[f + 5] != 0,
                      int(fields[f + 6]), int(fields[f + 7])}});
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return std::make_pair(a.first, a.second.env) < std::make_pair(b.first, b.second.env);
  });
  std::vector<env::EpisodeStats> episodes;
  for (const auto& [step, episode] : all) episodes.push_back(episode);
  return episodes;
}

// Copies the weights of a trained run's model (DIR/model) or of a model directory into `net`; the
// architectures (and swarms) must be equal. Throws std::invalid_argument saying which differs.
void start_from(gnn::PolicyNetImpl& net, const std::string& dir) {
  const std::string model_dir = fs::exists(fs::path(dir) / "model.json") ? dir : trained_model_dir(dir);
  const gnn::PolicyNet init = gnn::load_model(model_dir);
  if (init->config().to_json() != net.config().to_json())
    throw std::invalid_argument("init_model " + model_dir + " is " + init->config().to_json().dump() +
                                ", this run trains " + net.config().to_json().dump());
  copy_weights(*init, net);
}

// Greedy success of `net` on the validation starts of model selection (TrainConfig::select_every), as
// `eval --end-loops` measures it; the network is left in training mode.
double validation_success(gnn::PolicyNetImpl& net, const env::Target& target, const TrainConfig& config) {
  EvalConfig eval;
  eval.episodes = config.select_episodes;
  eval.seed = config.select_seed;
  eval.radius = net.receptive_radius();
  eval.optimal = false;
  eval.planner_episodes = 0;
  eval.end_loops = true;
  eval.max_steps = config.episode_steps;  // S_max as trained (0: the target's)
  const double success = evaluate(net, target, eval).success_rate;
  net.train();
  return std::isnan(success) ? 0 : success;  // NaN: every start frozen
}

// selection.json: the validations of a run with model selection and the update it chose; with
// select_average also the average's validations and whether the model is the policy or the average.
nlohmann::json selection_json(const TrainSummary& summary, const TrainConfig& config, const env::Target& target) {
  const bool averages = config.select_average > 0;
  nlohmann::json validations = nlohmann::json::array();
  for (const UpdateLog& log : summary.log)
    if (!std::isnan(log.validation_success)) {
      validations.push_back({{"update", log.update}, {"steps", log.steps}, {"success_rate", log.validation_success}});
      if (averages) validations.back()["average_success_rate"] = log.validation_average_success;
    }
  nlohmann::json j = {{"target", target.name},       {"episodes", config.select_episodes}, {"seed", config.select_seed},
                      {"every", config.select_every}, {"selected_update", summary.selected_update},
                      {"selected_success", summary.selected_success}, {"validations", validations}};
  if (averages) j["average_decay"] = config.select_average, j["selected_from"] = summary.selected_average ? "average" : "policy";
  return j;
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

TrainSummary train(TrainConfig config, const TrainOptions& options) {
  // ---- set-up: target, budget, this rank's environments, network, optimiser, storage ----
  validate(config);
  Communicator single_process;
  Communicator& ranks = options.ranks ? *options.ranks : single_process;
  const bool writes_files = ranks.rank() == 0;
  if (ranks.world_size() > 1 && (options.resume || config.imitation_greedy_rows > 0 || config.greedy_revisit_rows > 0 ||
                                 config.self_imitation_coef > 0))
    throw std::invalid_argument(
        "training on several ranks supports neither resuming nor imitation_greedy_rows and greedy_revisit_rows (the "
        "greedy shadow environments) nor self_imitation_coef; train on one rank for those");
  const env::SwarmModel& swarm = env::swarm_model(config.swarm);
  const std::vector<env::Target> targets = env::resolve_targets(config.target, swarm);
  const env::Target& target = targets.front();
  const int per_cube = swarm.actions_per_cube();
  config = with_target_budget(std::move(config), targets);
  const int num_envs = config.num_envs, n_steps = config.n_steps;
  const long long steps_per_update = 1LL * n_steps * num_envs;
  const int num_updates = int((config.total_steps + steps_per_update - 1) / steps_per_update);
  const int rollout_size = n_steps * num_envs;  // samples of all ranks, index step · num_envs + env
  const EnvShare share = env_share(num_envs, ranks.rank(), ranks.world_size());
  // This rank's buffer holds its samples, index step · share.count + (env − share.first).
  auto local_sample = [&](int i) { return (i / num_envs) * share.count + i % num_envs - share.first; };

  torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(config.seed);

  StartCurriculum curriculum(curriculum_settings(config));
  env::VecEnv envs(targets, share.count, config.seed, config.episode_steps,
                   config.curriculum ? curriculum.distribution() : env::StartDistribution::random_growth(), share.first);
  envs.set_shaping({config.shaping_coef});
  envs.set_full_budget_reward(config.curriculum_full_budget_reward);
  envs.set_on_revisit(config.end_loops ? env::OnRevisit::kTerminate : env::OnRevisit::kContinue,
                      config.model.reads_memory());
  const env::Connectivity masks{config.mask_radius};
  envs.set_connectivity(masks);
  // Demonstrations: the exact solver labels every rollout state with its optimal moves, or the planner
  // the shadow's states with its next move.
  const bool planner_labels = config.imitation_coef > 0 && config.imitation_source != "solver";
  const bool labels_on_revisits_only = planner_labels && config.imitation_source == "planner-revisits";
  const std::shared_ptr<const env::OptimalSolver> labeller =
      config.imitation_coef > 0 && !planner_labels ? env::cached_solver(target) : nullptr;
  std::optional<env::Planner> planner;
  if (planner_labels) {
    env::PlannerOptions direct;  // a detour's first move heads for a line, not the target, and is slow
    direct.detour = false;
    planner.emplace(target, direct);
  }
  const bool labelled = labeller || planner_labels;
  ActorCritic policy{gnn::PolicyNet(config.model), config.path == "dense"};
  gnn::orthogonal_init(*policy.net, config.seed);
  if (!config.init_model.empty()) start_from(*policy.net, config.init_model);
  torch::optim::Adam optimizer(policy.net->parameters(),
                               torch::optim::AdamOptions(config.learning_rate).eps(config.adam_eps));
  RolloutBuffer buffer(n_steps, share.count, envs.max_cubes(), per_cube);
  // Greedy shadow environments: the deployed (arg-max) policy's states, for the imitation loss (labelled)
  // and the reversal loss (greedy_revisit_rows). Their count makes a shadow state serve about as many
  // minibatches as a rollout sample; imitation alone keeps the one environment it always had.
  const int revisit_rows = config.greedy_revisit_rows;
  const int greedy_rows = std::max(labelled ? config.imitation_greedy_rows : 0, revisit_rows);
  const int shadow_envs =
      revisit_rows > 0 ? int((1LL * revisit_rows * num_envs + config.batch_size - 1) / config.batch_size) : 1;
  env::VecEnv greedy_envs(targets, shadow_envs, env::derive_seed(config.seed, 1u << 20), config.episode_steps,
                          config.greedy_random_starts ? env::StartDistribution::random_growth() : envs.start_distribution());
  greedy_envs.set_on_revisit(config.greedy_end_loops ? env::OnRevisit::kTruncate : env::OnRevisit::kContinue,
                             config.model.reads_memory());
  greedy_envs.set_connectivity(masks);
  RolloutBuffer greedy_buffer(greedy_rows > 0 ? n_steps : 1, shadow_envs, envs.max_cubes(), per_cube);
  const bool greedy_advantages = config.greedy_advantage_coef > 0;
  if (greedy_advantages) {  // the shadow's rewards are then the rollout's
    greedy_envs.set_shaping({config.shaping_coef});
    greedy_envs.set_full_budget_reward(config.curriculum_full_budget_reward);
  }
  // Self-imitation: the successful episodes' states (one rank: share.count is every environment).
  const bool self_imitates = config.self_imitation_coef > 0;
  SuccessReplay replay(share.count, config.self_imitation_capacity, float(config.gamma));
  const Demonstrations demonstrations{labeller.get(), greedy_rows > 0 ? &greedy_envs : nullptr, &greedy_buffer,
                                      greedy_advantages};
  // Model selection: a copy of the best weights so far on the validation starts. Every rank evaluates
  // (their weights are equal), so none waits at the next exchange for rank 0's evaluation.
  const bool selects = config.select_every > 0;
  const env::Target& validation_target = env::largest_target(targets);
  gnn::PolicyNet selected = selects ? gnn::PolicyNet(config.model) : nullptr;
  // With select_average, the running average of the weights (ppo/weights.hpp), validated beside the policy.
  const bool averages = selects && config.select_average > 0;
  gnn::PolicyNet average = averages ? gnn::PolicyNet(config.model) : nullptr;
  std::vector<std::uint8_t> episode_start(share.count, 1);
  const int window = config.revisit_window, slots = revisit_slots(window);
  std::vector<std::int64_t> revisit;  // per rollout sample: `window` moves back to recent configurations (−1: none)
  std::vector<std::int64_t> greedy_revisit;  // the same per shadow state (with greedy_revisit_rows)

  if (writes_files) {
    std::filesystem::create_directories(options.out_dir);
    write_json_file(options.out_dir + "/config.json", to_json(config));
  }
  TrainSummary summary;
  int first_update = 1;
  if (options.resume && has_checkpoint(options.out_dir)) {  // nothing to resume: from the beginning
    const TrainingState state = load_latest_checkpoint(options.out_dir, *policy.net, optimizer, envs, generator,
                                                       selects ? selected.get() : nullptr, averages ? average.get() : nullptr);
    first_update = state.update + 1;
    summary.selected_update = state.selected_update, summary.selected_success = state.selected_success;
    summary.selected_average = state.selected_average;
    curriculum.load_state(state.curriculum);
    greedy_envs.load_state(state.greedy_environments);  // also when unused: the next checkpoint saves it
    replay.load_state(state.self_imitation);
    episode_start = state.episode_start;
    summary.log = read_metrics_csv(options.out_dir + "/metrics.csv", state.update);
    if (!summary.log.empty()) summary.steps = summary.log.back().steps, summary.seconds = summary.log.back().seconds;
  } else {
    if (writes_files) remove_checkpoints(options.out_dir);  // a fresh run: never resumed from an older one
    envs.reset();
    greedy_envs.reset();
  }
  const double forward_flops_per_node = forward_flops(*policy.net, 1);
  const auto run_start = Clock::now();
  const double seconds_before = summary.seconds;

  for (int update = first_update; update <= num_updates; ++update) {
    UpdateLog log;
    log.update = update;
    log_start_distribution(envs.start_distribution(), log);
    if (config.anneal_lr) {  // CleanRL: lr · (1 − (update − 1) / updates), set before the update
      const double lr = config.learning_rate * (1.0 - double(update - 1) / double(num_updates));
      for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
    const auto update_start = Clock::now();

    // ---- rollout: n_steps steps of every environment (labelled by the solver), then advantages by GAE ----
    const RolloutResult rollout = collect_rollout(policy, envs, buffer, episode_start, generator, float(config.gamma),
                                                  demonstrations, {&ranks, share});
    log.env_seconds = rollout.env_seconds;
    log.label_seconds = rollout.label_seconds;
    log.rollout_forward_seconds = rollout.forward_seconds;
    log.flops = forward_flops_per_node * double(rollout.forward_nodes);
    compute_gae(n_steps, share.count, buffer.rewards.data(), buffer.values.data(), buffer.episode_starts.data(),
                rollout.last_values.data(), rollout.last_dones.data(), float(config.gamma),
                float(config.gae_lambda), buffer.advantages.data(), buffer.returns.data());
    // Every rank holds the whole rollout's values, returns and advantages: the statistics over the
    // rollout and each minibatch's advantage normalisation are then those of one process.
    const std::vector<std::vector<float>> whole =
        whole_rollout(ranks, {&buffer.values, &buffer.returns, &buffer.advantages}, n_steps, num_envs);
    const std::vector<float>& rollout_advantages = whole[2];
    log.explained_variance = explained_variance(whole[0], whole[1]);
    if (self_imitates) replay.record(buffer, rollout.finished, rollout.finished_steps);
    log.self_imitation_states = replay.size();
    // The shadow's own advantages, normalised over the whole shadow rollout (its minibatch rows are few).
    if (greedy_advantages) {
      compute_gae(n_steps, shadow_envs, greedy_buffer.rewards.data(), greedy_buffer.values.data(),
                  greedy_buffer.episode_starts.data(), rollout.greedy_last_values.data(),
                  rollout.greedy_last_dones.data(), float(config.gamma), float(config.gae_lambda),
                  greedy_buffer.advantages.data(), greedy_buffer.returns.data());
      const torch::Tensor a = torch::from_blob(greedy_buffer.advantages.data(), {greedy_buffer.size()});
      a.sub_(a.mean()).div_(a.std() + 1e-8);
    }
    // Whether sample i's action went back to a recent configuration, and how many did.
    auto went_back = [slots](const RolloutBuffer& from, const std::vector<std::int64_t>& labels_of, int i) {
      const std::int64_t* labels = labels_of.data() + std::size_t(i) * slots;
      return std::find(labels, labels + slots, from.actions[i]) != labels + slots;
    };
    auto count_revisits = [&](const RolloutBuffer& from, const std::vector<std::int64_t>& labels_of) {
      int count = 0;
      for (int i = 0; i < from.size(); ++i) count += went_back(from, labels_of, i);
      return count;
    };
    label_revisits(buffer, swarm, window, revisit);
    const double reversals = count_revisits(buffer, revisit);  // summed over the ranks after the update
    log.greedy_revisit_share = std::nan("");
    if (revisit_rows > 0) {
      label_revisits(greedy_buffer, swarm, window, greedy_revisit);
      log.greedy_revisit_share = double(count_revisits(greedy_buffer, greedy_revisit)) / greedy_buffer.size();
    }
    // The planner's labels of the shadow's states (of those that moved back, with planner-revisits), once
    // the moves back are known; the others get their legal mask (no imitation loss). `agreed`: labelled
    // states whose arg-max move was the planner's.
    long long planner_labelled = 0, agreed = 0;
    if (planner) {
      const auto t = Clock::now();
      for (int i = 0; i < greedy_buffer.size(); ++i) {
        const int width = per_cube * greedy_buffer.num_cubes(i);
        std::uint8_t* labels = greedy_buffer.optimal(i);
        if (!labels_on_revisits_only || went_back(greedy_buffer, greedy_revisit, i))
          planner->next_move_labels(
              std::vector<graph::Cell>(greedy_buffer.positions(i), greedy_buffer.positions(i) + greedy_buffer.num_cubes(i)),
              greedy_buffer.mask(i), labels);
        else
          std::fill_n(labels, width, std::uint8_t(0));
        if (labels_or_legal_mask(labels, greedy_buffer.mask(i), width)) {
          ++planner_labelled;
          agreed += labels[greedy_buffer.actions[i]];
        }
      }
      log.label_seconds += seconds_since(t);
    }

    // ---- update: n_epochs passes of shuffled minibatches through the batched forward (fewer: target_kl) ----
    const double imitation_coef =
        config.imitation_decay ? config.imitation_coef * double(num_updates - update) / double(std::max(1, num_updates - 1))
                               : config.imitation_coef;
    policy.net->train();
    int minibatches = 0;
    // The log's entries that are sums of the minibatches' statistics (in their order), then means.
    double* const totals[] = {&log.approx_kl,     &log.clip_fraction, &log.policy_loss,        &log.value_loss,
                              &log.entropy_loss,  &log.imitation_loss, &log.reversal_loss,     &log.greedy_policy_loss,
                              &log.self_imitation_loss, &log.self_imitation_positive};
    bool kl_stop = false;
    gnn::GraphBatch batch;
    std::vector<graph::Ensemble> observations;
    std::vector<const graph::Ensemble*> observation_ptrs;
    gnn::CubeMemory observation_memory;
    std::vector<std::uint8_t> masks, optimal;
    std::vector<std::int64_t> own_rows;  // the minibatch's rows that are this rank's samples
    for (int epoch = 0; epoch < config.n_epochs; ++epoch) {
      // The same permutation of the whole rollout on every rank (the generator is in the same state).
      const torch::Tensor order = torch::randperm(rollout_size, generator, torch::kInt64);
      const std::int64_t* perm = order.data_ptr<std::int64_t>();
      // Greedy states for the imitation rows: a permutation per epoch, read cyclically.
      const torch::Tensor greedy_order =
          greedy_rows > 0 ? torch::randperm(greedy_buffer.size(), generator, torch::kInt64) : torch::Tensor();
      int greedy_cursor = 0;
      const int replay_rows = self_imitates && replay.size() > 0 ? config.self_imitation_rows : 0;
      for (int start = 0; start < rollout_size; start += config.batch_size) {
        const int B = std::min(config.batch_size, rollout_size - start);
        auto t = Clock::now();
        // Advantages normalised over the whole minibatch, then this rank's rows of it: its own samples.
        torch::Tensor minibatch_advantages = torch::empty({B});
        own_rows.clear();
        for (int b = 0; b < B; ++b) {
          const int i = int(perm[start + b]);
          minibatch_advantages.data_ptr<float>()[b] = rollout_advantages[i];
          if (share.owns(i % num_envs)) own_rows.push_back(b);
        }
        if (B > 1)
          minibatch_advantages =
              (minibatch_advantages - minibatch_advantages.mean()) / (minibatch_advantages.std() + 1e-8);
        // Each rank's loss is its rows' share of the minibatch means, so the gradients summed over the
        // ranks are those of the whole minibatch (with one rank: share 1, the loss itself).
        // Rows: the rollout's own samples, the shadow's states, then the replay's (self-imitation).
        const int own = int(own_rows.size()), rows = own + greedy_rows;
        const double share_of_minibatch = double(own) / B;
        observations.clear();
        observation_ptrs.clear();
        observation_memory.clear();
        masks.clear();  // the rows' masks back to back (sizes may differ)
        optimal.clear();
        std::int64_t nodes = 0;
        torch::Tensor actions = torch::empty({own}, torch::kInt64), revisit_actions = torch::empty({rows, slots}, torch::kInt64),
                      old_log_prob = torch::empty({own}), returns = torch::empty({own}),
                      advantages = minibatch_advantages.index_select(0, torch::tensor(own_rows, torch::kInt64));
        // The shadow rows' arg-max moves, their log-probabilities when taken and their advantages.
        const int advantage_rows = greedy_advantages ? greedy_rows : 0;
        torch::Tensor greedy_actions = torch::empty({advantage_rows}, torch::kInt64),
                      greedy_old_log_prob = torch::empty({advantage_rows}),
                      greedy_advantage = torch::empty({advantage_rows});
        for (int b = 0; b < own; ++b) {
          const int i = local_sample(int(perm[start + own_rows[b]]));
          const int n = buffer.num_cubes(i);
          nodes += n;
          observations.emplace_back(std::vector<graph::Cell>(buffer.positions(i), buffer.positions(i) + n));
          observation_memory.push_back(buffer.moved(i));
          masks.insert(masks.end(), buffer.mask(i), buffer.mask(i) + per_cube * n);
          if (labeller) optimal.insert(optimal.end(), buffer.optimal(i), buffer.optimal(i) + per_cube * n);
          actions.data_ptr<std::int64_t>()[b] = buffer.actions[i];
          std::copy_n(revisit.data() + std::size_t(i) * slots, slots, revisit_actions.data_ptr<std::int64_t>() + b * slots);
          old_log_prob.data_ptr<float>()[b] = buffer.log_probs[i];
          returns.data_ptr<float>()[b] = buffer.returns[i];
        }
        for (int b = own; b < rows; ++b) {
          const int i = int(greedy_order.data_ptr<std::int64_t>()[greedy_cursor++ % greedy_buffer.size()]);
          const int n = greedy_buffer.num_cubes(i);
          nodes += n;
          observations.emplace_back(std::vector<graph::Cell>(greedy_buffer.positions(i), greedy_buffer.positions(i) + n));
          observation_memory.push_back(greedy_buffer.moved(i));
          masks.insert(masks.end(), greedy_buffer.mask(i), greedy_buffer.mask(i) + per_cube * n);
          if (labelled) optimal.insert(optimal.end(), greedy_buffer.optimal(i), greedy_buffer.optimal(i) + per_cube * n);
          if (revisit_rows > 0)
            std::copy_n(greedy_revisit.data() + std::size_t(i) * slots, slots,
                        revisit_actions.data_ptr<std::int64_t>() + b * slots);
          if (greedy_advantages) {
            greedy_actions.data_ptr<std::int64_t>()[b - own] = greedy_buffer.actions[i];
            greedy_old_log_prob.data_ptr<float>()[b - own] = greedy_buffer.log_probs[i];
            greedy_advantage.data_ptr<float>()[b - own] = greedy_buffer.advantages[i];
          }
        }
        const torch::Tensor replay_picks =
            replay_rows > 0 ? torch::randint(replay.size(), {replay_rows}, generator, torch::kInt64) : torch::Tensor();
        torch::Tensor replay_actions = torch::empty({replay_rows}, torch::kInt64), replay_returns = torch::empty({replay_rows});
        for (int b = 0; b < replay_rows; ++b) {
          const SuccessReplay::State& state = replay[int(replay_picks.data_ptr<std::int64_t>()[b])];
          nodes += std::int64_t(state.positions.size());
          observations.emplace_back(state.positions);
          observation_memory.push_back(state.moved.data());
          masks.insert(masks.end(), state.mask.begin(), state.mask.end());
          replay_actions.data_ptr<std::int64_t>()[b] = state.action;
          replay_returns.data_ptr<float>()[b] = state.return_;
        }
        for (const graph::Ensemble& o : observations) observation_ptrs.push_back(&o);

        // This rank's statistics of the minibatch, as its shares of them: approx KL, clip fraction,
        // policy, value, entropy, imitation, reversal, greedy policy and self-imitation loss, and the share of
        // replay rows that pull; and max |ratio − 1| over its rows.
        std::array<double, std::extent_v<decltype(totals)>> statistics{};
        double ratio_error = 0;
        torch::Tensor loss;
        optimizer.zero_grad();
        if (own > 0) {  // a rank without samples in the minibatch adds zero gradients
          // PPO's terms on the first `own` rows (the rollout's samples); imitation on every row.
          const gnn::PolicyOutput out = policy.evaluate(observation_ptrs, batch, observation_memory);
          const gnn::MaskedCategorical dist(out.logits, mask_tensor(masks.data(), 1, std::int64_t(masks.size())), batch);
          // PPO's clipped objective on `count` rows from `first` (mean over them).
          auto clipped_objective = [&](int first, int count, const torch::Tensor& taken, const torch::Tensor& old,
                                       const torch::Tensor& advantage) {
            const torch::Tensor lp = dist.log_probs().narrow(0, first, count).gather(1, taken.view({-1, 1})).squeeze(1);
            const torch::Tensor r = torch::exp(lp - old);
            const torch::Tensor objective =
                -torch::min(advantage * r, advantage * torch::clamp(r, 1 - config.clip_range, 1 + config.clip_range))
                     .mean();
            return std::tuple{lp, r, objective};
          };
          const auto [log_prob, ratio, rollout_objective] = clipped_objective(0, own, actions, old_log_prob, advantages);
          const torch::Tensor policy_loss = rollout_objective * share_of_minibatch;
          const torch::Tensor value_loss = torch::mse_loss(out.value.narrow(0, 0, own), returns) * share_of_minibatch;
          const torch::Tensor entropy_loss = -dist.entropy().narrow(0, 0, own).mean() * share_of_minibatch;
          loss = policy_loss + config.ent_coef * entropy_loss + config.vf_coef * value_loss;
          // Imitation: raise the probability of the set of optimal moves (any shortest path will do); with
          // the planner, of its next move, on the shadow rows alone (the mean over them).
          torch::Tensor imitation_loss;
          if (labelled) {
            // One target when labelled (with_target_budget): rows of equal width, as dist.log_probs().
            const int first = labeller ? 0 : own, count = rows - first;
            const torch::Tensor not_optimal = mask_tensor(optimal.data(), count, per_cube * target.size()).logical_not();
            imitation_loss = -dist.log_probs().narrow(0, first, count).masked_fill(not_optimal, -INFINITY).logsumexp(1).mean() *
                             (labeller ? share_of_minibatch : 1.0);
            loss = loss + imitation_coef * imitation_loss;
          }
          // Reversals: lower the probability of the moves back to recent configurations (rows that have
          // one), as a share of the minibatch's rollout rows, plus the mean over its shadow rows.
          torch::Tensor reversal_loss;
          if (config.reversal_coef > 0) {
            auto revisit_loss = [&](int first, int count) {
              const torch::Tensor labels = revisit_actions.narrow(0, first, count);
              const torch::Tensor has_revisit = labels.ge(0).to(torch::kFloat);
              const torch::Tensor p_revisit =
                  (dist.log_probs().narrow(0, first, count).gather(1, labels.clamp_min(0)).exp() * has_revisit).sum(1);
              return -(torch::log1p(-p_revisit.clamp_max(1 - 1e-6)) * has_revisit.select(1, 0)).sum();
            };
            reversal_loss = revisit_loss(0, own) / B;
            if (revisit_rows > 0) reversal_loss = reversal_loss + revisit_loss(own, greedy_rows) / greedy_rows;
            loss = loss + config.reversal_coef * reversal_loss;
          }
          // The deployed policy's own moves, weighted by how they paid off (greedy_advantage_coef).
          torch::Tensor greedy_policy_loss;
          if (greedy_advantages) {
            greedy_policy_loss =
                std::get<2>(clipped_objective(own, greedy_rows, greedy_actions, greedy_old_log_prob, greedy_advantage));
            loss = loss + config.greedy_advantage_coef * greedy_policy_loss;
          }
          // Self-imitation (Oh et al. 2018): the replay's moves where their episode did better than V(s).
          torch::Tensor self_imitation_loss, pulls;
          if (replay_rows > 0) {
            const int first = rows;
            const torch::Tensor lp =
                dist.log_probs().narrow(0, first, replay_rows).gather(1, replay_actions.view({-1, 1})).squeeze(1);
            const torch::Tensor gap = (replay_returns - out.value.narrow(0, first, replay_rows)).clamp_min(0);
            constexpr double kValueWeight = 0.01;  // Oh et al.'s β
            self_imitation_loss = -(lp * gap.detach()).mean() + 0.5 * kValueWeight * gap.pow(2).mean();
            pulls = gap.gt(0).to(torch::kFloat).mean();
            loss = loss + config.self_imitation_coef * self_imitation_loss;
          }
          log.update_forward_seconds += seconds_since(t);

          torch::NoGradGuard no_grad;
          const torch::Tensor log_ratio = log_prob - old_log_prob;
          statistics = {((torch::exp(log_ratio) - 1) - log_ratio).mean().item<double>() * share_of_minibatch,
                        ((ratio - 1).abs() > config.clip_range).to(torch::kFloat).mean().item<double>() *
                            share_of_minibatch,
                        policy_loss.item<double>(),
                        value_loss.item<double>(),
                        entropy_loss.item<double>(),
                        labelled ? imitation_loss.item<double>() : 0,
                        config.reversal_coef > 0 ? reversal_loss.item<double>() : 0,
                        greedy_advantages ? greedy_policy_loss.item<double>() : 0,
                        replay_rows > 0 ? self_imitation_loss.item<double>() : 0,
                        replay_rows > 0 ? pulls.item<double>() : 0};
          ratio_error = (ratio - 1).abs().max().item<double>();
        }

        torch::Tensor summed = torch::tensor(std::vector<double>(statistics.begin(), statistics.end()), torch::kFloat64);
        ranks.sum(summed);
        for (std::size_t k = 0; k < statistics.size(); ++k) *totals[k] += summed.data_ptr<double>()[k];
        if (minibatches == 0) {
          torch::Tensor largest = torch::full({1}, ratio_error, torch::kFloat64);
          ranks.max(largest);
          log.first_ratio_error = largest.item<double>();
        }
        log.flops += forward_flops_per_node * double(nodes);
        ++minibatches;
        // sb3's target_kl: the policy has moved far enough from the rollout's; every rank sees the same sum,
        // known after the forward, so the stopped minibatch needs no backward.
        kl_stop = config.target_kl > 0 && summed.data_ptr<double>()[0] > 1.5 * config.target_kl;
        if (kl_stop) break;

        if (own > 0) {
          t = Clock::now();
          loss.backward();
          log.backward_seconds += seconds_since(t);
        }
        log.flops += 2 * forward_flops_per_node * double(nodes);  // the backward's
        t = Clock::now();
        sum_gradients(ranks, policy.net->parameters());
        torch::nn::utils::clip_grad_norm_(policy.net->parameters(), config.max_grad_norm);
        optimizer.step();
        log.optimizer_seconds += seconds_since(t);
        ++log.minibatch_steps;
      }
      if (kl_stop) break;
    }
    for (double* x : totals) *x /= minibatches;
    if (!greedy_advantages) log.greedy_policy_loss = std::nan("");
    if (!self_imitates || replay.size() == 0) log.self_imitation_loss = log.self_imitation_positive = std::nan("");

    // ---- bookkeeping: statistics of all ranks, curriculum, log, checkpoint (rank 0 writes) ----
    torch::Tensor counts = torch::tensor({reversals, double(rollout.optimal_actions), log.flops}, torch::kFloat64);
    ranks.sum(counts);
    log.reversal_share = counts[0].item<double>() / double(steps_per_update);
    log.flops = counts[2].item<double>();
    const std::vector<env::EpisodeStats> finished = episodes_of_all_ranks(ranks, rollout, share);
    double return_sum = 0, length_sum = 0, successes = 0, loops = 0;
    for (const env::EpisodeStats& episode : finished) {
      return_sum += episode.return_;
      length_sum += episode.length;
      successes += episode.success;
      loops += episode.looped;
    }
    const double nan = std::nan("");
    log.episodes = int(finished.size());
    log.episode_return = log.episodes ? return_sum / log.episodes : nan;
    log.episode_length = log.episodes ? length_sum / log.episodes : nan;
    log.success_rate = log.episodes ? successes / log.episodes : nan;
    log.loop_rate = config.end_loops && log.episodes ? loops / log.episodes : nan;
    summary.steps += steps_per_update;
    log.steps = summary.steps;
    const long long shadow_states = greedy_rows > 0 ? greedy_buffer.size() : 0;
    log.optimal_action_share = labeller  ? counts[1].item<double>() / double(steps_per_update)
                               : planner ? (planner_labelled ? double(agreed) / double(planner_labelled) : nan)
                                         : nan;
    log.labelled_states = (summary.log.empty() ? 0 : summary.log.back().labelled_states) +
                          (labeller ? steps_per_update + shadow_states : planner_labelled);
    log.greedy_success_rate = rollout.greedy_episodes ? rollout.greedy_successes / rollout.greedy_episodes : nan;
    log.greedy_loop_rate = rollout.greedy_episodes ? double(rollout.greedy_loops) / rollout.greedy_episodes : nan;
    // ---- model selection: greedy success on the validation starts; the best policy is kept (ties: the later) ----
    log.validation_success = log.validation_average_success = nan;
    if (averages) blend_weights(*policy.net, *average, update == 1 ? 0 : config.select_average);
    if (selects && (update % config.select_every == 0 || update == num_updates)) {
      const auto t = Clock::now();
      log.validation_success = validation_success(*policy.net, validation_target, config);
      if (averages) log.validation_average_success = validation_success(*average, validation_target, config);
      log.validation_seconds = seconds_since(t);
      // The average wins this update only when strictly better than the policy (NaN compares false).
      const bool from_average = log.validation_average_success > log.validation_success;
      const double success = from_average ? log.validation_average_success : log.validation_success;
      if (summary.selected_update == 0 || success >= summary.selected_success) {
        copy_weights(from_average ? *average : *policy.net, *selected);
        summary.selected_update = update, summary.selected_success = success;
        summary.selected_average = from_average;
      }
    }
    log.seconds = seconds_before + seconds_since(run_start);
    log.steps_per_second = double(steps_per_update) / seconds_since(update_start);
    summary.flops += log.flops;

    // The curriculum's success estimates are logged with or without it (without: of random growth alone).
    for (const env::EpisodeStats& episode : finished) curriculum.record(episode.start_moves, episode.success);
    if (config.curriculum) {
      envs.set_start_distribution(curriculum.distribution());
      if (!config.greedy_random_starts) greedy_envs.set_start_distribution(curriculum.distribution());
    }
    log_curriculum_estimates(curriculum, log);

    summary.log.push_back(log);
    if (writes_files) write_metrics_csv(options.out_dir + "/metrics.csv", summary.log);
    if (options.progress && writes_files) {
      const double rate = double(summary.steps - (first_update - 1) * steps_per_update) / seconds_since(run_start);
      std::fprintf(stderr,
                   "[train] update %d/%d | %lld/%lld steps | %.0f steps/s | ETA %s | success %.0f%% of %d | "
                   "return %.3f | kl %.4f | clip %.3f | ev %.2f",
                   update, num_updates, summary.steps, num_updates * steps_per_update, rate,
                   format_duration(double(num_updates - update) * steps_per_update / rate).c_str(),
                   100 * log.success_rate, log.episodes, log.episode_return, log.approx_kl, log.clip_fraction,
                   log.explained_variance);
      if (config.end_loops) std::fprintf(stderr, " | looped %.0f%%", 100 * log.loop_rate);
      if (config.curriculum) std::fprintf(stderr, " | random starts %.0f%%", 100 * log.start_random_share);
      if (labeller) std::fprintf(stderr, " | optimal moves %.0f%%", 100 * log.optimal_action_share);
      if (planner) std::fprintf(stderr, " | greedy = planner %.0f%%", 100 * log.optimal_action_share);
      std::fprintf(stderr, " | moved back %.1f%%", 100 * log.reversal_share);
      if (revisit_rows > 0)
        std::fprintf(stderr, " | greedy: back %.1f%%, success %.0f%%, looped %.0f%% of %d",
                     100 * log.greedy_revisit_share, 100 * log.greedy_success_rate, 100 * log.greedy_loop_rate,
                     rollout.greedy_episodes);
      if (self_imitates)
        std::fprintf(stderr, " | self-imitation %d states, %.0f%% pull", log.self_imitation_states,
                     100 * log.self_imitation_positive);
      if (!std::isnan(log.validation_success)) {
        std::fprintf(stderr, " | validation %.1f%%", 100 * log.validation_success);
        if (averages) std::fprintf(stderr, ", average %.1f%%", 100 * log.validation_average_success);
        std::fprintf(stderr, " (best %.1f%% at update %d%s)", 100 * summary.selected_success, summary.selected_update,
                     summary.selected_average ? ", average" : "");
      }
      std::fputc('\n', stderr);
    }
    // A checkpoint holds one process's environments: none with several ranks.
    const bool checkpoint = (config.checkpoint_every > 0 && update % config.checkpoint_every == 0) || update == num_updates;
    if (checkpoint && ranks.world_size() == 1)
      save_checkpoint(options.out_dir,
                      TrainingState{update, episode_start, curriculum.save_state(), greedy_envs.save_state(),
                                    self_imitates ? replay.save_state() : "", summary.selected_update, summary.selected_success, summary.selected_average},
                      *policy.net, optimizer, envs, generator, selects ? selected.get() : nullptr, averages ? average.get() : nullptr);
    if (options.on_update) options.on_update(log);
  }

  summary.seconds = summary.log.empty() ? 0 : summary.log.back().seconds;
  // The model last: the sweep takes its presence for a finished training.
  if (writes_files && selects) {
    gnn::save_model(policy.net, (fs::path(options.out_dir) / "last-model").string());
    write_json_file(options.out_dir + "/selection.json", selection_json(summary, config, validation_target));
    save_trained_model(options.out_dir, selected);
  } else if (writes_files) {
    save_trained_model(options.out_dir, policy.net);
  }
  return summary;
}

}  // namespace cubeswarm::ppo
