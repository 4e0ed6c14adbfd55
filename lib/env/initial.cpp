#include "env/initial.hpp"

#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "env/describe.hpp"
#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

std::vector<graph::Cell> random_growth_cells(int n, Rng& rng, const graph::Lattice& lattice) {
  if (n < 1) throw std::invalid_argument("random growth needs at least one cube, got " + std::to_string(n));
  std::vector<graph::Cell> cells;
  cells.reserve(n);
  std::unordered_set<graph::Cell, graph::CellHash> occupied;
  std::vector<graph::Cell> frontier;  // empty face neighbours of the cubes, each once
  std::unordered_map<graph::Cell, std::size_t, graph::CellHash> frontier_slot;
  auto occupy = [&](graph::Cell c) {
    cells.push_back(c);
    occupied.insert(c);
    for (int f = 0; f < lattice.num_faces(); ++f) {
      const graph::Cell v = c + graph::kFaceOffsets[f];
      if (!occupied.count(v) && frontier_slot.emplace(v, frontier.size()).second) frontier.push_back(v);
    }
  };
  occupy({0, 0});
  while (int(cells.size()) < n) {
    const std::size_t k = uniform_below(rng, frontier.size());
    const graph::Cell chosen = frontier[k];
    frontier[k] = frontier.back();  // swap-remove, keeping slots consistent
    frontier_slot[frontier[k]] = k;
    frontier.pop_back();
    frontier_slot.erase(chosen);
    occupy(chosen);
  }
  return cells;
}

std::vector<graph::Cell> random_growth(const Target& target, Rng& rng) {
  constexpr int kMaxRedraws = 1000;
  for (int attempt = 0; attempt <= kMaxRedraws; ++attempt) {
    const graph::Lattice& lattice = target.swarm->lattice();
    std::vector<graph::Cell> cells = random_growth_cells(target.size(), rng, lattice);
    if (overlap(cells, target.cells, lattice) < target.size()) return cells;
  }
  throw std::runtime_error("random growth: " + std::to_string(kMaxRedraws) + " draws of " +
                           std::to_string(target.size()) + " cubes all equal the target '" + target.name + "'");
}

std::vector<graph::Cell> perturbed_target(const Target& target, int moves, Rng& rng) {
  graph::Ensemble ensemble(target.cells);
  const SwarmModel& swarm = *target.swarm;
  LegalMoves legal(swarm);
  std::vector<std::uint8_t> mask(std::size_t(swarm.num_actions(ensemble.size())));
  std::vector<int> actions;
  for (int m = 0; m < moves; ++m) {
    legal.compute(ensemble, Connectivity::global(), mask.data());
    actions.clear();
    for (int a = 0; a < int(mask.size()); ++a)
      if (mask[a]) actions.push_back(a);
    if (actions.empty())
      throw std::runtime_error("perturbing target '" + target.name + "': no legal move in configuration " +
                               describe_cells(ensemble.positions()));
    apply(ensemble, swarm.move_of_legal_action(ensemble, actions[uniform_below(rng, actions.size())]));
  }
  return ensemble.positions();
}

}  // namespace cubeswarm::env
