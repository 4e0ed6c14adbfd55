#include "ppo/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "env/environment.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "env/solver.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_ensemble.hpp"
#include "gnn/policy_net.hpp"

namespace cubeswarm::ppo {
namespace {

// Untied weights: a rotation-tied network gives symmetric cubes exactly equal logits, whose tie the two
// float paths may round apart.
gnn::PolicyNet untied(std::uint64_t seed) {
  gnn::PolicyNet net(gnn::ModelConfig{"cnn", 3, {1, 8, 8, 4}, "exact"});
  gnn::orthogonal_init(*net, seed);
  return net;
}

gnn::PolicyNet untrained(std::uint64_t seed) {
  gnn::PolicyNet net(gnn::ModelConfig{"rot", 3, {1, 8, 8, 4}, "exact"});
  gnn::orthogonal_init(*net, seed);
  return net;
}

// Greedy episodes of a large target from starts `perturbation` moves away, the first `planned` planned.
EvalConfig near_target_config(int episodes, int planned, int perturbation) {
  EvalConfig config;
  config.episodes = episodes;
  config.radius = 2;
  config.planner_episodes = planned;
  config.start = env::StartDistribution::perturbed(perturbation);
  config.max_steps = 300;
  return config;
}

// Greedy episodes from random growth on the 14-cube line, long enough for untrained networks to loop,
// their paths recorded and loops ending them.
EvalConfig looping_config(int episodes) {
  EvalConfig config;
  config.episodes = episodes;
  config.radius = 2;
  config.planner_episodes = 0;
  config.max_steps = 300;
  config.end_loops = true;
  config.record_paths = true;
  return config;
}

// Every recorded path is a chain of single legal moves (local check at the radius), ends on the
// target exactly for the successes, and is never shorter than the exact optimum.
TEST(Evaluate, PathsAreLegalMoveChainsAndMetricsFollowFromThem) {
  const env::Target target = env::builtin_target("line");
  gnn::PolicyNet net = untrained(1);
  for (ActionMode mode : {ActionMode::kGreedy, ActionMode::kSample, ActionMode::kUnstuck}) {
    EvalConfig config;
    config.episodes = 12;
    config.mode = mode;
    config.radius = 2;
    config.max_steps = 40;
    config.start = env::StartDistribution::perturbed(2);
    config.record_paths = true;
    const EvalSummary s = evaluate(*net, target, config);
    ASSERT_EQ(int(s.results.size()), 12);
    EXPECT_EQ(s.globally_illegal_moves, 0);  // the local check is never looser than the global one
    int successes = 0;
    double moves_per_cube = 0;
    long long moves = 0, optimal_moves = 0;
    const auto solver = env::cached_solver(target);
    for (const EpisodeResult& r : s.results) {
      ASSERT_EQ(int(r.path.size()), r.moves + 1);
      int optimal_here = 0;  // moves of this path one closer to the target, recounted from distances
      for (int k = 0; k < r.moves; ++k) optimal_here += *solver->distance(r.path[k + 1]) == *solver->distance(r.path[k]) - 1;
      EXPECT_EQ(r.optimal_moves, optimal_here);
      moves += r.moves;
      optimal_moves += optimal_here;
      for (int k = 0; k < r.moves; ++k) {
        env::Environment replay(target, config.max_steps);
        replay.reset(r.path[k]);
        const auto& mask = replay.legal_mask(env::Connectivity::local(2));
        bool reached = false;
        for (int a = 0; a < int(mask.size()) && !reached; ++a) {
          if (!mask[a]) continue;
          env::Environment probe(target, config.max_steps);
          probe.reset(r.path[k]);
          probe.step(a);
          reached = probe.ensemble().positions() == r.path[k + 1];
        }
        ASSERT_TRUE(reached) << "step " << k << " is not one locally legal move";
      }
      env::OverlapTracker overlap(target.cells);
      overlap.reset(r.path.back());
      EXPECT_EQ(r.success, overlap.value() == target.size());
      EXPECT_GT(r.optimal, 0);  // perturbed starts that land on the target are redrawn
      if (r.success) {
        ++successes;
        moves_per_cube += double(r.moves) / target.size();
        EXPECT_GE(r.moves, r.optimal);
      } else if (!r.stuck) {
        EXPECT_EQ(r.moves, config.max_steps);
      }
    }
    EXPECT_DOUBLE_EQ(s.success_rate, successes / 12.0);
    EXPECT_DOUBLE_EQ(s.optimal_move_share, double(optimal_moves) / double(moves));
    if (successes) {
      EXPECT_NEAR(s.moves_per_cube, moves_per_cube / successes, 1e-12);
    }
    else EXPECT_TRUE(std::isnan(s.moves_per_cube));
  }
}

TEST(Evaluate, SeededAndModeMatters) {
  const env::Target target = env::builtin_target("line");
  gnn::PolicyNet net = untrained(2);
  EvalConfig config;
  config.episodes = 20;
  config.max_steps = 60;
  config.mode = ActionMode::kSample;
  const EvalSummary a = evaluate(*net, target, config), b = evaluate(*net, target, config);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(a.results[i].moves, b.results[i].moves);
  config.mode = ActionMode::kGreedy;
  const EvalSummary greedy = evaluate(*net, target, config);
  int differ = 0;
  for (int i = 0; i < 20; ++i) differ += greedy.results[i].moves != a.results[i].moves;
  EXPECT_GT(differ, 0);
  const nlohmann::json j = to_json(greedy);
  EXPECT_EQ(j["episodes"], 20);
  EXPECT_EQ(j["mode"], "greedy");
  EXPECT_EQ(j["radius"], "global");
  EXPECT_THROW(parse_action_mode("best"), std::invalid_argument);
}

// Above 11 cubes: every start gets its lower bound, the first starts the planner's moves, and the ratios
// follow from them; greedy loops end early when asked, with the same successes.
TEST(Evaluate, LargeTargetsReportBoundsAndPlannerAndEndLoops) {
  const env::Target target = env::resolve_target("line:14");
  gnn::PolicyNet net = untrained(2);
  EvalConfig config = near_target_config(6, 2, 3);
  const EvalSummary full = evaluate(*net, target, config);
  config.end_loops = true;
  const EvalSummary cut = evaluate(*net, target, config);
  EXPECT_EQ(full.planner_starts, 2);
  EXPECT_EQ(full.planner_failures, 0);
  EXPECT_EQ(full.frozen_starts, 0);
  EXPECT_TRUE(std::isnan(full.optimal_ratio));
  double bound_ratio = 0;
  int successes = 0, single_cube_loops = 0;
  for (int i = 0; i < config.episodes; ++i) {
    const EpisodeResult &r = full.results[i], &c = cut.results[i];
    EXPECT_GE(r.lower_bound, 1);
    EXPECT_LE(r.lower_bound, 3) << "three moves from the target";
    EXPECT_EQ(r.planner >= 0, i < 2);
    if (i < 2) {
      EXPECT_GE(r.planner, r.lower_bound);
    }
    EXPECT_EQ(c.success, r.success) << "a greedy loop never ends in success";
    if (c.looped) {
      EXPECT_LT(c.moves, r.moves);
      // Every cube of a loop comes back to its cell: at least two moves each.
      EXPECT_GE(c.loop_cubes, 1);
      EXPECT_LE(2 * c.loop_cubes, c.loop_length);
      single_cube_loops += c.loop_cubes == 1;
    }
    if (r.success) ++successes, bound_ratio += double(r.moves) / r.lower_bound;
  }
  EXPECT_GT(cut.looped_episodes, 0) << "an untrained greedy policy loops";
  EXPECT_EQ(full.looped_episodes, 0);
  if (successes) {
    EXPECT_DOUBLE_EQ(full.lower_bound_ratio, bound_ratio / successes);
  }
  const nlohmann::json j = to_json(cut);
  EXPECT_EQ(j["planner_starts"], 2);
  EXPECT_EQ(j["looped_episodes"], cut.looped_episodes);
  EXPECT_EQ(j["single_cube_loops"], single_cube_loops);
  double bound_per_cube = 0;
  for (const EpisodeResult& r : full.results) bound_per_cube += double(r.lower_bound) / target.size();
  EXPECT_DOUBLE_EQ(j["lower_bound_per_cube"].get<double>(), bound_per_cube / config.episodes);
}

// The incremental path (one episode at a time, LocalInference) takes the batched path's decisions:
// the same moves, outcomes and paths from the same starts, for random-growth starts too (no near-ties).
// Runs `config` on the batched and on the incremental path, expects the same episodes move for move,
// and returns the batched path's summary.
EvalSummary expect_both_paths_agree(const gnn::PolicyEnsemble& policy, const env::Target& target, EvalConfig config) {
  config.incremental = false;
  const EvalSummary batched = evaluate(policy, target, config);
  config.incremental = true;
  const EvalSummary incremental = evaluate(policy, target, config);
  for (int i = 0; i < config.episodes; ++i) {
    const EpisodeResult &b = batched.results[i], &c = incremental.results[i];
    EXPECT_EQ(c.path, b.path) << "episode " << i;
    EXPECT_EQ(c.success, b.success);
    EXPECT_EQ(c.looped, b.looped);
    EXPECT_EQ(c.stuck, b.stuck);
  }
  return batched;
}

long long total_moves(const EvalSummary& summary) {
  long long moves = 0;
  for (const EpisodeResult& r : summary.results) moves += r.moves;
  return moves;
}

TEST(Evaluate, IncrementalGreedyEqualsTheBatchedForward) {
  const env::Target target = env::resolve_target("line:14");
  gnn::PolicyNet net = untied(3);
  EvalConfig config = looping_config(8);
  config.max_steps = 200;
  for (const env::StartDistribution& start : {env::StartDistribution::perturbed(4), env::StartDistribution::random_growth()}) {
    config.start = start;
    EXPECT_GT(total_moves(expect_both_paths_agree(gnn::PolicyEnsemble({net.get()}), target, config)), 2 * config.episodes) << "the episodes moved";
  }
  config.incremental = true;
  config.mode = ActionMode::kSample;
  EXPECT_THROW(evaluate(*net, target, config), std::invalid_argument);
}

// An ensemble acts on its members' mean logits on both paths: a network with itself takes the network's
// own moves (the mean of equal floats is exact), and two networks take moves of their own (seeds whose
// episodes meet no near-tie the two paths round apart, as above).
TEST(Evaluate, EnsemblesActOnTheMeanOfTheirMembersOnBothPaths) {
  const env::Target target = env::resolve_target("line:14");
  gnn::PolicyNet net = untied(3), other = untied(5);
  EvalConfig config = looping_config(8);
  config.max_steps = 200;
  config.start = env::StartDistribution::random_growth();
  const EvalSummary alone = expect_both_paths_agree(gnn::PolicyEnsemble({net.get()}), target, config);
  const EvalSummary twice = expect_both_paths_agree(gnn::PolicyEnsemble({net.get(), net.get()}), target, config);
  const EvalSummary pair = expect_both_paths_agree(gnn::PolicyEnsemble({net.get(), other.get()}), target, config);
  int differ = 0;
  for (int i = 0; i < config.episodes; ++i) {
    EXPECT_EQ(twice.results[i].path, alone.results[i].path) << "episode " << i;
    differ += pair.results[i].path != alone.results[i].path;
  }
  EXPECT_GT(differ, 0) << "another member changes the moves";
}

// The arg-max's tie rule: the first of the legal maxima, or each of them (those within kTieTolerance of
// the best included) about equally often, and never a masked or a lower score.
TEST(Evaluate, GreedyActionBreaksTiesFirstOrUniformly) {
  const float scores[] = {-1.0f, -0.5f, 2.0f, -0.5f, -0.5f - 0.5f * kTieTolerance, -0.6f};
  const std::uint8_t mask[] = {1, 1, 0, 1, 1, 1};
  env::Rng rng(7);
  EXPECT_EQ(greedy_action(scores, mask, 6, TieBreak::kFirst, rng), 1);
  int count[6] = {};
  for (int draw = 0; draw < 3000; ++draw) ++count[greedy_action(scores, mask, 6, TieBreak::kRandom, rng)];
  EXPECT_EQ(count[0] + count[2] + count[5], 0);
  for (int a : {1, 3, 4}) EXPECT_NEAR(count[a], 1000, 120) << "action " << a;
  const std::uint8_t one[] = {0, 0, 0, 0, 0, 1};
  EXPECT_EQ(greedy_action(scores, one, 6, TieBreak::kRandom, rng), 5);
  EXPECT_EQ(parse_tie_break("random"), TieBreak::kRandom);
  EXPECT_THROW(parse_tie_break("last"), std::invalid_argument);
}

// The stale rule: of the tied legal maxima, the action of the cube whose last move is the oldest (never
// moved first), the first of equals; a lower or masked score never, whatever its cube's age.
TEST(Evaluate, GreedyActionStaleTiesTakeTheLeastRecentlyMovedCube) {
  // Two actions per cube, four cubes: legal ties at actions 0, 2, 5 (within kTieTolerance) and 7.
  const float scores[] = {-0.5f, -1.0f, -0.5f, -2.0f, 2.0f, -0.5f - 0.5f * kTieTolerance, -0.4f - 1.0f, -0.5f};
  const std::uint8_t mask[] = {1, 1, 1, 1, 0, 1, 1, 1};
  env::Rng rng(3);
  const int ages[][4] = {{5, 2, -1, 7}, {5, 2, 9, 7}, {3, 3, 3, 3}, {5, 8, 9, 1}};
  const int expected[] = {5, 2, 0, 7};
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(greedy_action(scores, mask, 8, TieBreak::kStale, rng, ages[k], 2), expected[k]) << "ages " << k;
  const int old_masked_cube[] = {5, 2, -1, 7};  // cube 2's legal action 5 ties; its masked action 4 is not taken
  EXPECT_NE(greedy_action(scores, mask, 8, TieBreak::kStale, rng, old_masked_cube, 2), 4);
  EXPECT_THROW(greedy_action(scores, mask, 8, TieBreak::kStale, rng), std::invalid_argument);
  EXPECT_EQ(parse_tie_break("stale"), TieBreak::kStale);
  EXPECT_EQ(to_string(TieBreak::kStale), "stale");
}

// Twelve greedy episodes near line:14 of a rotation-tied network, which gives the two ends of a line the
// same logits, with their paths: the config and the first maximum's results.
struct TiedLine {
  env::Target target = env::resolve_target("line:14");
  gnn::PolicyNet net = untrained(5);
  EvalConfig config = near_target_config(12, 0, 4);
  EvalSummary first;
  TiedLine() {
    config.record_paths = true;
    first = evaluate(*net, target, config);
  }
  EvalSummary run(TieBreak ties, int episodes = 12, bool incremental = false) {
    EvalConfig c = config;
    c.ties = ties, c.episodes = episodes, c.incremental = incremental;
    return evaluate(*net, target, c);
  }
};

// With the stale rule the batched and the incremental paths take the same moves (both keep each cube's
// last move), and on the twin line ends they differ from the first maximum.
TEST(Evaluate, StaleTiesAreTheSameInBothPaths) {
  TiedLine tied;
  const EvalSummary batched = tied.run(TieBreak::kStale), incremental = tied.run(TieBreak::kStale, 12, true);
  int differ = 0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(incremental.results[i].path, batched.results[i].path) << "episode " << i;
    differ += batched.results[i].path != tied.first.results[i].path;
  }
  EXPECT_GT(differ, 0);
  EXPECT_EQ(to_json(batched)["ties"], "stale");
}

// Under the stale rule a loop ends an episode only where the configuration and the cubes' order of last
// moves both repeat (from there on the rule takes the same moves again): checked on the recorded paths.
TEST(Evaluate, StaleLoopsRepeatTheOrderOfLastMoves) {
  const env::Target target = env::resolve_target("line:14");
  gnn::PolicyNet net = untrained(2);
  EvalConfig config = near_target_config(12, 0, 3);
  config.end_loops = true;
  config.record_paths = true;
  config.ties = TieBreak::kStale;
  const EvalSummary s = evaluate(*net, target, config);
  ASSERT_GT(s.looped_episodes, 0);
  for (const EpisodeResult& r : s.results) {
    if (!r.looped) continue;
    ASSERT_EQ(int(r.path.size()), r.moves + 1);
    std::vector<int> movers;
    for (std::size_t k = 1; k < r.path.size(); ++k)
      for (int c = 0; c < target.size(); ++c)
        if (r.path[k][c] != r.path[k - 1][c]) movers.push_back(c);
    ASSERT_EQ(int(movers.size()), r.moves);
    auto order_after = [&](int moves) {  // the cubes by their last move, never-moved ones by index first
      std::vector<int> order(target.size());
      std::iota(order.begin(), order.end(), 0);
      for (int k = 0; k < moves; ++k) {
        order.erase(std::find(order.begin(), order.end(), movers[k]));
        order.push_back(movers[k]);
      }
      return order;
    };
    EXPECT_EQ(r.path[r.moves], r.path[r.moves - r.loop_length]);
    EXPECT_EQ(order_after(r.moves), order_after(r.moves - r.loop_length));
  }
}

// A network with memory: the incremental path follows the moved flags as the batched forward does, and
// a loop ends an episode only where the configuration repeats with the same cubes moved (recorded paths).
TEST(Evaluate, MemoryModelsTakeTheSameMovesInBothPathsAndLoopWithTheSameCubesMoved) {
  const env::Target target = env::resolve_target("line:14");
  gnn::ModelConfig model{"cnn", 3, {2, 8, 8, 4}, "exact"};
  model.memory = "moved";
  gnn::PolicyNet net(model);
  gnn::orthogonal_init(*net, 3);
  const EvalConfig config = looping_config(40);
  const EvalSummary batched = expect_both_paths_agree(gnn::PolicyEnsemble({net.get()}), target, config);
  EXPECT_GT(total_moves(batched), 2 * config.episodes) << "the episodes moved";
  ASSERT_GT(batched.looped_episodes, 0);
  int configuration_only = 0;  // returns to a configuration with other cubes moved: not loops
  for (const EpisodeResult& r : batched.results) {
    std::set<std::vector<graph::Cell>> seen;
    for (std::size_t k = 0; k + (r.looped ? 1 : 0) < r.path.size(); ++k) configuration_only += !seen.insert(r.path[k]).second;
    if (!r.looped) continue;
    // The state after k moves: the configuration and which cubes had moved by then.
    auto state = [&](int k) {
      std::vector<bool> moved(std::size_t(target.size()), false);
      for (int j = 1; j <= k; ++j)
        for (int c = 0; c < target.size(); ++c) moved[c] = moved[c] || r.path[j][c] != r.path[j - 1][c];
      return std::pair(r.path[k], moved);
    };
    EXPECT_EQ(state(r.moves), state(r.moves - r.loop_length));
    for (int k = 0; k < r.moves; ++k)
      if (k != r.moves - r.loop_length) {
        ASSERT_NE(state(k), state(r.moves)) << "a loop ends at its first return";
      }
  }
  EXPECT_GT(configuration_only, 0) << "some episodes returned to a configuration with another cube moved, and went on";
}

// Random ties take other moves than the first maximum on the twin line ends in some episodes, seeded per
// episode (the same in both paths of evaluation).
TEST(Evaluate, RandomTiesAreSeededPerEpisode) {
  TiedLine tied;
  const EvalSummary a = tied.run(TieBreak::kRandom), b = tied.run(TieBreak::kRandom);
  const EvalSummary fewer = tied.run(TieBreak::kRandom, 5);  // another batch composition
  int differ = 0;
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(a.results[i].path, b.results[i].path);
    if (i < 5) {
      EXPECT_EQ(fewer.results[i].path, a.results[i].path) << "episode " << i;
    }
    differ += a.results[i].path != tied.first.results[i].path;
  }
  EXPECT_GT(differ, 0);
  EXPECT_EQ(to_json(a)["ties"], "random");
  EXPECT_FALSE(to_json(tied.first).contains("ties"));
}

