#include "ppo/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <torch/torch.h>

#include "env/environment.hpp"
#include "env/random.hpp"
#include "env/solver.hpp"
#include "gnn/masked_categorical.hpp"
#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {
namespace {

// The configurations one episode has been in, as 64-bit hashes of the cube positions in an
// open-addressing table allocated once. (A set of strings allocated small blocks every step between
// the forward's tensors and fragmented glibc's heap: 1.9 GB held for 56 MB in use on 100 sunshield
// episodes.) A hash collision would count as a revisit: one sampled step, nothing worse.
class VisitedConfigurations {
 public:
  explicit VisitedConfigurations(int max_entries) {
    std::size_t capacity = 16;
    while (capacity < 2 * std::size_t(max_entries)) capacity *= 2;  // load factor at most 1/2
    slots_.assign(capacity, 0);
  }
  /// Records the configuration; false when it was already recorded.
  bool insert(const graph::Ensemble& ensemble) {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const graph::Cell& c : ensemble.positions())
      h = mix(h ^ (std::uint64_t(std::uint32_t(c.x)) << 32 | std::uint32_t(c.y)));
    if (h == 0) h = 1;  // 0 marks an empty slot
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      if (slots_[i] == h) return false;
      if (slots_[i] == 0) {
        slots_[i] = h;
        return true;
      }
    }
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::vector<std::uint64_t> slots_;
};

void start_episode(env::Environment& episode, const EvalConfig& config, env::Rng& rng) {
  if (!config.start_cells.empty()) return episode.reset(config.start_cells);
  env::start_episode(episode, config.start, rng);
}

}  // namespace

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
  if (config.episodes <= 0) throw std::invalid_argument("evaluation needs at least one episode");
  EvalSummary summary;
  summary.config = config;
  summary.num_cubes = target.size();
  summary.episodes = config.episodes;
  summary.results.resize(config.episodes);
  const env::Connectivity connectivity =
      config.radius < 0 ? env::Connectivity::global() : env::Connectivity::local(config.radius);
  const std::shared_ptr<const env::OptimalSolver> solver =
      config.optimal && target.size() <= env::kMaxSolverCubes ? env::cached_solver(target) : nullptr;

  std::vector<env::Environment> episodes;
  std::vector<env::Rng> rngs;
  std::vector<VisitedConfigurations> visited;  // unstuck mode only
  std::vector<std::uint8_t> revisiting(config.episodes, 0);  // the current configuration came before
  std::vector<int> running;
  episodes.reserve(config.episodes);
  for (int i = 0; i < config.episodes; ++i) {
    episodes.emplace_back(target, config.max_steps);
    rngs.emplace_back(env::derive_seed(config.seed, std::uint64_t(i)));
    start_episode(episodes[i], config, rngs[i]);
    if (solver) summary.results[i].optimal = solver->distance(episodes[i].ensemble().positions()).value_or(-1);
    if (config.record_paths) summary.results[i].path.push_back(episodes[i].ensemble().positions());
    if (config.mode == ActionMode::kUnstuck) {
      visited.emplace_back(episodes[i].max_steps() + 1);
      visited[i].insert(episodes[i].ensemble());
    }
    if (episodes[i].terminated()) summary.results[i].success = true;  // a fixed start already on the target
    else running.push_back(i);
  }
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(config.seed);
  torch::NoGradGuard no_grad;
  net.eval();
  const int N = target.size();

  while (!running.empty()) {
    // Test-time masks; an episode without a locally legal action is stuck and ends unsuccessfully.
    std::vector<int> acting;
    std::vector<const graph::Ensemble*> ensembles;
    std::vector<std::uint8_t> masks;
    for (int i : running) {
      const std::vector<std::uint8_t>& mask = episodes[i].legal_mask(connectivity);
      if (std::find(mask.begin(), mask.end(), 1) == mask.end()) {
        summary.results[i].stuck = true;
        continue;
      }
      acting.push_back(i);
      ensembles.push_back(&episodes[i].ensemble());
      masks.insert(masks.end(), mask.begin(), mask.end());
    }
    running.clear();
    if (acting.empty()) break;

    const gnn::GraphBatch batch = gnn::make_batch(ensembles, net.config().kernel);
    const gnn::PolicyOutput out = net.forward(batch);
    const torch::Tensor mask_tensor =
        torch::from_blob(masks.data(), {std::int64_t(acting.size()), 2 * N}, torch::kUInt8).to(torch::kBool);
    const gnn::MaskedCategorical dist(out.logits, mask_tensor, batch);
    const torch::Tensor greedy = dist.mode().contiguous();
    const torch::Tensor sampled = config.mode == ActionMode::kGreedy ? greedy : dist.sample(generator).contiguous();
    std::vector<std::uint8_t> optimal(2 * N);

    for (std::size_t k = 0; k < acting.size(); ++k) {
      const int i = acting[k];
      env::Environment& episode = episodes[i];
      EpisodeResult& result = summary.results[i];
      const bool sample = config.mode == ActionMode::kSample || (config.mode == ActionMode::kUnstuck && revisiting[i]);
      const int action = int((sample ? sampled : greedy).data_ptr<std::int64_t>()[k]);
      const std::vector<std::uint8_t>& global_mask = episode.legal_mask(env::Connectivity::global());
      if (!global_mask[action]) ++result.globally_illegal;
      if (solver) {
        solver->optimal_actions(episode.ensemble(), global_mask.data(), optimal.data());
        result.optimal_moves += optimal[action];
      }
      const env::StepResult step = episode.step(action);
      ++result.moves;
      if (config.record_paths) result.path.push_back(episode.ensemble().positions());
      if (step.terminated) result.success = true;
      if (step.terminated || step.truncated) continue;
      if (config.mode == ActionMode::kUnstuck) revisiting[i] = !visited[i].insert(episode.ensemble());
      running.push_back(i);
    }
  }

  int successes = 0, with_optimum = 0;
  double moves = 0, optimal_moves = 0, ratio = 0;
  long long executed = 0, executed_optimal = 0;
  for (const EpisodeResult& r : summary.results) {
    summary.globally_illegal_moves += r.globally_illegal;
    executed += r.moves;
    executed_optimal += r.optimal_moves;
    summary.stuck_episodes += r.stuck;
    if (!r.success) continue;
    ++successes;
    moves += double(r.moves) / N;
    if (r.optimal > 0) {  // (a start on the target has optimum 0 and no ratio)
      ++with_optimum;
      ratio += double(r.moves) / r.optimal;
      optimal_moves += double(r.optimal) / N;
    }
  }
  const double nan = std::nan("");
  summary.success_rate = double(successes) / config.episodes;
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
  if (const int m = s.config.start.single_perturbation()) j["perturbation"] = m;
  return j;
}

}  // namespace cubeswarm::ppo
