// Sliding squares (docs/swarms.md): the classic model of modular robotics in 2D. A square moves to one
// of the 8 cells around it, carried by the squares next to it:
//   slide to face neighbour cell c + d (action 0..3: d = E, N, W, S): c + d empty, and for one of the
//     two directions p perpendicular to d both c + p and c + d + p occupied (the wall it slides along);
//   convex transition to the diagonal cell c + d + p (action 4..7: NE, NW, SW, SE): it turns around the
//     corner of the square at c + p, so c + p occupied and c + d, c + d + p empty (or the same with the
//     roles of d and p exchanged).
// As for the pivoting cubes, the rest of the ensemble must stay connected without the moving square
// (SPEC §2's condition, global or local); the square ends next to the one it moved along, so the
// ensemble stays connected. Every move has its inverse: a slide back along the same wall, a convex
// transition back around the same corner (tests/env/test_slide2d.cpp checks this on whole state spaces).
#include <array>
#include <vector>

#include "env/swarm_model.hpp"

namespace cubeswarm::env {
namespace {

// E, N, W, S, then NE, NW, SW, SE: each set in the order of a 90° counter-clockwise turn.
constexpr std::array<graph::Cell, 8> kDestinations = {
    {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}}};

std::uint32_t bit(graph::Cell offset) { return std::uint32_t(1) << surrounding_bit(offset); }

int destination_index(graph::Cell offset) {
  for (int k = 0; k < int(kDestinations.size()); ++k)
    if (kDestinations[k] == offset) return k;
  return -1;
}

std::vector<std::vector<Manoeuvre>> sliding_manoeuvres() {
  std::vector<std::vector<Manoeuvre>> table(kDestinations.size());
  int row = 0;
  for (int k = 0; k < 4; ++k) {  // slides: along either wall
    const graph::Cell d = kDestinations[k];
    for (graph::Cell p : {kDestinations[(k + 1) % 4], kDestinations[(k + 3) % 4]})
      table[k].push_back({row++, k, bit(p) | bit(d + p), bit(d), d});
  }
  for (int k = 4; k < 8; ++k) {  // convex transitions: around the corner of either neighbour
    const graph::Cell q = kDestinations[k], a{q.x, 0}, b{0, q.y};
    table[k].push_back({row++, k, bit(b), bit(a) | bit(q), q});  // around the square at c + b, through c + a
    table[k].push_back({row++, k, bit(a), bit(b) | bit(q), q});  // around the square at c + a, through c + b
  }
  return table;
}

std::vector<std::vector<int>> destination_symmetries() {
  std::vector<std::vector<int>> maps(graph::kNumSymmetries);
  for (int s = 0; s < graph::kNumSymmetries; ++s)
    for (graph::Cell d : kDestinations) maps[s].push_back(destination_index(graph::apply_symmetry(s, d)));
  return maps;
}

}  // namespace

const SwarmModel& slide2d() {
  static const SwarmModel model("slide2d", graph::Lattice::square(), {"E", "N", "W", "S", "NE", "NW", "SW", "SE"},
                                sliding_manoeuvres(), {}, destination_symmetries());
  return model;
}

}  // namespace cubeswarm::env
