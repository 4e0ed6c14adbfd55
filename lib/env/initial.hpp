#pragma once
// Initial configurations (SPEC §3): random growth and perturbed targets, reproducible from a seed on
// every machine (env/random.hpp).
#include <vector>

#include "env/random.hpp"
#include "env/target.hpp"
#include "graph/cell.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::env {

/// One cube at the origin, then repeatedly a cube at a uniformly drawn empty cell that is a face
/// neighbour of the current cubes (on `lattice`: 4 faces, or 6 on the cubic one), until n cubes. Cube i
/// is the i-th cube added. O(n) expected.
std::vector<graph::Cell> random_growth_cells(int n, Rng& rng, const graph::Lattice& lattice = graph::Lattice::square());

/// Random growth of target.size() cubes on the target's swarm's lattice, redrawn while it already
/// equals the target (overlap = N).
/// Throws std::runtime_error after 1000 redraws (every shape of that size equals the target, e.g. N <= 2).
std::vector<graph::Cell> random_growth(const Target& target, Rng& rng);

/// The target's cells, then `moves` moves each drawn uniformly among the legal actions (global check).
/// May end on the target again (e.g. a move and its inverse). Throws std::runtime_error if a state has no
/// legal move.
std::vector<graph::Cell> perturbed_target(const Target& target, int moves, Rng& rng);

}  // namespace cubeswarm::env
