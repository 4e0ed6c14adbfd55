#include "ppo/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include <torch/torch.h>

#include "env/environment.hpp"
#include "env/random.hpp"
#include "env/lower_bound.hpp"
#include "env/planner.hpp"
#include "env/visited_configurations.hpp"
#include "env/solver.hpp"
#include "gnn/masked_categorical.hpp"
#include "gnn/policy_ensemble.hpp"
#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {
namespace {

void start_episode(env::Environment& episode, const EvalConfig& config, env::Rng& rng) {
  if (!config.start_cells.empty()) return episode.reset(config.start_cells);
  env::start_episode(episode, config.start, rng, false);
}

}  // namespace

int greedy_action(const float* scores, const std::uint8_t* mask, std::size_t n, TieBreak ties, env::Rng& rng,
                  const int* last_moved, int actions_per_cube) {
  int best = -1;
  for (std::size_t a = 0; a < n; ++a)
    if (mask[a] && (best < 0 || scores[a] > scores[best])) best = int(a);
  if (ties == TieBreak::kFirst) return best;
  const float floor = scores[best] - kTieTolerance;
  if (ties == TieBreak::kStale) {
    if (!last_moved) throw std::invalid_argument("greedy_action: the stale tie rule needs each cube's last move");
    int pick = -1;
    for (std::size_t a = 0; a < n; ++a)
      if (mask[a] && scores[a] >= floor &&
          (pick < 0 || last_moved[a / actions_per_cube] < last_moved[pick / actions_per_cube]))
        pick = int(a);
    return pick;
  }
  std::uint64_t tied = 0;
  for (std::size_t a = 0; a < n; ++a) tied += mask[a] && scores[a] >= floor;
  std::uint64_t pick = env::uniform_below(rng, tied);
  for (std::size_t a = 0; a < n; ++a)
    if (mask[a] && scores[a] >= floor && pick-- == 0) return int(a);
  return best;  // unreachable: `pick` < `tied`
}

TieBreak parse_tie_break(const std::string& text) {
  if (text == "first") return TieBreak::kFirst;
  if (text == "random") return TieBreak::kRandom;
  if (text == "stale") return TieBreak::kStale;
  throw std::invalid_argument("unknown tie rule '" + text + "' (expected first, random or stale)");
}

std::string to_string(TieBreak ties) {
  switch (ties) {
    case TieBreak::kFirst: return "first";
    case TieBreak::kRandom: return "random";
    case TieBreak::kStale: return "stale";
  }
  return "?";
}

NoRevisit parse_no_revisit(const std::string& text) {
  if (text == "off") return NoRevisit::kOff;
  if (text == "walk") return NoRevisit::kWalk;
  if (text == "configuration") return NoRevisit::kConfiguration;
  throw std::invalid_argument("unknown no-revisit rule '" + text + "' (expected off, walk or configuration)");
}

std::string to_string(NoRevisit rule) {
  switch (rule) {
    case NoRevisit::kOff: return "off";
    case NoRevisit::kWalk: return "walk";
    case NoRevisit::kConfiguration: return "configuration";
  }
  return "?";
}

ActionMode parse_action_mode(const std::string& text) {
  if (text == "greedy") return ActionMode::kGreedy;
  if (text == "sample") return ActionMode::kSample;
  if (text == "unstuck") return ActionMode::kUnstuck;
  throw std::invalid_argument("unknown action mode '" + text + "' (expected greedy, sample or unstuck)");
}

std::string to_string(ActionMode mode) {
  switch (mode) {
    case ActionMode::kGreedy: return "greedy";
    case ActionMode::kSample: return "sample";
    case ActionMode::kUnstuck: return "unstuck";
  }
  return "?";
}

EvalSummary evaluate(gnn::PolicyNetImpl& net, const env::Target& target, const EvalConfig& config) {
  return evaluate(gnn::PolicyEnsemble({&net}), target, config);
}

