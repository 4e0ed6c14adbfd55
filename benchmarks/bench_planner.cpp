// The planner as a policy: what `train --imitation-source planner` imitates. From random-growth starts
// (the evaluation seeds, episode i from derive_seed(1000000, i)) the planner's next move
// (Planner::next_move_labels, direct plans as in training) is made and the planner asked again, until
// the target or 4× the first plan's length. Prints, per target, a markdown row: starts reached, mean
// moves of the first plan and of the replanning policy, mean moves / lower bound, ms per planner call.
//
//   build/bin/bench_planner [--starts 10] [TARGET ...]   (default: line:25 line:50; an idle machine)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "env/environment.hpp"
#include "env/lower_bound.hpp"
#include "env/planner.hpp"
#include "env/random.hpp"

namespace {

using namespace cubeswarm;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void run(const std::string& name, int starts) {
  const env::Target target = env::resolve_target(name);
  env::PlannerOptions direct;
  direct.detour = false;
  env::Planner first_plans(target), labels(target, direct);
  env::MoveLowerBound bound(target.cells);
  const int width = target.swarm->num_actions(target.size());
  std::vector<std::uint8_t> out(width);
  int reached = 0;
  long long calls = 0;
  double plan_moves = 0, policy_moves = 0, bound_ratio = 0, call_seconds = 0;
  for (int i = 0; i < starts; ++i) {
    env::Rng rng(env::derive_seed(1000000, std::uint64_t(i)));
    env::Environment environment(target, 1 << 30);
    environment.reset_random_growth(rng);
    const long long first = static_cast<long long>(first_plans.plan(environment.ensemble().positions()).moves.size());
    const int lower = bound(environment.ensemble().positions()).moves;
    long long moves = 0;
    while (!environment.terminated() && moves < 4 * first) {
      const std::vector<std::uint8_t> legal = environment.legal_mask();
      const auto t = Clock::now();
      labels.next_move_labels(environment.ensemble().positions(), legal.data(), out.data());
      call_seconds += seconds_since(t), ++calls;
      int action = -1;
      for (int a = 0; a < width && action < 0; ++a)
        if (out[a]) action = a;
      if (action < 0) break;  // no direct plan from here
      environment.step(action);
      ++moves;
    }
    plan_moves += double(first);
    if (environment.terminated()) {
      ++reached, policy_moves += double(moves);
      bound_ratio += double(moves) / std::max(1, lower);
    }
  }
  std::printf("| %s | %d of %d | %.1f | %.1f | %.2f | %.1f |\n", name.c_str(), reached, starts, plan_moves / starts,
              reached ? policy_moves / reached : 0.0, reached ? bound_ratio / reached : 0.0,
              calls ? 1000 * call_seconds / double(calls) : 0.0);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int starts = 10;
  std::vector<std::string> targets;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--starts") == 0 && i + 1 < argc)
      starts = std::atoi(argv[++i]);
    else if (argv[i][0] == '-') {
      std::fprintf(stderr, "usage: bench_planner [--starts N] [TARGET ...]\n");
      return 2;
    } else
      targets.push_back(argv[i]);
  }
  if (targets.empty()) targets = {"line:25", "line:50"};
  if (starts < 1) {
    std::fprintf(stderr, "bench_planner: --starts must be positive\n");
    return 2;
  }
  std::printf("| target | reached (replanning) | first plan, moves | replanning, moves | replanning / lower bound | ms per call |\n");
  std::printf("|---|---|---|---|---|---|\n");
  try {
    for (const std::string& t : targets) run(t, starts);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_planner: %s\n", e.what());
    return 1;
  }
}
