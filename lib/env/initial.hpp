#pragma once
// Initial configurations (SPEC §3): random growth and perturbed targets, reproducible from a seed on
// every machine (env/random.hpp).
#include <vector>

#include "env/random.hpp"
#include "env/target.hpp"
#include "graph/cell.hpp"

namespace cubeswarm::env {

/// One cube at the origin, then repeatedly a cube at a uniformly drawn empty cell that is a face
/// neighbour of the current cubes, until n cubes. Cube i is the i-th cube added. O(n) expected.
std::vector<graph::Cell> random_growth_cells(int n, Rng& rng);

/// Random growth of target.size() cubes, redrawn while it already equals the target (overlap = N).
/// Throws std::runtime_error after 1000 redraws (every shape of that size equals the target, e.g. N <= 2).
std::vector<graph::Cell> random_growth(const Target& target, Rng& rng);

/// The target's cells, then `moves` moves each drawn uniformly among the legal actions (global check).
/// May end on the target again (e.g. a move and its inverse). Throws std::runtime_error if a state has no
/// legal move.
std::vector<graph::Cell> perturbed_target(const Target& target, int moves, Rng& rng);

}  // namespace cubeswarm::env
