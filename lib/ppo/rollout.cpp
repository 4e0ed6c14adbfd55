#include "ppo/rollout.hpp"

#include <algorithm>

#include <torch/torch.h>


#include "gnn/masked_categorical.hpp"
#include "ppo/timing.hpp"

namespace cubeswarm::ppo {
RolloutResult collect_rollout(ActorCritic& policy, env::VecEnv& envs, RolloutBuffer& buffer,
                              std::vector<std::uint8_t>& episode_start, at::Generator& generator, float gamma,
                              const Demonstrations& demonstrations, const RolloutRanks& ranks) {
  torch::NoGradGuard no_grad;
  policy.net->eval();
  const env::OptimalSolver* labeller = demonstrations.labeller;
  env::VecEnv* greedy = demonstrations.greedy_envs;
  RolloutBuffer* shadow = demonstrations.greedy_buffer;
  const int num_envs = envs.num_envs(), num_greedy = greedy ? greedy->num_envs() : 0;
  Communicator single_process;
  Communicator& communicator = ranks.ranks ? *ranks.ranks : single_process;
  const EnvShare share = ranks.ranks ? ranks.share : EnvShare{0, num_envs, num_envs};
  RolloutResult result;
  std::vector<const graph::Ensemble*> current(num_envs + num_greedy), finals;
  gnn::CubeMemory current_memory(num_envs + num_greedy), final_memory;  // their cubes' moved flags
  std::vector<std::uint8_t> masks;  // both kinds of environment's masks side by side (with greedy rows)
  std::vector<std::int64_t> greedy_actions(num_greedy);
  // The shadow's episode starts as this rollout sees them (a step's start is the previous step's end):
  // label_revisits never looks before a rollout's first step, so nothing needs to carry over.
  std::vector<std::uint8_t> greedy_start(num_greedy, 1);
  std::vector<int> truncated_envs;
  gnn::GraphBatch batch;
  auto values_of = [&](const std::vector<const graph::Ensemble*>& ensembles, const gnn::CubeMemory& memory) {
    const auto t = Clock::now();
    const torch::Tensor v = policy.evaluate(ensembles, batch, memory).value.to(torch::kFloat).contiguous();
    result.forward_seconds += seconds_since(t);
    for (const graph::Ensemble* e : ensembles) result.forward_nodes += e->size();
    return v;
  };
  // A step's rewards into `to`. Truncation is not termination: the episode would have gone on, so the
  // truncated step's reward is bootstrapped with γ · V(final state).
  auto store_rewards = [&](const env::VecEnv& from, RolloutBuffer& to, int step) {
    finals.clear();
    final_memory.clear();
    truncated_envs.clear();
    for (int e = 0; e < from.num_envs(); ++e) {
      to.rewards[to.index(step, e)] = from.rewards()[e];
      if (from.truncated()[e]) {
        truncated_envs.push_back(e);
        finals.push_back(&from.final_ensemble(e));
        final_memory.push_back(from.final_moved(e).data());
      }
    }
    if (finals.empty()) return;
    const torch::Tensor v = values_of(finals, final_memory);
    for (std::size_t k = 0; k < finals.size(); ++k) to.rewards[to.index(step, truncated_envs[k])] += gamma * v.data_ptr<float>()[k];
  };
  auto last_values = [&](const env::VecEnv& from) {
    std::vector<const graph::Ensemble*> ensembles;
    gnn::CubeMemory memory;
    for (int e = 0; e < from.num_envs(); ++e) {
      ensembles.push_back(&from.ensemble(e));
      memory.push_back(from.environment(e).moved().data());
    }
    const torch::Tensor v = values_of(ensembles, memory);
    return std::vector<float>(v.data_ptr<float>(), v.data_ptr<float>() + from.num_envs());
  };

  for (int step = 0; step < buffer.n_steps(); ++step) {
    auto t = Clock::now();
    for (int e = 0; e < num_envs; ++e) {
      current[e] = &envs.ensemble(e);
      current_memory[e] = envs.environment(e).moved().data();
      buffer.store_observation(buffer.index(step, e), envs.ensemble(e), envs.mask(e), episode_start[e], current_memory[e]);
    }
    for (int g = 0; g < num_greedy; ++g) {
      current[num_envs + g] = &greedy->ensemble(g);
      current_memory[num_envs + g] = greedy->environment(g).moved().data();
      shadow->store_observation(shadow->index(step, g), greedy->ensemble(g), greedy->mask(g), greedy_start[g],
                                current_memory[num_envs + g]);
    }
    result.env_seconds += seconds_since(t);

    if (labeller) {
      t = Clock::now();
      auto label = [&](const env::VecEnv& from, int e, std::uint8_t* optimal) {
        const int width = from.num_actions(e);
        labeller->optimal_actions(from.ensemble(e), from.mask(e), optimal);
        labels_or_legal_mask(optimal, from.mask(e), width);
      };
      for (int e = 0; e < num_envs; ++e) label(envs, e, buffer.optimal(buffer.index(step, e)));
      for (int g = 0; g < num_greedy; ++g) label(*greedy, g, shadow->optimal(shadow->index(step, g)));
      result.label_seconds += seconds_since(t);
    }

    t = Clock::now();
    const gnn::PolicyOutput out = policy.evaluate(current, batch, current_memory);
    const std::uint8_t* all_masks = envs.masks();
    std::size_t total = envs.total_actions();
    if (num_greedy > 0) {  // one forward for both kinds of environment: their masks side by side
      masks.assign(envs.masks(), envs.masks() + total);
      masks.insert(masks.end(), greedy->masks(), greedy->masks() + greedy->total_actions());
      all_masks = masks.data();
      total = masks.size();
    }
    const gnn::MaskedCategorical dist(out.logits, mask_tensor(all_masks, 1, std::int64_t(total)), batch);
    // Drawn as one batch of every rank's environments (then the greedy ones), padded to the widest.
    torch::Tensor widest = torch::full({1}, dist.log_probs().size(1), torch::kInt64);
    communicator.max(widest);
    const gnn::MaskedCategorical::BatchRows rows{share.first, share.total + num_greedy, widest.item<std::int64_t>()};
    const torch::Tensor actions = dist.sample(rows, generator).contiguous();
    const torch::Tensor log_prob = dist.log_prob(actions).to(torch::kFloat).contiguous();
    const torch::Tensor value = out.value.to(torch::kFloat).contiguous();
    for (int e = 0; e < num_envs; ++e) {
      const int i = buffer.index(step, e);
      buffer.actions[i] = actions.data_ptr<std::int64_t>()[e];
      buffer.log_probs[i] = log_prob.data_ptr<float>()[e];
      buffer.values[i] = value.data_ptr<float>()[e];
      if (labeller) result.optimal_actions += buffer.optimal(i)[buffer.actions[i]];
    }
    if (num_greedy > 0) {
      const torch::Tensor modes = dist.mode().contiguous();
      std::copy(modes.data_ptr<std::int64_t>() + num_envs, modes.data_ptr<std::int64_t>() + num_envs + num_greedy,
                greedy_actions.begin());
      std::copy(greedy_actions.begin(), greedy_actions.end(), &shadow->actions[shadow->index(step, 0)]);
      if (demonstrations.greedy_advantages) {
        const torch::Tensor greedy_log_prob = dist.log_prob(modes).to(torch::kFloat).contiguous();
        for (int g = 0; g < num_greedy; ++g) {
          const int i = shadow->index(step, g);
          shadow->log_probs[i] = greedy_log_prob.data_ptr<float>()[num_envs + g];
          shadow->values[i] = value.data_ptr<float>()[num_envs + g];
        }
      }
    }
    result.forward_seconds += seconds_since(t);
    for (const graph::Ensemble* e : current) result.forward_nodes += e->size();

    t = Clock::now();
    envs.step(&buffer.actions[buffer.index(step, 0)]);
    std::copy_n(envs.loop_lengths(), num_envs, &buffer.loop_lengths[buffer.index(step, 0)]);
    if (num_greedy > 0) {
      greedy->step(greedy_actions.data());
      std::copy_n(greedy->loop_lengths(), num_greedy, &shadow->loop_lengths[shadow->index(step, 0)]);
      for (int g = 0; g < num_greedy; ++g) greedy_start[g] = greedy->terminated()[g] || greedy->truncated()[g];
      for (const env::EpisodeStats& episode : greedy->finished_episodes()) {
        ++result.greedy_episodes;
        result.greedy_successes += episode.success;
        result.greedy_loops += episode.looped;
      }
    }
    for (int e = 0; e < num_envs; ++e) episode_start[e] = envs.terminated()[e] || envs.truncated()[e];
    for (const env::EpisodeStats& episode : envs.finished_episodes()) {
      result.finished.push_back(episode);
      result.finished_steps.push_back(step);
    }
    result.env_seconds += seconds_since(t);
    store_rewards(envs, buffer, step);
    if (demonstrations.greedy_advantages) store_rewards(*greedy, *shadow, step);
  }

  result.last_values = last_values(envs);
  result.last_dones.assign(episode_start.begin(), episode_start.end());
  if (demonstrations.greedy_advantages) {
    result.greedy_last_values = last_values(*greedy);
    result.greedy_last_dones.assign(greedy_start.begin(), greedy_start.end());
  }
  return result;
}

bool labels_or_legal_mask(std::uint8_t* labels, const std::uint8_t* legal, int width) {
  if (std::find(labels, labels + width, std::uint8_t(1)) != labels + width) return true;
  std::copy(legal, legal + width, labels);
  return false;
}

}  // namespace cubeswarm::ppo
