#pragma once
// Orbits of stencil offsets under the 90° rotations, and how a mirror image permutes them (SPEC §5).
// No torch: used by the layers, the dense reference, the exporter and the tests alike.
#include <vector>

namespace cubeswarm::gnn {

/// The k*k offsets o of a k×k stencil (o = r*k + c <-> (dx, dy) = (c - k/2, k/2 - r), as
/// graph::stencil_offset) partitioned into orbits of the rotation (dx, dy) -> (-dy, dx).
/// Orbits are numbered in the order their first offset appears when scanning o = 0, 1, ...
/// k = 3: 3 orbits (corners, edges, centre); k = 5: 7 orbits; in general (k² - 1) / 4 + 1.
struct OffsetOrbits {
  int kernel = 1;
  std::vector<int> orbit_of_offset;        // [k*k] orbit of offset o
  std::vector<std::vector<int>> members;   // members[t]: offsets of orbit t, ascending
  std::vector<int> mirror_offset;          // [k*k] index of (-dx, dy), the left-right mirror of o
  std::vector<int> mirror_orbit;           // [orbits] orbit holding the mirror images of orbit t

  int num_orbits() const { return int(members.size()); }
  /// True when every orbit is its own mirror image, i.e. every rotation-invariant kernel is also
  /// mirror-symmetric (k <= 3). Then M(W) = W and mirror-alternating layers cannot exist.
  bool mirror_symmetric() const;
};

/// Throws std::invalid_argument unless `kernel` is a positive odd number.
OffsetOrbits offset_orbits(int kernel);

/// The trivial partition: every offset its own group (the untied `cnn` layer); mirror fields filled.
OffsetOrbits singleton_groups(int kernel);

}  // namespace cubeswarm::gnn