// The planner's and the policy's moves per cube are taken over the same starts, those of planner_ratio:
// the successes it planned, not the planned starts the policy failed (seeded: 7 of 8 succeed).
TEST(Evaluate, PlannerAndPolicyMovesCompareOnTheSameStarts) {
  const env::Target target = env::resolve_target("line:14");
  gnn::PolicyNet net = untrained(4);
  const EvalSummary s = evaluate(*net, target, near_target_config(8, 8, 6));
  double planner_per_cube = 0, policy_per_cube = 0, ratio = 0;
  int planned_successes = 0, planned_failures = 0;
  for (const EpisodeResult& r : s.results) {
    ASSERT_GT(r.planner, 0);
    if (!r.success) {
      ++planned_failures;
      continue;
    }
    ++planned_successes;
    planner_per_cube += double(r.planner) / target.size();
    policy_per_cube += double(r.moves) / target.size();
    ratio += double(r.moves) / r.planner;
  }
  ASSERT_GT(planned_successes, 0);
  ASSERT_GT(planned_failures, 0) << "a failed planned start is what the two would disagree on";
  EXPECT_DOUBLE_EQ(s.planner_moves_per_cube, planner_per_cube / planned_successes);
  EXPECT_DOUBLE_EQ(s.moves_per_cube_planner_starts, policy_per_cube / planned_successes);
  EXPECT_DOUBLE_EQ(s.planner_ratio, ratio / planned_successes);
  const nlohmann::json j = to_json(s);
  EXPECT_DOUBLE_EQ(j["moves_per_cube_planner_starts"].get<double>(), s.moves_per_cube_planner_starts);
}

