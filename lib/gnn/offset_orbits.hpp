#pragma once
// Orbits of stencil offsets under the lattice's rotations, and how a mirror image permutes them
// (SPEC §5; graph/lattice.hpp). No torch: used by the layers, the dense reference, the exporter and the
// tests alike.
#include <vector>

#include "graph/lattice.hpp"

namespace cubeswarm::gnn {

/// The W = k^dimension offsets o of a k-wide stencil (graph::Lattice::stencil_offset; on the square
/// lattice o = r*k + c <-> (dx, dy) = (c - k/2, k/2 - r)) partitioned into orbits of the lattice's
/// rotation group (the square: (dx, dy) -> (-dy, dx); the cube: its 24 rotations).
/// Orbits are numbered in the order their first offset appears when scanning o = 0, 1, ...
/// Square: k = 3: 3 orbits (corners, edges, centre); k = 5: 7; in general (k² - 1) / 4 + 1.
/// Cube: k = 3: 4 orbits (centre, faces, edges, corners); k = 5: 10; k = 7: 21 (the first chiral pair).
struct OffsetOrbits {
  int kernel = 1;
  std::vector<int> orbit_of_offset;        // [W] orbit of offset o
  std::vector<std::vector<int>> members;   // members[t]: offsets of orbit t, ascending
  std::vector<int> mirror_offset;          // [W] index of (-dx, dy, dz), the left-right mirror of o
  std::vector<int> mirror_orbit;           // [orbits] orbit holding the mirror images of orbit t

  int num_orbits() const { return int(members.size()); }
  /// True when every orbit is its own mirror image, i.e. every rotation-invariant kernel is also
  /// mirror-symmetric (square: k <= 3; cube: k <= 5, since a chiral offset needs three different non-zero
  /// |dx|, |dy|, |dz|). Then M(W) = W and mirror-alternating layers cannot exist.
  bool mirror_symmetric() const;
};

/// Throws std::invalid_argument unless `kernel` is a positive odd number.
OffsetOrbits offset_orbits(int kernel, const graph::Lattice& lattice = graph::Lattice::square());

/// The trivial partition: every offset its own group (the untied `cnn` layer); mirror fields filled.
OffsetOrbits singleton_groups(int kernel, const graph::Lattice& lattice = graph::Lattice::square());

}  // namespace cubeswarm::gnn
