#include "ppo/trainer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <torch/torch.h>

#include "env/solver.hpp"
#include "env/target.hpp"
#include "env/vec_env.hpp"
#include "gnn/masked_categorical.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/flops.hpp"
#include "ppo/gae.hpp"
#include "ppo/metrics.hpp"
#include "ppo/actor_critic.hpp"
#include "ppo/reversals.hpp"
#include "ppo/rollout.hpp"
#include "ppo/rollout_buffer.hpp"
#include "ppo/start_curriculum.hpp"
#include "ppo/timing.hpp"

namespace cubeswarm::ppo {
namespace {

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
  return {c.curriculum_max,        c.curriculum_window,       c.curriculum_floor,
          c.curriculum_random_min, c.curriculum_random_max, c.curriculum_steps_per_move};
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

void log_curriculum_estimates(const StartCurriculum& curriculum, UpdateLog& log) {
  log.level_success.fill(std::nan(""));
  for (std::size_t k = 0; k < curriculum.levels().size(); ++k)
    for (int level = 0; level < kLoggedLevels; ++level)
      if (curriculum.levels()[k] == 1 << level) log.level_success[level] = curriculum.level_success(int(k));
  log.random_growth_success = curriculum.random_growth_success();
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

TrainSummary train(TrainConfig config, const TrainOptions& options) {
  // ---- set-up: target, budget, environments, network, optimiser, storage ----
  validate(config);
  const std::vector<env::Target> targets = env::resolve_targets(config.target);
  const env::Target& target = targets.front();
  config = with_target_budget(std::move(config), targets);
  const int num_envs = config.num_envs, n_steps = config.n_steps;
  const long long steps_per_update = 1LL * n_steps * num_envs;
  const int num_updates = int((config.total_steps + steps_per_update - 1) / steps_per_update);

  torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(config.seed);

  StartCurriculum curriculum(curriculum_settings(config));
  env::VecEnv envs(targets, num_envs, config.seed, config.episode_steps,
                   config.curriculum ? curriculum.distribution() : env::StartDistribution::random_growth());
  // Demonstrations: the exact solver labels every rollout state with its optimal moves.
  const std::shared_ptr<const env::OptimalSolver> labeller =
      config.imitation_coef > 0 ? env::cached_solver(target) : nullptr;
  ActorCritic policy{gnn::PolicyNet(config.model), config.path == "dense"};
  gnn::orthogonal_init(*policy.net, config.seed);
  torch::optim::Adam optimizer(policy.net->parameters(),
                               torch::optim::AdamOptions(config.learning_rate).eps(config.adam_eps));
  RolloutBuffer buffer(n_steps, num_envs, envs.max_cubes());
  // Greedy shadow environment: the deployed (arg-max) policy's states, labelled for the imitation loss.
  const int greedy_rows = labeller ? config.imitation_greedy_rows : 0;
  env::VecEnv greedy_envs(target, 1, env::derive_seed(config.seed, 1u << 20), config.episode_steps,
                          envs.start_distribution());
  RolloutBuffer greedy_buffer(greedy_rows > 0 ? n_steps : 1, 1, target.size());
  const Demonstrations demonstrations{labeller.get(), greedy_rows > 0 ? &greedy_envs : nullptr, &greedy_buffer};
  std::vector<std::uint8_t> episode_start(num_envs, 1);
  std::vector<std::int64_t> reverse;  // per rollout sample: the move straight back (−1: none)

  std::filesystem::create_directories(options.out_dir);
  write_json_file(options.out_dir + "/config.json", to_json(config));
  TrainSummary summary;
  int first_update = 1;
  if (options.resume && has_checkpoint(options.out_dir)) {  // nothing to resume: from the beginning
    const TrainingState state = load_latest_checkpoint(options.out_dir, *policy.net, optimizer, envs, generator);
    first_update = state.update + 1;
    if (config.curriculum) curriculum.load_state(state.curriculum);
    greedy_envs.load_state(state.greedy_environments);  // also when unused: the next checkpoint saves it
    episode_start = state.episode_start;
    summary.log = read_metrics_csv(options.out_dir + "/metrics.csv", state.update);
    if (!summary.log.empty()) summary.steps = summary.log.back().steps, summary.seconds = summary.log.back().seconds;
  } else {
    remove_checkpoints(options.out_dir);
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
    const RolloutResult rollout =
        collect_rollout(policy, envs, buffer, episode_start, generator, float(config.gamma), demonstrations);
    log.env_seconds = rollout.env_seconds;
    log.label_seconds = rollout.label_seconds;
    log.rollout_forward_seconds = rollout.forward_seconds;
    log.flops = forward_flops_per_node * double(rollout.forward_nodes);
    log.episodes = rollout.episodes;
    compute_gae(n_steps, num_envs, buffer.rewards.data(), buffer.values.data(), buffer.episode_starts.data(),
                rollout.last_values.data(), rollout.last_dones.data(), float(config.gamma),
                float(config.gae_lambda), buffer.advantages.data(), buffer.returns.data());
    log.explained_variance = explained_variance(buffer.values, buffer.returns);
    label_reversals(buffer, reverse);
    long long reversals = 0;
    for (int i = 0; i < buffer.size(); ++i) reversals += buffer.actions[i] == reverse[i];
    log.reversal_share = double(reversals) / double(buffer.size());

    // ---- update: n_epochs passes of shuffled minibatches through the batched forward ----
    const double imitation_coef =
        config.imitation_decay ? config.imitation_coef * double(num_updates - update) / double(std::max(1, num_updates - 1))
                               : config.imitation_coef;
    policy.net->train();
    int minibatches = 0;
    gnn::GraphBatch batch;
    std::vector<graph::Ensemble> observations;
    std::vector<const graph::Ensemble*> observation_ptrs;
    std::vector<std::uint8_t> masks, optimal;
    for (int epoch = 0; epoch < config.n_epochs; ++epoch) {
      const torch::Tensor order = torch::randperm(buffer.size(), generator, torch::kInt64);
      const std::int64_t* perm = order.data_ptr<std::int64_t>();
      // Greedy states for the imitation rows: a permutation per epoch, read cyclically.
      const torch::Tensor greedy_order =
          greedy_rows > 0 ? torch::randperm(greedy_buffer.size(), generator, torch::kInt64) : torch::Tensor();
      int greedy_cursor = 0;
      for (int start = 0; start < buffer.size(); start += config.batch_size) {
        const int B = std::min(config.batch_size, buffer.size() - start), rows = B + greedy_rows;
        auto t = Clock::now();
        observations.clear();
        observation_ptrs.clear();
        masks.clear();  // the rows' masks back to back (sizes may differ)
        optimal.clear();
        std::int64_t nodes = 0;
        torch::Tensor actions = torch::empty({B}, torch::kInt64), reverse_actions = torch::empty({B}, torch::kInt64),
                      old_log_prob = torch::empty({B}),
                      advantages = torch::empty({B}), returns = torch::empty({B});
        for (int b = 0; b < B; ++b) {
          const int i = int(perm[start + b]);
          const int n = buffer.num_cubes(i);
          nodes += n;
          observations.emplace_back(std::vector<graph::Cell>(buffer.positions(i), buffer.positions(i) + n));
          masks.insert(masks.end(), buffer.mask(i), buffer.mask(i) + 2 * n);
          if (labeller) optimal.insert(optimal.end(), buffer.optimal(i), buffer.optimal(i) + 2 * n);
          actions.data_ptr<std::int64_t>()[b] = buffer.actions[i];
          reverse_actions.data_ptr<std::int64_t>()[b] = reverse[i];
          old_log_prob.data_ptr<float>()[b] = buffer.log_probs[i];
          advantages.data_ptr<float>()[b] = buffer.advantages[i];
          returns.data_ptr<float>()[b] = buffer.returns[i];
        }
        for (int b = B; b < rows; ++b) {
          const int i = int(greedy_order.data_ptr<std::int64_t>()[greedy_cursor++ % greedy_buffer.size()]);
          const int n = greedy_buffer.num_cubes(i);
          nodes += n;
          observations.emplace_back(std::vector<graph::Cell>(greedy_buffer.positions(i), greedy_buffer.positions(i) + n));
          masks.insert(masks.end(), greedy_buffer.mask(i), greedy_buffer.mask(i) + 2 * n);
          optimal.insert(optimal.end(), greedy_buffer.optimal(i), greedy_buffer.optimal(i) + 2 * n);
        }
        for (const graph::Ensemble& o : observations) observation_ptrs.push_back(&o);
        if (B > 1) advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8);

        // PPO's terms on the first B rows (the rollout's samples); imitation on every row.
        const gnn::PolicyOutput out = policy.evaluate(observation_ptrs, batch);
        const gnn::MaskedCategorical dist(out.logits, mask_tensor(masks.data(), 1, std::int64_t(masks.size())), batch);
        const torch::Tensor log_prob = dist.log_probs().narrow(0, 0, B).gather(1, actions.view({-1, 1})).squeeze(1);
        const torch::Tensor ratio = torch::exp(log_prob - old_log_prob);
        const torch::Tensor policy_loss =
            -torch::min(advantages * ratio, advantages * torch::clamp(ratio, 1 - config.clip_range, 1 + config.clip_range))
                 .mean();
        const torch::Tensor value_loss = torch::mse_loss(out.value.narrow(0, 0, B), returns);
        const torch::Tensor entropy_loss = -dist.entropy().narrow(0, 0, B).mean();
        torch::Tensor loss = policy_loss + config.ent_coef * entropy_loss + config.vf_coef * value_loss;
        // Imitation: raise the probability of the set of optimal moves (any shortest path will do).
        torch::Tensor imitation_loss;
        if (labeller) {
          // One target when labelled (with_target_budget): rows of equal width, as dist.log_probs().
          const torch::Tensor not_optimal = mask_tensor(optimal.data(), rows, 2 * target.size()).logical_not();
          imitation_loss = -dist.log_probs().masked_fill(not_optimal, -INFINITY).logsumexp(1).mean();
          loss = loss + imitation_coef * imitation_loss;
        }
        // Reversals: lower the probability of moving the last cube straight back (rows that have one).
        torch::Tensor reversal_loss;
        if (config.reversal_coef > 0) {
          const torch::Tensor has_reverse = reverse_actions.ge(0).to(torch::kFloat);
          const torch::Tensor p_reverse =
              dist.log_probs().narrow(0, 0, B).gather(1, reverse_actions.clamp_min(0).view({-1, 1})).squeeze(1).exp();
          reversal_loss = -(torch::log1p(-p_reverse.clamp_max(1 - 1e-6)) * has_reverse).sum() / B;
          loss = loss + config.reversal_coef * reversal_loss;
        }
        log.update_forward_seconds += seconds_since(t);

        t = Clock::now();
        optimizer.zero_grad();
        loss.backward();
        log.backward_seconds += seconds_since(t);

        t = Clock::now();
        torch::nn::utils::clip_grad_norm_(policy.net->parameters(), config.max_grad_norm);
        optimizer.step();
        log.optimizer_seconds += seconds_since(t);

        {
          torch::NoGradGuard no_grad;
          const torch::Tensor log_ratio = log_prob - old_log_prob;
          log.approx_kl += ((torch::exp(log_ratio) - 1) - log_ratio).mean().item<double>();
          log.clip_fraction += ((ratio - 1).abs() > config.clip_range).to(torch::kFloat).mean().item<double>();
          if (minibatches == 0) log.first_ratio_error = (ratio - 1).abs().max().item<double>();
          log.policy_loss += policy_loss.item<double>();
          log.value_loss += value_loss.item<double>();
          log.entropy_loss += entropy_loss.item<double>();
          if (labeller) log.imitation_loss += imitation_loss.item<double>();
          if (config.reversal_coef > 0) log.reversal_loss += reversal_loss.item<double>();
        }
        log.flops += 3 * forward_flops_per_node * double(nodes);
        ++minibatches;
      }
    }
    for (double* x : {&log.approx_kl, &log.clip_fraction, &log.policy_loss, &log.value_loss, &log.entropy_loss,
                      &log.imitation_loss, &log.reversal_loss})
      *x /= minibatches;

    // ---- bookkeeping: statistics, curriculum, log, checkpoint ----
    const double nan = std::nan("");
    log.episode_return = log.episodes ? rollout.return_sum / log.episodes : nan;
    log.episode_length = log.episodes ? rollout.length_sum / log.episodes : nan;
    log.success_rate = log.episodes ? rollout.successes / log.episodes : nan;
    summary.steps += steps_per_update;
    log.steps = summary.steps;
    log.optimal_action_share = labeller ? double(rollout.optimal_actions) / double(steps_per_update) : nan;
    log.labelled_states = (summary.log.empty() ? 0 : summary.log.back().labelled_states) +
                          (labeller ? steps_per_update + (greedy_rows > 0 ? n_steps : 0) : 0);
    log.greedy_success_rate = rollout.greedy_episodes ? rollout.greedy_successes / rollout.greedy_episodes : nan;
    log.seconds = seconds_before + seconds_since(run_start);
    log.steps_per_second = double(steps_per_update) / seconds_since(update_start);
    summary.flops += log.flops;

    if (config.curriculum) {
      for (const env::EpisodeStats& episode : rollout.finished) curriculum.record(episode.start_moves, episode.success);
      envs.set_start_distribution(curriculum.distribution());
      greedy_envs.set_start_distribution(curriculum.distribution());
    }
    log_curriculum_estimates(curriculum, log);

    summary.log.push_back(log);
    write_metrics_csv(options.out_dir + "/metrics.csv", summary.log);
    if (options.progress) {
      const double rate = double(summary.steps - (first_update - 1) * steps_per_update) / seconds_since(run_start);
      std::fprintf(stderr,
                   "[train] update %d/%d | %lld/%lld steps | %.0f steps/s | ETA %s | success %.0f%% of %d | "
                   "return %.3f | kl %.4f | clip %.3f | ev %.2f",
                   update, num_updates, summary.steps, num_updates * steps_per_update, rate,
                   format_duration(double(num_updates - update) * steps_per_update / rate).c_str(),
                   100 * log.success_rate, log.episodes, log.episode_return, log.approx_kl, log.clip_fraction,
                   log.explained_variance);
      if (config.curriculum) std::fprintf(stderr, " | random starts %.0f%%", 100 * log.start_random_share);
      if (labeller) std::fprintf(stderr, " | optimal moves %.0f%%", 100 * log.optimal_action_share);
      std::fprintf(stderr, " | moved back %.1f%%", 100 * log.reversal_share);
      std::fputc('\n', stderr);
    }
    if ((config.checkpoint_every > 0 && update % config.checkpoint_every == 0) || update == num_updates)
      save_checkpoint(options.out_dir,
                      TrainingState{update, episode_start, curriculum.save_state(), greedy_envs.save_state()},
                      *policy.net, optimizer, envs, generator);
    if (options.on_update) options.on_update(log);
  }

  summary.seconds = summary.log.empty() ? 0 : summary.log.back().seconds;
  // The model last: the sweep takes its presence for a finished training.
  write_training_curve_svg(options.out_dir + "/curve.svg", summary.log, config.target);
  save_trained_model(options.out_dir, policy.net);
  return summary;
}

}  // namespace cubeswarm::ppo