// The no-revisit rules change only the episodes that return to a configuration without them (elsewhere
// they take nothing away), in both paths alike. Under the walk rule no cube re-enters a cell of its current run of moves,
// so no loop is one cube's; under the configuration rule no configuration repeats, so none loops, with
// the first maximum, with stale ties and with memory (whose look ahead must then predict the salt).
TEST(Evaluate, NoRevisitRulesChangeOnlyTheEpisodesThatLoop) {
  const env::Target target = env::resolve_target("line:14");
  gnn::ModelConfig stateless{"cnn", 3, {1, 8, 8, 4}, "exact"}, with_memory = stateless;
  with_memory.channels[0] = 2;
  with_memory.memory = "moved";
  for (const gnn::ModelConfig& model : {stateless, with_memory})
    for (TieBreak ties : {TieBreak::kFirst, TieBreak::kStale}) {
      SCOPED_TRACE(model.memory + " " + to_string(ties));
      gnn::PolicyNet net(model);
      gnn::orthogonal_init(*net, 3);
      EvalConfig config = looping_config(30);
      config.ties = ties;
      const EvalSummary off = evaluate(*net, target, config);
      ASSERT_GT(off.looped_episodes, 0);
      config.no_revisit = NoRevisit::kWalk;
      const EvalSummary walk = evaluate(*net, target, config);
      config.no_revisit = NoRevisit::kConfiguration;
      const EvalSummary configuration = evaluate(*net, target, config);
      // The incremental path applies the rules alike. Shorter: this untrained network's logits have
      // near-ties (gaps of 1e-5) that the two float paths may round apart in long episodes.
      EvalConfig shorter = config;
      shorter.max_steps = 80;
      shorter.no_revisit = NoRevisit::kOff;
      EXPECT_GT(evaluate(*net, target, shorter).looped_episodes, 0) << "the rules come into play";
      for (NoRevisit rule : {NoRevisit::kWalk, NoRevisit::kConfiguration}) {
        shorter.no_revisit = rule;
        expect_both_paths_agree(gnn::PolicyEnsemble({net.get()}), target, shorter);
      }
      EXPECT_EQ(configuration.looped_episodes, 0);
      EXPECT_EQ(to_json(configuration)["no_revisit"], "configuration");
      int unchanged = 0;  // episodes whose path had no configuration twice without a rule
      for (int i = 0; i < config.episodes; ++i) {
        const EpisodeResult &o = off.results[i], &w = walk.results[i], &c = configuration.results[i];
        const bool revisits = std::set<std::vector<graph::Cell>>(o.path.begin(), o.path.end()).size() < o.path.size();
        unchanged += !revisits;
        if (!revisits) {
          EXPECT_EQ(w.path, o.path) << "episode " << i;
          EXPECT_EQ(c.path, o.path) << "episode " << i;
        }
        EXPECT_FALSE(w.looped && w.loop_cubes == 1) << "episode " << i;
        // The walk rule from the path alone: the mover of consecutive moves never returns to a cell of them.
        std::vector<graph::Cell> run;
        int walker = -1;
        for (std::size_t k = 1; k < w.path.size(); ++k)
          for (int cube = 0; cube < target.size(); ++cube) {
            if (w.path[k][cube] == w.path[k - 1][cube]) continue;
            if (cube != walker) walker = cube, run.assign(1, w.path[k - 1][cube]);
            EXPECT_EQ(std::find(run.begin(), run.end(), w.path[k][cube]), run.end()) << "episode " << i << " move " << k;
            run.push_back(w.path[k][cube]);
          }
        if (ties == TieBreak::kFirst && model.memory == "none") {  // no state beside the configuration
          const std::set<std::vector<graph::Cell>> distinct(c.path.begin(), c.path.end());
          EXPECT_EQ(distinct.size(), c.path.size()) << "episode " << i;
        }
      }
      EXPECT_GT(unchanged, 0);
    }
  EvalConfig sampled;
  sampled.mode = ActionMode::kSample;
  sampled.no_revisit = NoRevisit::kWalk;
  gnn::PolicyNet net = untrained(1);
  EXPECT_THROW(evaluate(*net, target, sampled), std::invalid_argument);
  EXPECT_EQ(parse_no_revisit("walk"), NoRevisit::kWalk);
  EXPECT_THROW(parse_no_revisit("cells"), std::invalid_argument);
}

// A ring of eight cubes with one more on its side: the local check (radius 1) cannot see round the ring,
// so only the extra cube may move; the episode loops with it, and the loop counts as the local check's
// lock, since the global check lets ring cubes move. With the global check nothing is locked.
TEST(Evaluate, LocksOfTheLocalCheckAreCounted) {
  const env::Target target = env::resolve_target("line:9");
  gnn::PolicyNet net = untied(3);
  EvalConfig config = looping_config(1);
  config.radius = 1;
  config.start_cells = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}, {3, 1}};
  const EvalSummary local = evaluate(*net, target, config);
  ASSERT_TRUE(local.results[0].looped);
  EXPECT_EQ(local.results[0].loop_cubes, 1);
  EXPECT_TRUE(local.results[0].locked);
  EXPECT_EQ(local.locked_episodes, 1);
  EXPECT_EQ(to_json(local)["locked_episodes"], 1);
  config.radius = -1;
  const EvalSummary global = evaluate(*net, target, config);
  EXPECT_FALSE(global.results[0].locked);
  EXPECT_EQ(global.locked_episodes, 0);
}

}  // namespace
}  // namespace cubeswarm::ppo
