#pragma once
// Grid cells, face directions and the 8 symmetries of the square (SPEC §1). Cells carry a z so that the
// same ensemble, graph and network code serves the cubic lattice (graph/lattice.hpp); a 2D ensemble is
// the slice z = 0, and everything below reduces to the 2D definitions there.
#include <array>
#include <cstdint>
#include <functional>

namespace cubeswarm::graph {

/// A grid cell; x grows to the right, y grows upwards, z (0 in 2D) towards the viewer.
/// Ordered by x, then y, then z (in 2D: by x, then y).
struct Cell {
  int x = 0;
  int y = 0;
  int z = 0;
  friend constexpr bool operator==(Cell a, Cell b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
  friend constexpr bool operator!=(Cell a, Cell b) { return !(a == b); }
  friend constexpr bool operator<(Cell a, Cell b) {
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
  }
  friend constexpr Cell operator+(Cell a, Cell b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Cell operator-(Cell a, Cell b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Cell operator*(int k, Cell a) { return {k * a.x, k * a.y, k * a.z}; }
};

/// Face edge types, in the order E, N, W, S (each is the previous one rotated 90° counter-clockwise),
/// then up (+z) and down (-z), which only the cubic lattice uses. The opposite of face f is
/// opposite_face(f).
enum Face : int { kEast = 0, kNorth = 1, kWest = 2, kSouth = 3, kUp = 4, kDown = 5 };
inline constexpr int kNumFaces = 6;
inline constexpr std::array<Cell, kNumFaces> kFaceOffsets = {
    {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
constexpr int opposite_face(int f) { return f < 4 ? (f + 2) % 4 : 9 - f; }

/// Chebyshev distance max(|dx|, |dy|, |dz|).
constexpr int chebyshev(Cell a, Cell b) {
  const int dx = a.x > b.x ? a.x - b.x : b.x - a.x;
  const int dy = a.y > b.y ? a.y - b.y : b.y - a.y;
  const int dz = a.z > b.z ? a.z - b.z : b.z - a.z;
  const int dxy = dx > dy ? dx : dy;
  return dxy > dz ? dxy : dz;
}

/// The 8 symmetries of the square acting on cells about the origin (z is kept; graph/lattice.hpp has
/// the cubic lattice's 48). Symmetry `s` in [0, 8) is
/// "mirror x -> -x if s >= 4, then rotate (s % 4) times by 90° counter-clockwise".
/// Rotations keep a move's direction (ccw/cw); mirrors (s >= 4) swap it.
inline constexpr int kNumSymmetries = 8;
constexpr bool is_mirror(int s) { return s >= 4; }
constexpr Cell apply_symmetry(int s, Cell c) {
  if (is_mirror(s)) c.x = -c.x;
  for (int r = 0; r < s % 4; ++r) c = Cell{-c.y, c.x, c.z};
  return c;
}

struct CellHash {
  std::size_t operator()(Cell c) const noexcept {
    const std::uint64_t xy = (std::uint64_t(std::uint32_t(c.x)) << 32) | std::uint32_t(c.y);
    return std::hash<std::uint64_t>{}(c.z == 0 ? xy : xy ^ (std::uint64_t(std::uint32_t(c.z)) * 0x9E3779B97F4A7C15ULL));
  }
};

}  // namespace cubeswarm::graph
