// Environment benchmarks on seeded random-growth ensembles of N = 9, 100, 1000, 10000 cubes.
// Every benchmark reports items (cubes) per second and "per_cube": the time per iteration divided by N.
//   BM_LegalMask/N         the full 2N-action mask with the global connectivity check
//   BM_StepAndMask/N       Environment::step of a random legal action (move, overlap update, reward)
//                          followed by the next global mask: what one VecEnv environment costs per step
//   BM_OverlapAfterMove/N  OverlapTracker::move for one legal move
// Targets of the same size: the chair for N = 9, otherwise a random-growth shape of N cubes drawn with
// another seed (compact like the ensembles; a line of 10 000 would need a 10 000-wide translation window).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "env/environment.hpp"
#include "env/initial.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"

namespace {

using namespace cubeswarm;

constexpr std::uint64_t kEnsembleSeed = 1, kTargetSeed = 2;

std::vector<graph::Cell> ensemble_cells(int n) {
  env::Rng rng(kEnsembleSeed);
  return env::random_growth_cells(n, rng);
}

env::Target target_of_size(int n) {
  if (n == 9) return env::builtin_target("chair");
  env::Rng rng(kTargetSeed);
  std::vector<graph::Cell> cells = env::normalised(env::random_growth_cells(n, rng));
  const int max_steps = env::default_max_steps(cells);
  return {"random", std::move(cells), max_steps, env::kDefaultTrainSteps};
}

void report_per_cube(benchmark::State& state, int n) {
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["per_cube"] =
      benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_LegalMask(benchmark::State& state) {
  const int n = int(state.range(0));
  const graph::Ensemble ensemble(ensemble_cells(n));
  env::LegalMoves legal;
  std::vector<std::uint8_t> mask(2 * std::size_t(n));
  for (auto _ : state) {
    legal.compute(ensemble, env::Connectivity::global(), mask.data());
    benchmark::DoNotOptimize(mask.data());
  }
  report_per_cube(state, n);
}

// The first legal action at or after a random position (cyclically): cheap, and every legal action
// stays possible.
int some_legal_action(const std::vector<std::uint8_t>& mask, env::Rng& rng) {
  const int size = int(mask.size());
  for (int a = int(env::uniform_below(rng, size)), k = 0; k < size; ++k, a = (a + 1) % size)
    if (mask[a]) return a;
  return -1;
}

void BM_StepAndMask(benchmark::State& state) {
  const int n = int(state.range(0));
  const std::vector<graph::Cell> start = ensemble_cells(n);
  env::Environment environment(target_of_size(n), 1 << 30);
  environment.reset(start);
  env::Rng rng(3);
  for (auto _ : state) {
    const int action = some_legal_action(environment.legal_mask(), rng);
    const env::StepResult r = environment.step(action);
    benchmark::DoNotOptimize(environment.legal_mask().data());
    if (r.terminated || r.truncated) {
      state.PauseTiming();
      environment.reset(start);
      state.ResumeTiming();
    }
  }
  report_per_cube(state, n);
}

// Set-up at N = 10 000 costs seconds (the first count is O(8·T·N)), so it is built once per N.
struct OverlapFixture {
  env::OverlapTracker tracker;
  std::vector<env::Move> walk;  // a random walk of legal moves, replayed forwards and backwards
  std::size_t position = 0;     // the tracker matches the ensemble after walk[0 .. position)
  bool backwards = true;
  explicit OverlapFixture(int n) : tracker(target_of_size(n).cells) {
    graph::Ensemble ensemble(ensemble_cells(n));
    tracker.reset(ensemble.positions());
    env::Rng rng(4);
    env::LegalMoves legal;
    for (int k = 0; k < 256; ++k) {
      const int action = some_legal_action(legal.compute(ensemble, env::Connectivity::global()), rng);
      walk.push_back(env::move_of_legal_action(ensemble, action));
      env::apply(ensemble, walk.back());
    }
    for (const env::Move& m : walk) tracker.move(m.from, m.to);
    position = walk.size();
  }
};

void BM_OverlapAfterMove(benchmark::State& state) {
  const int n = int(state.range(0));
  static std::map<int, std::unique_ptr<OverlapFixture>> fixtures;
  auto& fixture = fixtures[n];
  if (!fixture) fixture = std::make_unique<OverlapFixture>(n);
  // The fixture outlives this call (the benchmark runs it several times), so its walk position does too.
  const std::vector<env::Move>& walk = fixture->walk;
  std::size_t& k = fixture->position;
  bool& backwards = fixture->backwards;
  for (auto _ : state) {
    if (backwards) {
      const env::Move& m = walk[--k];
      fixture->tracker.move(m.to, m.from);
      if (k == 0) backwards = false;
    } else {
      const env::Move& m = walk[k++];
      fixture->tracker.move(m.from, m.to);
      if (k == walk.size()) backwards = true;
    }
    benchmark::DoNotOptimize(fixture->tracker.value());
  }
  report_per_cube(state, n);
}

}  // namespace

BENCHMARK(BM_LegalMask)->Arg(9)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_StepAndMask)->Arg(9)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_OverlapAfterMove)->Arg(9)->Arg(100)->Arg(1000)->Arg(10000);

BENCHMARK_MAIN();
