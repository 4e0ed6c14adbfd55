#pragma once
// Stencil neighbourhoods: for each cube, the cube at each offset of a k×k window (k×k×k on the cubic
// lattice). These are the typed edges (edge type = offset) over which lib/gnn passes messages.
#include <cstdint>
#include <vector>

#include "graph/cell.hpp"
#include "graph/ensemble.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::graph {

/// Offsets of a k×k window (k odd) in row-major order from the top-left: offset index
/// o = r * k + c is (dx, dy) = (c - k/2, k/2 - r), the same layout as a conv2d kernel entry [r][c]
/// on an image whose row 0 is the largest y (SPEC §5). The centre (0, 0) is o = (k*k) / 2.
/// The square lattice's numbering; Lattice::stencil_offset has the cubic one.
inline Cell stencil_offset(int kernel, int o) { return Lattice::square().stencil_offset(kernel, o); }
inline int stencil_index(int kernel, Cell offset) { return Lattice::square().stencil_index(kernel, offset); }

/// index[i * W + o] = cube at position(i) + lattice.stencil_offset(k, o), or kNoCube (-1);
/// W = k^dimension offsets per cube.
struct Stencil {
  int kernel = 1;
  int dimension = 2;
  int num_nodes = 0;
  std::vector<std::int32_t> index;
  int width() const { return dimension == 3 ? kernel * kernel * kernel : kernel * kernel; }
  std::int32_t at(int node, int o) const { return index[std::size_t(node) * width() + o]; }
};

/// O(N k^dimension). Throws std::invalid_argument for an even or non-positive kernel.
Stencil build_stencil(const Ensemble& ensemble, int kernel, const Lattice& lattice = Lattice::square());
/// Appends the stencil of `ensemble` to `out` with node indices shifted by `node_offset`
/// (for disjoint-union batches); `out.kernel` and `out.dimension` must agree with `kernel` and
/// `lattice` once `out` holds nodes.
void append_stencil(const Ensemble& ensemble, int kernel, int node_offset, Stencil& out,
                    const Lattice& lattice = Lattice::square());

}  // namespace cubeswarm::graph
