#pragma once
// Connectivity of the face graph: which cubes may be removed without disconnecting the others.
#include <cstdint>
#include <vector>

#include "graph/ensemble.hpp"

namespace cubeswarm::graph {

/// Cut vertices (articulation points) of the face graph for all cubes at once, O(N) (iterative
/// Hopcroft–Tarjan, so deep ensembles such as long lines do not overflow the stack).
/// result[i] != 0 iff removing cube i increases the number of connected components.
std::vector<std::uint8_t> cut_vertices(const Ensemble& ensemble);

/// Into a caller-owned buffer (resized to N); `scratch` is reused between calls to avoid allocation.
struct CutVertexScratch {
  std::vector<int> discovery, low, parent, next_face, stack;
};
void cut_vertices(const Ensemble& ensemble, std::vector<std::uint8_t>& result, CutVertexScratch& scratch);

/// The global connectivity check for one cube: true iff the other cubes stay face-connected when
/// `cube` is removed (it is not a cut vertex). A breadth-first search from one face neighbour that stops
/// once all face neighbours are reached: O(N) worst case.
bool removable(const Ensemble& ensemble, int cube);

/// The local connectivity check of SPEC §2: true iff all face neighbours of `cube` reach each other
/// by a search that avoids `cube` and only visits cubes within Chebyshev distance `radius` of it.
/// Never looser than the global check (radius 0 sees no neighbour: only a cube with one neighbour is
/// removable); O(radius²), no allocation after the first call on a thread.
bool locally_removable(const Ensemble& ensemble, int cube, int radius);

/// Connected-component label of every cube (labels 0, 1, ... in order of the lowest cube index).
std::vector<int> connected_components(const Ensemble& ensemble);

}  // namespace cubeswarm::graph
