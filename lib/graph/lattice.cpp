#include "graph/lattice.hpp"

#include <algorithm>
#include <stdexcept>

namespace cubeswarm::graph {
namespace {

CoordinateMap product(const CoordinateMap& a, const CoordinateMap& b) {  // a after b
  CoordinateMap p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) p.m[i][j] += a.m[i][k] * b.m[k][j];
  return p;
}

CoordinateMap mirror_x() { return {{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }

// The group's rotations in a fixed order (identity first), then each rotation after the mirror.
std::vector<CoordinateMap> with_mirror_images(std::vector<CoordinateMap> rotations) {
  std::vector<CoordinateMap> all = rotations;
  for (const CoordinateMap& r : rotations) all.push_back(product(r, mirror_x()));
  return all;
}

std::vector<CoordinateMap> square_rotations() {
  std::vector<CoordinateMap> rotations;
  for (int r = 0; r < 4; ++r) {
    CoordinateMap map;
    const Cell ex = apply_symmetry(r, {1, 0, 0}), ey = apply_symmetry(r, {0, 1, 0});
    map.m = {{{ex.x, ey.x, 0}, {ex.y, ey.y, 0}, {0, 0, 1}}};
    rotations.push_back(map);
  }
  return rotations;
}

// The 24 signed permutation matrices of determinant 1, in lexicographic order of their entries from the
// largest (the identity comes first).
std::vector<CoordinateMap> cube_rotations() {
  std::vector<CoordinateMap> rotations;
  std::array<int, 3> perm = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      CoordinateMap map;
      for (int i = 0; i < 3; ++i) map.m[i][perm[i]] = (signs >> i & 1) ? -1 : 1;
      if (map.determinant() == 1) rotations.push_back(map);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::sort(rotations.begin(), rotations.end(), [](const CoordinateMap& a, const CoordinateMap& b) { return a.m > b.m; });
  return rotations;
}

}  // namespace

int CoordinateMap::determinant() const {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Lattice::Lattice(std::string name, int dimension, std::vector<CoordinateMap> symmetries)
    : name_(std::move(name)), dimension_(dimension), symmetries_(std::move(symmetries)) {}

const Lattice& Lattice::square() {
  static const Lattice lattice("square", 2, with_mirror_images(square_rotations()));
  return lattice;
}

const Lattice& Lattice::cubic() {
  static const Lattice lattice("cubic", 3, with_mirror_images(cube_rotations()));
  return lattice;
}

int Lattice::stencil_width(int kernel) const {
  int w = 1;
  for (int d = 0; d < dimension_; ++d) w *= kernel;
  return w;
}

Cell Lattice::stencil_offset(int kernel, int o) const {
  const int h = kernel / 2, plane = kernel * kernel;
  const int dz = dimension_ == 3 ? h - o / plane : 0;
  o %= plane;
  return {o % kernel - h, h - o / kernel, dz};
}

int Lattice::stencil_index(int kernel, Cell offset) const {
  const int h = kernel / 2;
  const int in_plane = (h - offset.y) * kernel + (offset.x + h);
  return dimension_ == 3 ? (h - offset.z) * kernel * kernel + in_plane : in_plane;
}

int Lattice::inverse(int s) const {
  for (int t = 0; t < num_symmetries(); ++t)
    if (compose(t, s) == 0) return t;
  throw std::logic_error("lattice " + name_ + ": symmetry without inverse");
}

int Lattice::compose(int t, int s) const {
  const CoordinateMap p = product(symmetries_[t], symmetries_[s]);
  for (int u = 0; u < num_symmetries(); ++u)
    if (symmetries_[u] == p) return u;
  throw std::logic_error("lattice " + name_ + ": symmetries not closed under composition");
}

}  // namespace cubeswarm::graph
