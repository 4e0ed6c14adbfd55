#include "env/solver.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

constexpr int kWidthShift = 48, kHeightShift = 56;

std::string too_many(const Target& target) {
  return "the optimal solver handles at most " + std::to_string(max_solver_cubes(target)) + " cubes on the " +
         target.swarm->lattice().name() + " lattice; target '" + target.name + "' has " +
         std::to_string(target.size()) + " (the state space grows roughly " +
         (target.swarm->lattice().dimension() == 3 ? "7" : "4") + "x per cube)";
}

}  // namespace

int max_solver_cubes(const Target& target) {
  return target.swarm->lattice().dimension() == 3 ? kMaxSolverCubes3d : kMaxSolverCubes;
}

std::uint64_t canonical_key(const std::vector<graph::Cell>& cells) {
  const graph::Bounds b = graph::bounds_of(cells);
  const int w = b.width(), h = b.height(), d = b.depth();
  if (1LL * w * h * d > kWidthShift || w >= 256 || h >= 256)
    throw std::invalid_argument("configuration too spread out for a canonical key (" + std::to_string(w) + " x " +
                                std::to_string(h) + (d > 1 ? " x " + std::to_string(d) : "") + ")");
  std::uint64_t key = std::uint64_t(w) << kWidthShift | (d > 1 ? std::uint64_t(h) << kHeightShift : 0);
  for (graph::Cell c : cells)
    key |= std::uint64_t(1) << (((c.z - b.min_z) * h + (c.y - b.min_y)) * w + (c.x - b.min_x));
  return key;
}

std::vector<graph::Cell> cells_of_key(std::uint64_t key) {
  const int w = int(key >> kWidthShift & 0xff), h = int(key >> kHeightShift);  // h = 0: one layer
  std::vector<graph::Cell> cells;
  for (int bit = 0; bit < kWidthShift; ++bit)
    if (key >> bit & 1) {
      if (h == 0)
        cells.push_back({bit % w, bit / w});
      else
        cells.push_back({bit % w, bit / w % h, bit / w / h});
    }
  return cells;
}

OptimalSolver::OptimalSolver(const Target& target) : target_(target) {
  if (target.size() > max_solver_cubes(target)) throw std::invalid_argument(too_many(target));
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::uint64_t> frontier, next;
  const graph::Lattice& lattice = target.swarm->lattice();
  for (int s = 0; s < lattice.num_symmetries(); ++s) {
    std::vector<graph::Cell> image;
    for (graph::Cell c : target.cells) image.push_back(lattice.apply(s, c));
    const std::uint64_t key = canonical_key(image);
    if (distance_.emplace(key, 0).second) frontier.push_back(key);
  }
  const SwarmModel& swarm = *target.swarm;
  LegalMoves legal(swarm);
  std::vector<std::uint8_t> mask;
  for (int d = 1; !frontier.empty(); ++d) {
    if (d > std::numeric_limits<std::uint8_t>::max()) throw std::logic_error("optimal solver: distance overflow");
    next.clear();
    for (std::uint64_t key : frontier) {
      std::vector<graph::Cell> cells = cells_of_key(key);
      const graph::Ensemble ensemble(cells);
      mask.resize(std::size_t(swarm.num_actions(int(cells.size()))));
      legal.compute(ensemble, Connectivity::global(), mask.data());
      for (int a = 0; a < int(mask.size()); ++a) {
        if (!mask[a]) continue;
        const Move m = swarm.move_of_legal_action(ensemble, a);
        cells[m.cube] = m.to;
        const std::uint64_t neighbour = canonical_key(cells);
        cells[m.cube] = m.from;
        if (distance_.emplace(neighbour, std::uint8_t(d)).second) next.push_back(neighbour);
      }
    }
    if (!next.empty()) max_distance_ = d;
    frontier.swap(next);
  }
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void OptimalSolver::check(const std::vector<graph::Cell>& cells) const {
  if (int(cells.size()) != target_.size())
    throw std::invalid_argument("configuration has " + std::to_string(cells.size()) + " cubes, target '" +
                                target_.name + "' has " + std::to_string(target_.size()));
  if (std::string err = graph::validate_cells(cells, true); !err.empty()) throw std::invalid_argument(err);
}

std::optional<int> OptimalSolver::lookup(const std::vector<graph::Cell>& cells) const {
  const auto it = distance_.find(canonical_key(cells));
  if (it == distance_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> OptimalSolver::distance(const std::vector<graph::Cell>& cells) const {
  check(cells);
  return lookup(cells);
}

std::vector<Move> OptimalSolver::optimal_path(const std::vector<graph::Cell>& cells) const {
  const std::optional<int> total = distance(cells);
  if (!total) throw std::invalid_argument("configuration cannot reach target '" + target_.name + "'");
  graph::Ensemble ensemble(cells);
  std::vector<Move> path;
  for (int left = *total; left > 0; --left) {
    bool found = false;
    for (const Move& m : target_.swarm->legal_moves(ensemble, Connectivity::global())) {
      std::vector<graph::Cell> next = ensemble.positions();
      next[m.cube] = m.to;
      if (lookup(next) == left - 1) {
        path.push_back(m);
        apply(ensemble, m);
        found = true;
        break;
      }
    }
    if (!found) throw std::logic_error("optimal solver: no move decreases the distance (inconsistent table)");
  }
  return path;
}

void OptimalSolver::optimal_actions(const graph::Ensemble& ensemble, const std::uint8_t* legal,
                                    std::uint8_t* out) const {
  std::vector<graph::Cell> cells = ensemble.positions();
  const int actions = target_.swarm->num_actions(int(cells.size()));
  std::fill(out, out + actions, std::uint8_t(0));
  const std::optional<int> here = lookup(cells);
  if (!here || *here == 0) return;
  for (int a = 0; a < actions; ++a) {
    if (!legal[a]) continue;
    const Move m = target_.swarm->move_of_legal_action(ensemble, a);
    cells[m.cube] = m.to;
    out[a] = lookup(cells) == *here - 1;
    cells[m.cube] = m.from;
  }
}

std::shared_ptr<const OptimalSolver> cached_solver(const Target& target) {
  if (target.size() > max_solver_cubes(target)) throw std::invalid_argument(too_many(target));
  static std::mutex mutex;
  static std::map<std::pair<const SwarmModel*, std::uint64_t>, std::shared_ptr<const OptimalSolver>> cache;
  const std::uint64_t key = canonical_key(target.cells);
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{target.swarm, key}];
  if (!slot) slot = std::make_shared<const OptimalSolver>(target);
  return slot;
}

}  // namespace cubeswarm::env
