#include "swarm/sync_swarm.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>

namespace cubeswarm::swarm {
namespace {

std::array<bool, 4> contacts_of(const graph::Ensemble& ensemble, int cube) {
  std::array<bool, 4> c{};
  for (int f = 0; f < 4; ++f) c[f] = ensemble.neighbour(cube, f) != graph::kNoCube;
  return c;
}

// Hop distances from `source` by BFS, stopping once `wanted` cubes satisfying `counts` were reached.
template <class Counts>
int bfs_until(const graph::Ensemble& ensemble, int source, int wanted, Counts counts, std::vector<int>& dist) {
  std::fill(dist.begin(), dist.end(), -1);
  std::deque<int> queue{source};
  dist[std::size_t(source)] = 0;
  int found = 0, last = 0;
  while (!queue.empty() && found < wanted) {
    const int c = queue.front();
    queue.pop_front();
    if (c != source && counts(c)) ++found, last = dist[std::size_t(c)];
    for (int f = 0; f < 4; ++f)
      if (const int n = ensemble.neighbour(c, f); n != graph::kNoCube && dist[std::size_t(n)] < 0)
        dist[std::size_t(n)] = dist[std::size_t(c)] + 1, queue.push_back(n);
  }
  return last;
}

int cubes_within(const graph::Ensemble& ensemble, int cube, int radius) {
  const graph::Cell at = ensemble.position(cube);
  int n = 0;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) n += (dx || dy) && ensemble.cube_at({at.x + dx, at.y + dy}) != graph::kNoCube;
  return n;
}

}  // namespace

Voting parse_voting(const std::string& text) {
  if (text == "global") return Voting::kGlobal;
  if (text == "local") return Voting::kLocal;
  throw std::invalid_argument("unknown voting '" + text + "' (expected global or local)");
}

std::string to_string(Voting voting) { return voting == Voting::kGlobal ? "global" : "local"; }

int local_vote_distance(int connectivity_radius) { return std::max(std::max(2, connectivity_radius) + 1, 4); }

int hops_needed(const graph::Ensemble& ensemble, int window) {
  std::vector<int> dist(std::size_t(ensemble.size()));
  int needed = 0;
  for (int i = 0; i < ensemble.size(); ++i) {
    const graph::Cell at = ensemble.position(i);
    const int wanted = cubes_within(ensemble, i, window);
    needed = std::max(needed, bfs_until(ensemble, i, wanted, [&](int c) { return graph::chebyshev(ensemble.position(c), at) <= window; }, dist));
  }
  return needed;
}

int face_diameter(const graph::Ensemble& ensemble) {
  std::vector<int> dist(std::size_t(ensemble.size()));
  int diameter = 0;
  for (int i = 0; i < ensemble.size(); ++i)
    diameter = std::max(diameter, bfs_until(ensemble, i, ensemble.size() - 1, [](int) { return true; }, dist));
  return diameter;
}

SyncSwarm::SyncSwarm(const ControllerWeights& weights, SwarmConfig config)
    : weights_(weights), config_(config), links_(config.loss, config.seed) {
  weights.validate();
  if (config_.connectivity_radius < 0) config_.connectivity_radius = weights.receptive_radius();
  if (config_.loss < 0 || config_.loss >= 1) throw std::invalid_argument("swarm: loss must be in [0, 1)");
  vote_distance_ = local_vote_distance(config_.connectivity_radius);
  if (config_.vote_distance > 0 && config_.vote_distance < vote_distance_)
    throw std::invalid_argument("swarm: voting distance " + std::to_string(config_.vote_distance) + " is below the safe " +
                                std::to_string(vote_distance_) + " for connectivity radius " + std::to_string(config_.connectivity_radius));
  vote_distance_ = std::max(vote_distance_, config_.vote_distance);
  window_ = std::max(2, config_.connectivity_radius);
  for (const ControllerLayer& layer : weights.layers) window_ = std::max(window_, layer.radius());
  if (config_.voting == Voting::kLocal) window_ = std::max(window_, vote_distance_);
  window_ = std::max(window_, config_.lock_radius);
}

Decision SyncSwarm::decide(const graph::Ensemble& ensemble) {
  const int n = ensemble.size();
  if (int(cubes_.size()) != n) {
    cubes_.clear();
    for (int i = 0; i < n; ++i) {
      cubes_.emplace_back(weights_, i, window_, config_.connectivity_radius);
      cubes_.back().set_no_return(config_.no_return);
      cubes_.back().set_stale_ties(config_.stale_ties);
      cubes_.back().set_no_revisit(config_.no_revisit);
    }
  }
  Decision decision;
  TrafficCounters& traffic = decision.traffic;
  for (int i = 0; i < n; ++i) {
    cubes_[std::size_t(i)].begin_decision(contacts_of(ensemble, i));
    cubes_[std::size_t(i)].set_actuator_failed(std::size_t(i) < failed_.size() && failed_[std::size_t(i)]);
  }

  decision.relay_hops = config_.relay_hops > 0 ? config_.relay_hops : hops_needed(ensemble, window_);
  for (CubeController& cube : cubes_) cube.start_discovery(decision.relay_hops);
  links_.run_until_quiet(ensemble, cubes_, traffic);
  if (config_.relay_hops > 0)
    for (int i = 0; i < n; ++i) decision.missed_neighbours += cubes_within(ensemble, i, window_) - cubes_[std::size_t(i)].known_within(window_);

  if (weights_.runs()) {
    for (CubeController& cube : cubes_) cube.start_run_count(n);
    links_.run_until_quiet(ensemble, cubes_, traffic);
  }
  for (std::size_t l = 0; l < weights_.layers.size(); ++l) {
    if (l > 0 || weights_.memory() || weights_.runs()) {
      for (CubeController& cube : cubes_) cube.send_inputs_of(int(l));
      links_.run_until_quiet(ensemble, cubes_, traffic);
    }
    for (CubeController& cube : cubes_) cube.compute_layer(int(l));
  }
  for (CubeController& cube : cubes_) cube.decide_candidate();

  const bool gated = config_.voting == Voting::kLocal && config_.gate >= 0;
  if (config_.voting == Voting::kGlobal || gated) {
    for (CubeController& cube : cubes_) cube.start_consensus();
    links_.run_rounds(ensemble, cubes_, face_diameter(ensemble), traffic, [](CubeController& cube) { cube.relay_consensus(); });
    for (const CubeController& cube : cubes_)
      if (cube.best_heard().action != cubes_[0].best_heard().action) throw std::logic_error("swarm: max-consensus did not agree");
  }
  if (config_.voting == Voting::kGlobal) {
    if (const Vote winner = cubes_[0].best_heard(); winner.action >= 0) decision.actions.push_back(winner.action);
  } else {
    for (CubeController& cube : cubes_) cube.send_vote(vote_distance_);
    links_.run_until_quiet(ensemble, cubes_, traffic);
    for (const CubeController& cube : cubes_)
      if (cube.wins_locally() && (!gated || cube.vote().score >= cube.best_heard().score - config_.gate))
        decision.actions.push_back(cube.vote().action);
  }
  return decision;
}

}  // namespace cubeswarm::swarm
