// Cost against the number of cubes N (issue 11): the greedy step of a policy (graph batch, forward,
// local mask, arg-max, the move with its global check and overlap update), the same step with the
// forward replaced by LocalInference (recomputing only what the move changed), a rollout step of 16
// environments, and a minibatch update (forward + backward of 64 samples), for the study's networks.
// Prints a markdown table (docs/SCALING.md). One torch thread unless --threads T.
//
//   build/bin/bench_scale [--threads 1] [--max-cubes 10000]   (run on an otherwise idle machine)
#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "env/environment.hpp"
#include "env/initial.hpp"
#include "gnn/graph_batch.hpp"
#include "gnn/local_inference.hpp"
#include "gnn/masked_categorical.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "graph/allocator.hpp"

namespace {

using namespace cubeswarm;
using Clock = std::chrono::steady_clock;
// The update minibatch (64 ensembles forward and backward) is timed up to this N (it takes half a
// minute at N = 10⁴ and grows linearly, as the rows below it show).
constexpr int kMaxUpdateCubes = 1024;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct StepCost {
  double batch = 0, forward = 0, mask = 0, choose = 0, move = 0;
  double total() const { return batch + forward + mask + choose + move; }
};

// Mean cost of one greedy step over `steps` steps of an episode from a random-growth start.
StepCost greedy_step(gnn::PolicyNetImpl& net, const env::Target& target, int steps) {
  env::Rng rng(3);
  env::Environment episode(target, 1 << 30);
  episode.reset_random_growth(rng);
  const env::Connectivity local = env::Connectivity::local(net.receptive_radius());
  StepCost cost;
  torch::NoGradGuard no_grad;
  for (int k = 0; k < steps + 2; ++k) {
    const bool timed = k >= 2;  // two warm-up steps
    auto t = Clock::now();
    const gnn::GraphBatch batch = gnn::make_batch({&episode.ensemble()}, net.config().kernel);
    if (timed) cost.batch += seconds_since(t);
    t = Clock::now();
    const gnn::PolicyOutput out = net.forward(batch);
    if (timed) cost.forward += seconds_since(t);
    t = Clock::now();
    std::vector<std::uint8_t> mask = episode.legal_mask(local);
    if (timed) cost.mask += seconds_since(t);
    t = Clock::now();
    const at::Tensor mask_tensor = torch::from_blob(mask.data(), {std::int64_t(mask.size())}, torch::kUInt8);
    const int action = int(gnn::MaskedCategorical(out.logits, mask_tensor, batch).mode().item<std::int64_t>());
    if (timed) cost.choose += seconds_since(t);
    t = Clock::now();
    episode.step(action);  // the global check (cut vertices) and the overlap update
    if (timed) cost.move += seconds_since(t);
  }
  for (double* c : {&cost.batch, &cost.forward, &cost.mask, &cost.choose, &cost.move}) *c /= steps;
  return cost;
}

// The same greedy step with LocalInference: only what the move changed is recomputed.
StepCost incremental_greedy_step(gnn::PolicyNetImpl& net, const env::Target& target, int steps) {
  env::Rng rng(3);
  env::Environment episode(target, 1 << 30);
  episode.reset_random_growth(rng);
  const env::Connectivity local = env::Connectivity::local(net.receptive_radius());
  gnn::LocalInference inference(net);
  inference.reset(episode.ensemble());
  StepCost cost;
  for (int k = 0; k < steps + 2; ++k) {
    const bool timed = k >= 2;
    auto t = Clock::now();
    const std::vector<std::uint8_t>& mask = episode.legal_mask(local);
    if (timed) cost.mask += seconds_since(t);
    t = Clock::now();
    int action = -1;
    const std::vector<float>& logits = inference.logits();
    for (std::size_t a = 0; a < mask.size(); ++a)
      if (mask[a] && (action < 0 || logits[a] > logits[action])) action = int(a);
    if (timed) cost.choose += seconds_since(t);
    t = Clock::now();
    const int cube = env::cube_of(action);
    const graph::Cell from = episode.ensemble().position(cube);
    episode.step(action);
    if (timed) cost.move += seconds_since(t);
    t = Clock::now();
    inference.moved(episode.ensemble(), from, cube);
    if (timed) cost.forward += seconds_since(t);
  }
  for (double* c : {&cost.forward, &cost.mask, &cost.choose, &cost.move}) *c /= steps;
  return cost;
}

// Mean cost of one rollout step of 16 environments (batch of 16 graphs) and of one update minibatch.
std::pair<double, double> rollout_and_update(gnn::PolicyNetImpl& net, const env::Target& target, int reps) {
  env::Rng rng(4);
  std::vector<graph::Ensemble> ensembles;
  for (int e = 0; e < 16; ++e) ensembles.emplace_back(env::random_growth_cells(target.size(), rng));
  std::vector<const graph::Ensemble*> views;
  for (const auto& e : ensembles) views.push_back(&e);
  double rollout = 0, update = 0;
  {
    torch::NoGradGuard no_grad;
    for (int k = 0; k < reps + 1; ++k) {
      const auto t = Clock::now();
      net.forward(gnn::make_batch(views, net.config().kernel));
      if (k) rollout += seconds_since(t);
    }
  }
  std::vector<const graph::Ensemble*> minibatch;
  for (int s = 0; s < 64; ++s) minibatch.push_back(views[s % 16]);
  for (int k = 0; k < (target.size() <= kMaxUpdateCubes ? reps + 1 : 0); ++k) {  // NaN beyond
    const auto t = Clock::now();
    const gnn::PolicyOutput out = net.forward(gnn::make_batch(minibatch, net.config().kernel));
    (out.logits.logsumexp(1).sum() + out.value.sum()).backward();
    net.zero_grad();
    if (k) update += seconds_since(t);
  }
  return {rollout / reps, target.size() <= kMaxUpdateCubes ? update / reps : std::nan("")};
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory_for_reuse();
  int threads = 1, max_cubes = 10000;
  for (int i = 1; i < argc; i += 2) {
    if (i + 1 < argc && !std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (i + 1 < argc && !std::strcmp(argv[i], "--max-cubes")) max_cubes = std::atoi(argv[i + 1]);
    else {
      const bool help = !std::strcmp(argv[i], "--help");
      std::fprintf(help ? stdout : stderr, "usage: bench_scale [--threads T] [--max-cubes N]\n");
      if (!help) std::fprintf(stderr, "bench_scale: %s is unknown or has no value\n", argv[i]);
      return help ? 0 : 2;
    }
  }
  at::set_num_threads(threads);
  std::printf("torch threads: %d\n\n", threads);
  std::printf("| network | N | greedy step ms | graph batch | forward | local mask | arg-max | move (global check, overlap) | "
              "incremental greedy step ms | of which forward | rollout step, 16 envs, ms | update minibatch, 64 samples, ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  // The study's networks, the three-layer cnn whose radius 3 generalises furthest (docs/SCALING.md),
  // that network reading runs (whose incremental step recomputes the neighbourhoods of whole lines), and
  // the eight-layer cnn whose radius 8 gives its local check the reach of the wider-check study.
  gnn::ModelConfig with_runs{"cnn", 3, {3, 64, 64, 512, 32}, "exact"};
  with_runs.runs = true;
  for (const gnn::ModelConfig& model : {gnn::ModelConfig{"cnn", 3, {1, 64, 512, 32}, "exact"},
                                        gnn::ModelConfig{"cnn", 3, {1, 64, 64, 512, 32}, "exact"}, with_runs,
                                        gnn::ModelConfig{"cnn", 3, {1, 64, 64, 64, 64, 64, 64, 64, 512, 32}, "exact"},
                                        gnn::ModelConfig{"mr", 5, {1, 64, 512, 32}, "exact"}}) {
    const int layers = int(model.channels.size()) - 2;  // k×k layers; the last is 1×1
    const std::string name = model.family + " " + std::to_string(model.kernel) + "×" + std::to_string(model.kernel) +
                             (layers == 2 ? "" : ", " + std::to_string(layers) + " layers") + (model.runs ? ", runs" : "");
    gnn::PolicyNet net(model);
    gnn::orthogonal_init(*net, 1);
    for (int side : {3, 10, 32, 100}) {
      const env::Target target = env::rect_target(side, side);
      if (target.size() > max_cubes) break;
      const int reps = target.size() >= 10000 ? 5 : 20;
      const StepCost g = greedy_step(*net, target, reps);
      const StepCost i = incremental_greedy_step(*net, target, 4 * reps);
      const auto [rollout, update] = rollout_and_update(*net, target, std::max(2, reps / 4));
      std::printf("| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f | %.1f |\n",
                  name.c_str(), target.size(), 1e3 * g.total(), 1e3 * g.batch,
                  1e3 * g.forward, 1e3 * g.mask, 1e3 * g.choose, 1e3 * g.move, 1e3 * i.total(), 1e3 * i.forward,
                  1e3 * rollout, 1e3 * update);
      std::fflush(stdout);
    }
  }
}
