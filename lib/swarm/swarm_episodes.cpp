#include "swarm/swarm_episodes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>

#include "env/environment.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "env/start_distribution.hpp"
#include "env/visited_configurations.hpp"

namespace cubeswarm::swarm {
namespace {

// Best vote minus the next best legal logit over the whole swarm (how near the arg-max was to a tie).
float margin_of(const std::vector<CubeController>& cubes) {
  float best = -std::numeric_limits<float>::infinity(), second = best;
  for (const CubeController& cube : cubes)
    for (int d = 0; d < 2; ++d)
      if (cube.legal()[d]) {
        const float v = cube.logits()[d];
        if (v > best) second = best, best = v;
        else if (v > second) second = v;
      }
  return std::isfinite(second) ? best - second : std::numeric_limits<float>::infinity();
}

// The round's moves, all at once: collisions between their footprints, then in cube order each checked
// globally at its turn (a move that is illegal there is not made and counted). With `recency` (stale
// ties), made moves are recorded there as decision `step`'s.
void make_moves(graph::Ensemble& ensemble, env::OverlapTracker& overlap, const std::vector<int>& actions, SwarmEpisode& episode,
                SyncSwarm& swarm, env::MoveRecency* recency, int step) {
  std::vector<env::Move> moves;
  std::vector<std::vector<graph::Cell>> prints;
  for (int action : actions) {
    const std::optional<env::Move> m = env::legal_move(ensemble, action, env::Connectivity::global());
    if (!m) {
      ++episode.globally_illegal;
      continue;
    }
    prints.push_back(move_footprint(ensemble, *m));
    moves.push_back(*m);
  }
  for (std::size_t a = 0; a < prints.size(); ++a)
    for (std::size_t b = a + 1; b < prints.size(); ++b)
      episode.collisions += footprints_meet(prints[a], prints[b]);
  for (const env::Move& planned : moves) {
    const std::optional<env::Move> now = env::legal_move(ensemble, env::action_of(planned.cube, planned.direction), env::Connectivity::global());
    if (!now || now->to != planned.to) {
      ++episode.globally_illegal;
      continue;
    }
    env::apply(ensemble, *now);
    overlap.move(now->from, now->to);
    swarm.moved(now->cube, now->to - now->from);
    if (recency) recency->moved(now->cube, step);
    ++episode.moves;
  }
}

}  // namespace

std::vector<graph::Cell> eval_start(const env::Target& target, std::uint64_t seed, int episode) {
  env::Environment start(target);
  env::Rng rng(env::derive_seed(seed, std::uint64_t(episode)));
  env::start_episode(start, env::StartDistribution::random_growth(), rng, false);
  return start.ensemble().positions();
}

bool frozen(const graph::Ensemble& ensemble) {
  const std::vector<std::uint8_t> global = env::LegalMoves().compute(ensemble, env::Connectivity::global());
  return std::find(global.begin(), global.end(), 1) == global.end();
}

std::vector<graph::Cell> move_footprint(const graph::Ensemble& ensemble, const env::Move& move) {
  std::vector<graph::Cell> cells{move.from, move.to};
  if (const env::Manoeuvre* m = env::first_fitting_manoeuvre(env::surrounding_word(ensemble, move.cube), move.direction))
    for (int bit = 0; bit < 24; ++bit)
      if (m->empty >> bit & 1u) cells.push_back(move.from + env::surrounding_offset(bit));
  return cells;
}

bool footprints_meet(const std::vector<graph::Cell>& a, const std::vector<graph::Cell>& b) {
  return std::any_of(a.begin(), a.end(), [&](graph::Cell c) { return std::find(b.begin(), b.end(), c) != b.end(); });
}

SwarmSummary run_swarm(const ControllerWeights& weights, const env::Target& target, const SwarmRunConfig& config) {
  if (config.episodes <= 0) throw std::invalid_argument("swarm: at least one episode");
  SwarmSummary summary;
  summary.config = config;
  summary.num_cubes = target.size();
  SyncSwarm swarm(weights, config.swarm);
  summary.config.swarm = swarm.config();  // the radius resolved
  summary.vote_distance = swarm.vote_distance();
  const int n = target.size();
  const int max_steps = config.max_steps > 0 ? config.max_steps : target.max_steps;
  for (int i = 0; i < config.episodes; ++i) {
    SwarmEpisode episode;
    graph::Ensemble ensemble(eval_start(target, config.seed, i));
    env::OverlapTracker overlap(target.cells);
    overlap.reset(ensemble.positions());
    if (config.record_paths) episode.path.push_back(ensemble.positions());
    episode.frozen = frozen(ensemble);
    episode.success = overlap.value() == n;
    swarm.forget_moves();
    // With stale ties a loop is a return to a configuration with the same order of last moves.
    std::optional<env::MoveRecency> recency;
    if (config.swarm.stale_ties) recency.emplace(n);
    // With no revisit the walk is part of what must repeat.
    auto state = [&] {
      std::uint64_t salt = recency ? recency->order_hash() : 0;
      if (config.swarm.no_revisit)
        for (const CubeController& cube : swarm.cubes()) salt ^= cube.walk_hash();
      return std::make_pair(salt, ensemble.positions());
    };
    std::set<std::pair<std::uint64_t, std::vector<graph::Cell>>> seen{state()};
    for (int step = 0; !episode.success && !episode.frozen && step < max_steps; ++step) {
      const Decision decision = swarm.decide(ensemble);
      ++episode.decisions;
      episode.rounds += decision.traffic.rounds;
      episode.messages += decision.traffic.messages;
      episode.bytes += decision.traffic.bytes;
      episode.relays += decision.traffic.relays;
      episode.missed_neighbours += decision.missed_neighbours;
      episode.max_relay_hops = std::max(episode.max_relay_hops, decision.relay_hops);
      if (config.swarm.voting == Voting::kGlobal) episode.margins.push_back(margin_of(swarm.cubes()));
      if (decision.actions.empty()) {
        episode.stuck = true;
        break;
      }
      make_moves(ensemble, overlap, decision.actions, episode, swarm, recency ? &*recency : nullptr, step);
      ++episode.makespan;
      ++episode.rounds;  // the move itself
      if (config.record_paths) episode.path.push_back(ensemble.positions());
      episode.success = overlap.value() == n;
      if (!episode.success && config.end_loops && !seen.insert(state()).second) {
        episode.looped = true;
        break;
      }
    }
    summary.results.push_back(std::move(episode));
  }

  // Every decision does the same dense products, so the last one's count is each one's.
  for (const CubeController& cube : swarm.cubes()) summary.multiply_adds_per_cube_per_decision += cube.multiply_adds();
  if (!swarm.cubes().empty()) summary.multiply_adds_per_cube_per_decision /= n;
  int counted = 0, successes = 0;
  long long decisions = 0, messages = 0, bytes = 0, relays = 0, moves = 0, move_rounds = 0;
  for (const SwarmEpisode& e : summary.results) {
    summary.frozen_starts += e.frozen;
    summary.stuck_episodes += e.stuck;
    summary.looped_episodes += e.looped;
    moves += e.moves, move_rounds += e.makespan;
    summary.collisions += e.collisions;
    summary.globally_illegal_moves += e.globally_illegal;
    summary.missed_neighbours += e.missed_neighbours;
    summary.max_relay_hops = std::max(summary.max_relay_hops, e.max_relay_hops);
    decisions += e.decisions, messages += e.messages, bytes += e.bytes, relays += e.relays;
    if (e.frozen) continue;
    ++counted;
    if (!e.success) continue;
    ++successes;
    summary.moves_per_cube += double(e.moves) / n;
    summary.makespan_per_cube += double(e.makespan) / n;
    summary.rounds_per_cube += double(e.rounds) / n;
    if (e.moves > 0) summary.makespan_ratio += double(e.makespan) / e.moves;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  summary.decisions = decisions;
  summary.success_rate = counted ? double(successes) / counted : nan;
  for (double* v : {&summary.moves_per_cube, &summary.makespan_per_cube, &summary.rounds_per_cube, &summary.makespan_ratio})
    *v = successes ? *v / successes : nan;
  summary.messages_per_cube_per_decision = decisions ? double(messages) / (double(decisions) * n) : nan;
  summary.bytes_per_cube_per_decision = decisions ? double(bytes) / (double(decisions) * n) : nan;
  summary.moves_per_round = move_rounds ? double(moves) / double(move_rounds) : nan;
  summary.relay_share = messages ? double(relays) / double(messages) : nan;
  return summary;
}

nlohmann::json to_json(const SwarmSummary& s) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j{{"success_rate", number(s.success_rate)},
                   {"moves_per_cube", number(s.moves_per_cube)},
                   {"makespan_per_cube", number(s.makespan_per_cube)},
                   {"makespan_ratio", number(s.makespan_ratio)},
                   {"moves_per_round", number(s.moves_per_round)},
                   {"rounds_per_cube", number(s.rounds_per_cube)},
                   {"messages_per_cube_per_decision", number(s.messages_per_cube_per_decision)},
                   {"bytes_per_cube_per_decision", number(s.bytes_per_cube_per_decision)},
                   {"relay_share", number(s.relay_share)},
                   {"multiply_adds_per_cube_per_decision", s.multiply_adds_per_cube_per_decision},
                   {"collisions", s.collisions},
                   {"globally_illegal_moves", s.globally_illegal_moves},
                   {"episodes", s.config.episodes},
                   {"decisions", s.decisions},
                   {"cubes", s.num_cubes},
                   {"voting", to_string(s.config.swarm.voting)},
                   {"connectivity_radius", s.config.swarm.connectivity_radius},
                   {"loss", s.config.swarm.loss},
                   {"seed", s.config.seed},
                   {"max_relay_hops", s.max_relay_hops},
                   {"stuck_episodes", s.stuck_episodes},
                   {"looped_episodes", s.looped_episodes}};
  if (s.config.swarm.voting == Voting::kLocal) j["vote_distance"] = s.vote_distance;
  if (s.config.swarm.voting == Voting::kLocal && s.config.swarm.gate >= 0) j["gate"] = s.config.swarm.gate;
  if (s.config.swarm.no_return) j["no_return"] = true;
  if (s.config.swarm.no_revisit) j["no_revisit"] = "walk";
  if (s.config.swarm.stale_ties) j["ties"] = "stale";
  if (s.config.swarm.relay_hops > 0) j["relay_hops"] = s.config.swarm.relay_hops, j["missed_neighbours"] = s.missed_neighbours;
  if (s.frozen_starts) j["frozen_starts"] = s.frozen_starts;
  return j;
}

}  // namespace cubeswarm::swarm