EvalSummary evaluate(const gnn::PolicyEnsemble& policy, const env::Target& target, const EvalConfig& config) {
  if (config.episodes <= 0) throw std::invalid_argument("evaluation needs at least one episode");
  const env::SwarmModel& swarm = *target.swarm;
  if (policy.swarm() != swarm.name() || policy.actions() != swarm.actions_per_cube())
    throw std::invalid_argument("the model is for swarm " + policy.swarm() + ", the target '" + target.name +
                                "' for " + swarm.name() + " (pass --swarm " + policy.swarm() + ")");
  EvalSummary summary;
  summary.config = config;
  summary.num_cubes = target.size();
  summary.episodes = config.episodes;
  summary.results.resize(config.episodes);
  const env::Connectivity connectivity =
      config.radius < 0 ? env::Connectivity::global() : env::Connectivity::local(config.radius);
  const std::shared_ptr<const env::OptimalSolver> solver =
      config.optimal && target.size() <= env::max_solver_cubes(target) ? env::cached_solver(target) : nullptr;

  std::vector<env::Environment> episodes;
  std::vector<env::Rng> rngs;
  // Configurations seen, per episode: unstuck mode, and greedy with end_loops.
  const bool tabu = config.no_revisit == NoRevisit::kConfiguration, walking = config.no_revisit == NoRevisit::kWalk;
  const bool track_visits = config.mode == ActionMode::kUnstuck || (config.mode == ActionMode::kGreedy && config.end_loops) || tabu;
  std::vector<env::VisitedConfigurations> visited;
  std::vector<std::vector<int>> movers;  // per episode with visits tracked: the cube of every move
  const bool stale = config.ties == TieBreak::kStale;
  std::vector<env::MoveRecency> recency;  // per episode with TieBreak::kStale
  const bool memory = policy.reads_memory();
  if (config.no_revisit != NoRevisit::kOff && config.mode != ActionMode::kGreedy)
    throw std::invalid_argument("the no-revisit rules are greedy only");
  std::vector<env::CubeWalk> walks(walking ? std::size_t(config.episodes) : 0);  // per episode with NoRevisit::kWalk
  // What must repeat besides the configuration for a revisit to prove a loop: the state the policy's
  // choices depend on (stale ties: the order of last moves; memory: which cubes have moved, told apart
  // by their number since the set only grows; the walk rule: the walk). `mover` ≥ 0: what it will be
  // once that cube moves (the configuration rule's look ahead, which has no walk).
  auto loop_salt = [&](int i, int mover = -1) {
    return (stale ? recency[i].order_hash_after(mover) : 0) ^ (memory ? episodes[i].moved_salt(mover) : 0) ^
           (walking ? walks[std::size_t(i)].hash() : 0);
  };
  std::optional<env::MoveLowerBound> bound;
  std::optional<env::Planner> planner;
  // The bound and the planner are the square lattice's (issue 11); a 3D target beyond the solver gets neither.
  if (!solver && target.swarm->lattice().dimension() == 2) bound.emplace(target.cells), planner.emplace(target);
  std::vector<std::uint8_t> revisiting(config.episodes, 0);  // the current configuration came before
  std::vector<int> running;
  episodes.reserve(config.episodes);
  for (int i = 0; i < config.episodes; ++i) {
    episodes.emplace_back(target, config.max_steps);
    rngs.emplace_back(env::derive_seed(config.seed, std::uint64_t(i)));
    start_episode(episodes[i], config, rngs[i]);
    EpisodeResult& result = summary.results[i];
    const std::vector<graph::Cell>& start = episodes[i].ensemble().positions();
    if (solver) result.optimal = solver->distance(start).value_or(-1);
    if (bound) result.lower_bound = (*bound)(start).moves;
    if (planner && i < config.planner_episodes && !episodes[i].terminated()) {
      const env::Plan plan = planner->plan(start);
      result.planner = plan.reached ? int(plan.moves.size()) : -1;
      result.planner_failed = !plan.reached;
    }
    if (config.record_paths) result.path.push_back(start);
    if (config.record_starts) result.start = start;
    if (stale) recency.emplace_back(target.size());
    if (track_visits) {
      visited.emplace_back();
      visited[i].visit(episodes[i].ensemble(), 0, loop_salt(i));
      movers.emplace_back();
    }
    const std::vector<std::uint8_t>& global = episodes[i].legal_mask(env::Connectivity::global());
    result.frozen = std::find(global.begin(), global.end(), 1) == global.end();
    if (episodes[i].terminated()) result.success = true;  // a fixed start already on the target
    else if (!result.frozen) running.push_back(i);
  }
  const int N = target.size();
  std::vector<std::uint8_t> optimal(std::size_t(swarm.num_actions(N)));
  // Whether only `cubes` (sorted) may move under the test-time mask while another may under the global check.
  auto locked = [&](env::Environment& episode, const std::vector<int>& cubes) {
    if (connectivity.is_global()) return false;
    auto another_moves = [&](const std::vector<std::uint8_t>& mask) {
      for (std::size_t a = 0; a < mask.size(); ++a)
        if (mask[a] && !std::binary_search(cubes.begin(), cubes.end(), swarm.cube_of(int(a)))) return true;
      return false;
    };
    return !another_moves(episode.legal_mask(connectivity)) && another_moves(episode.legal_mask(env::Connectivity::global()));
  };
  // Executes `action` in episode i with its bookkeeping; true when the episode goes on.
  auto act = [&](int i, int action) {
    env::Environment& episode = episodes[i];
    EpisodeResult& result = summary.results[i];
    // The whole global mask only for the solver; one action's check otherwise (O(1) as a rule).
    const std::vector<std::uint8_t>* global_mask = solver ? &episode.legal_mask(env::Connectivity::global()) : nullptr;
    if (global_mask ? !(*global_mask)[action] : !swarm.legal_move(episode.ensemble(), action, env::Connectivity::global()))
      ++result.globally_illegal;
    if (solver) {
      solver->optimal_actions(episode.ensemble(), global_mask->data(), optimal.data());
      result.optimal_moves += optimal[action];
    }
    if (track_visits) movers[i].push_back(swarm.cube_of(action));
    if (stale) recency[i].moved(swarm.cube_of(action), result.moves);
    const graph::Cell from = episode.ensemble().position(swarm.cube_of(action));
    const env::StepResult step = episode.step(action);
    if (walking)
      walks[std::size_t(i)].moved(swarm.cube_of(action), from, episode.ensemble().position(swarm.cube_of(action)));
    ++result.moves;
    if (config.record_paths) result.path.push_back(episode.ensemble().positions());
    if (step.terminated) result.success = true;
    if (step.terminated || step.truncated) return false;
    if (track_visits) {
      const std::optional<int> first = visited[i].visit(episode.ensemble(), result.moves, loop_salt(i));
      revisiting[i] = first.has_value();
      if (first) {
        result.loop_length = result.moves - *first;
        std::vector<int> loop(movers[i].end() - result.loop_length, movers[i].end());
        std::sort(loop.begin(), loop.end());
        loop.erase(std::unique(loop.begin(), loop.end()), loop.end());
        result.loop_cubes = int(loop.size());
        result.locked = locked(episode, loop);
      }
    }
    if (revisiting[i] && config.mode == ActionMode::kGreedy) {
      result.looped = true;
      return false;
    }
    return true;
  };
  // The greedy action of episode i over its test-time mask, less the moves the no-revisit rule takes
  // away; −1 (the episode is stuck) when it leaves none.
  std::vector<std::uint8_t> allowed;
  auto arg_max = [&](int i, const float* scores, const std::uint8_t* mask, std::size_t n) {
    auto best = [&](const std::uint8_t* m) {
      return greedy_action(scores, m, n, config.ties, rngs[i], stale ? recency[i].last_moved().data() : nullptr,
                           swarm.actions_per_cube());
    };
    if (config.no_revisit == NoRevisit::kOff || (walking && walks[std::size_t(i)].cube() < 0)) return best(mask);
    const graph::Ensemble& ensemble = episodes[std::size_t(i)].ensemble();
    auto destination = [&](int action) { return swarm.move_of_legal_action(ensemble, action).to; };
    allowed.assign(mask, mask + n);
    auto stuck = [&] {
      if (std::find(allowed.begin(), allowed.end(), 1) != allowed.end()) return false;
      summary.results[std::size_t(i)].stuck = true;
      return true;
    };
    if (walking) {  // only the walker's moves can go back
      const env::CubeWalk& walk = walks[std::size_t(i)];
      for (int k = 0; k < swarm.actions_per_cube(); ++k) {
        const int a = swarm.action_of(walk.cube(), k);
        if (allowed[std::size_t(a)] && walk.revisits(walk.cube(), destination(a))) allowed[std::size_t(a)] = 0;
      }
      return stuck() ? -1 : best(allowed.data());
    }
    // The configuration rule: the best move whose outcome is new, looked at best first (most are).
    while (!stuck()) {
      const int a = best(allowed.data());
      const int cube = swarm.cube_of(a);
      if (!visited[std::size_t(i)].contains_after(ensemble, cube, destination(a), loop_salt(i, cube))) return a;
      allowed[std::size_t(a)] = 0;
    }
    return -1;
  };
  auto mask_or_stuck = [&](int i) -> const std::vector<std::uint8_t>* {
    const std::vector<std::uint8_t>& mask = episodes[i].legal_mask(connectivity);
    if (std::find(mask.begin(), mask.end(), 1) != mask.end()) return &mask;
    summary.results[i].stuck = true;
    summary.results[i].locked = locked(episodes[i], {});
    return nullptr;
  };

  torch::NoGradGuard no_grad;
  policy.eval();
  if (config.incremental) {
    if (config.mode != ActionMode::kGreedy) throw std::invalid_argument("incremental evaluation is greedy only");
    gnn::EnsembleInference inference(policy);
    for (int i : running) {
      inference.reset(episodes[i].ensemble(), episodes[i].moved().data());
      while (const std::vector<std::uint8_t>* mask = mask_or_stuck(i)) {
        const int action = arg_max(i, inference.logits().data(), mask->data(), mask->size());
        if (action < 0) break;
        const int cube = swarm.cube_of(action);
        const graph::Cell from = episodes[i].ensemble().position(cube);
        if (!act(i, action)) break;
        inference.moved(episodes[i].ensemble(), from, cube, episodes[i].moved().data());
      }
    }
    running.clear();
  }

  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(config.seed);
  while (!running.empty()) {
    std::vector<int> acting;
    std::vector<const graph::Ensemble*> ensembles;
    gnn::CubeMemory moved;
    std::vector<std::uint8_t> masks;
    for (int i : running) {
      const std::vector<std::uint8_t>* mask = mask_or_stuck(i);
      if (!mask) continue;
      acting.push_back(i);
      ensembles.push_back(&episodes[i].ensemble());
      if (memory) moved.push_back(episodes[i].moved().data());
      masks.insert(masks.end(), mask->begin(), mask->end());
    }
    running.clear();
    if (acting.empty()) break;

    const gnn::GraphBatch batch = gnn::make_batch(ensembles, policy.kernel(), policy.lattice(), moved);
    const gnn::PolicyOutput out = policy.forward(batch);
    const torch::Tensor mask_tensor =
        torch::from_blob(masks.data(), {std::int64_t(acting.size()), std::int64_t(swarm.num_actions(N))}, torch::kUInt8).to(torch::kBool);
    const gnn::MaskedCategorical dist(out.logits, mask_tensor, batch);
    const torch::Tensor log_probs = dist.log_probs().contiguous();  // [acting][actions], the masked ones −inf
    const std::size_t width = std::size_t(log_probs.size(1));
    const torch::Tensor sampled = config.mode == ActionMode::kGreedy ? torch::Tensor() : dist.sample(generator).contiguous();
    for (std::size_t k = 0; k < acting.size(); ++k) {
      const int i = acting[k];
      const bool sample = config.mode == ActionMode::kSample || (config.mode == ActionMode::kUnstuck && revisiting[i]);
      const int action = sample ? int(sampled.data_ptr<std::int64_t>()[k])
                                : arg_max(i, log_probs.data_ptr<float>() + k * width, masks.data() + k * width, width);
      if (action >= 0 && act(i, action)) running.push_back(i);
    }
  }

  int successes = 0, with_optimum = 0, with_bound = 0, with_plan = 0, bounded = 0;
  double moves = 0, optimal_moves = 0, ratio = 0, bound_ratio = 0, bound_moves = 0;
  double plan_ratio = 0, plan_moves = 0, moves_beside_plan = 0;
  long long executed = 0, executed_optimal = 0;
  for (const EpisodeResult& r : summary.results) {
    summary.globally_illegal_moves += r.globally_illegal;
    executed += r.moves;
    executed_optimal += r.optimal_moves;
    summary.stuck_episodes += r.stuck;
    summary.looped_episodes += r.looped;
    if (r.looped) summary.longest_loop = std::max(summary.longest_loop, r.loop_length);
    summary.single_cube_loops += r.looped && r.loop_cubes == 1;
    summary.locked_episodes += r.locked;
    summary.frozen_starts += r.frozen;
    summary.planner_starts += r.planner >= 0 || r.planner_failed;
    summary.planner_failures += r.planner_failed;
    if (r.lower_bound >= 0 && !r.frozen) ++bounded, bound_moves += double(r.lower_bound) / N;
    if (!r.success) continue;
    if (r.lower_bound > 0) ++with_bound, bound_ratio += double(r.moves) / r.lower_bound;
    if (r.planner > 0) {
      ++with_plan;
      plan_ratio += double(r.moves) / r.planner;
      plan_moves += double(r.planner) / N;
      moves_beside_plan += double(r.moves) / N;
    }
    ++successes;
    moves += double(r.moves) / N;
    if (r.optimal > 0) {  // (a start on the target has optimum 0 and no ratio)
      ++with_optimum;
      ratio += double(r.moves) / r.optimal;
      optimal_moves += double(r.optimal) / N;
    }
  }
  const double nan = std::nan("");
  summary.success_rate = summary.frozen_starts < config.episodes
                             ? double(successes) / (config.episodes - summary.frozen_starts) : nan;
  summary.lower_bound_ratio = with_bound ? bound_ratio / with_bound : nan;
  summary.planner_ratio = with_plan ? plan_ratio / with_plan : nan;
  summary.planner_moves_per_cube = with_plan ? plan_moves / with_plan : nan;
  summary.moves_per_cube_planner_starts = with_plan ? moves_beside_plan / with_plan : nan;
  summary.lower_bound_per_cube = bounded ? bound_moves / bounded : nan;
  summary.moves_per_cube = successes ? moves / successes : nan;
  summary.optimal_ratio = with_optimum ? ratio / with_optimum : nan;
  summary.optimal_moves_per_cube = with_optimum ? optimal_moves / with_optimum : nan;
  summary.optimal_move_share = solver && executed ? double(executed_optimal) / double(executed) : nan;
  return summary;
}

