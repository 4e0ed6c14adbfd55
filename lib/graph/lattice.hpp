#pragma once
// Lattice descriptions: what the ensemble, the stencils, the network tyings, the overlap and the swarm
// models need to know about the grid the cubes live on (docs/swarms.md):
//   square  2D, faces E N W S, k×k stencils, the 8 symmetries of the square (D4)
//   cubic   3D, faces E N W S up down, k×k×k stencils, the 48 symmetries of the cube
// A symmetry is a coordinate map c -> M c with M a signed permutation matrix. The rotations (det M = 1)
// come first; symmetry s >= num_rotations() is rotation s - num_rotations() after the mirror x -> -x,
// so the square's numbering is graph::apply_symmetry's.
#include <array>
#include <string>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::graph {

/// A signed permutation matrix, rows as the image's coordinates: (M c).x = m[0]·(c.x, c.y, c.z).
struct CoordinateMap {
  std::array<std::array<int, 3>, 3> m{};
  Cell operator()(Cell c) const {
    return {m[0][0] * c.x + m[0][1] * c.y + m[0][2] * c.z, m[1][0] * c.x + m[1][1] * c.y + m[1][2] * c.z,
            m[2][0] * c.x + m[2][1] * c.y + m[2][2] * c.z};
  }
  int determinant() const;
  friend bool operator==(const CoordinateMap& a, const CoordinateMap& b) { return a.m == b.m; }
};

class Lattice {
 public:
  static const Lattice& square();
  static const Lattice& cubic();

  const std::string& name() const { return name_; }
  int dimension() const { return dimension_; }
  /// Faces 0 .. num_faces()-1 of kFaceOffsets: 4 on the square lattice, 6 on the cubic one.
  int num_faces() const { return 2 * dimension_; }

  /// Offsets in a k-wide stencil (k odd): k^dimension. Offset o is (dx, dy, dz) with
  /// o = ((h - dz)·k + (h - dy))·k + (dx + h), h = k / 2 (2D: dz = 0, o = (h - dy)·k + (dx + h)): the
  /// layout of a conv kernel entry [d][r][c] (conv2d: [r][c]) on an image whose row 0 is the largest y
  /// and depth 0 the largest z (SPEC §5). The centre is o = (k^dimension) / 2.
  int stencil_width(int kernel) const;
  Cell stencil_offset(int kernel, int o) const;
  int stencil_index(int kernel, Cell offset) const;  // inverse of stencil_offset

  int num_symmetries() const { return int(symmetries_.size()); }
  int num_rotations() const { return num_symmetries() / 2; }
  bool is_reflection(int s) const { return s >= num_rotations(); }
  const CoordinateMap& symmetry(int s) const { return symmetries_[s]; }
  Cell apply(int s, Cell c) const { return symmetries_[s](c); }
  /// The symmetry that undoes s, and the one that does t after s.
  int inverse(int s) const;
  int compose(int t, int s) const;

 private:
  Lattice(std::string name, int dimension, std::vector<CoordinateMap> symmetries);
  std::string name_;
  int dimension_;
  std::vector<CoordinateMap> symmetries_;
};

}  // namespace cubeswarm::graph