nlohmann::json to_json(const EvalSummary& s) {
  auto number_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j = {
      {"success_rate", s.success_rate},
      {"moves_per_cube", number_or_null(s.moves_per_cube)},
      {"optimal_ratio", number_or_null(s.optimal_ratio)},
      {"optimal_moves_per_cube", number_or_null(s.optimal_moves_per_cube)},
      {"optimal_move_share", number_or_null(s.optimal_move_share)},
      {"globally_illegal_moves", s.globally_illegal_moves},
      {"stuck_episodes", s.stuck_episodes},
      {"episodes", s.episodes},
      {"cubes", s.num_cubes},
      {"mode", to_string(s.config.mode)},
      {"radius", s.config.radius < 0 ? nlohmann::json("global") : nlohmann::json(s.config.radius)},
      {"seed", s.config.seed},
  };
  if (s.config.ties != TieBreak::kFirst) j["ties"] = to_string(s.config.ties);
  if (s.config.no_revisit != NoRevisit::kOff) j["no_revisit"] = to_string(s.config.no_revisit);
  if (const int m = s.config.start.single_perturbation()) j["perturbation"] = m;
  if (std::isnan(s.optimal_ratio) && !s.results.empty() && s.results[0].lower_bound >= 0) {
    j["lower_bound_ratio"] = number_or_null(s.lower_bound_ratio);
    j["planner_ratio"] = number_or_null(s.planner_ratio);
    j["planner_moves_per_cube"] = number_or_null(s.planner_moves_per_cube);
    j["moves_per_cube_planner_starts"] = number_or_null(s.moves_per_cube_planner_starts);
    j["lower_bound_per_cube"] = number_or_null(s.lower_bound_per_cube);
    j["planner_starts"] = s.planner_starts;
    j["planner_failures"] = s.planner_failures;
  }
  if (s.frozen_starts) j["frozen_starts"] = s.frozen_starts;
  if (s.looped_episodes)
    j["looped_episodes"] = s.looped_episodes, j["longest_loop"] = s.longest_loop, j["single_cube_loops"] = s.single_cube_loops;
  if (s.looped_episodes || s.stuck_episodes) j["locked_episodes"] = s.locked_episodes;
  return j;
}

}  // namespace cubeswarm::ppo
