#pragma once
// Grid cells, face directions and the 8 symmetries of the square (SPEC §1).
#include <array>
#include <cstdint>
#include <functional>

namespace cubeswarm::graph {

/// A grid cell; x grows to the right, y grows upwards.
struct Cell {
  int x = 0;
  int y = 0;
  friend constexpr bool operator==(Cell a, Cell b) { return a.x == b.x && a.y == b.y; }
  friend constexpr bool operator!=(Cell a, Cell b) { return !(a == b); }
  friend constexpr bool operator<(Cell a, Cell b) { return a.x != b.x ? a.x < b.x : a.y < b.y; }
  friend constexpr Cell operator+(Cell a, Cell b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Cell operator-(Cell a, Cell b) { return {a.x - b.x, a.y - b.y}; }
};

/// Face edge types, in the order E, N, W, S (each is the previous one rotated 90° counter-clockwise).
enum Face : int { kEast = 0, kNorth = 1, kWest = 2, kSouth = 3 };
inline constexpr std::array<Cell, 4> kFaceOffsets = {{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};

/// Chebyshev distance max(|dx|, |dy|).
constexpr int chebyshev(Cell a, Cell b) {
  const int dx = a.x > b.x ? a.x - b.x : b.x - a.x;
  const int dy = a.y > b.y ? a.y - b.y : b.y - a.y;
  return dx > dy ? dx : dy;
}

/// The 8 symmetries of the square acting on cells about the origin. Symmetry `s` in [0, 8) is
/// "mirror x -> -x if s >= 4, then rotate (s % 4) times by 90° counter-clockwise".
/// Rotations keep a move's direction (ccw/cw); mirrors (s >= 4) swap it.
inline constexpr int kNumSymmetries = 8;
constexpr bool is_mirror(int s) { return s >= 4; }
constexpr Cell apply_symmetry(int s, Cell c) {
  if (is_mirror(s)) c.x = -c.x;
  for (int r = 0; r < s % 4; ++r) c = Cell{-c.y, c.x};
  return c;
}

struct CellHash {
  std::size_t operator()(Cell c) const noexcept {
    return std::hash<std::uint64_t>{}((std::uint64_t(std::uint32_t(c.x)) << 32) | std::uint32_t(c.y));
  }
};

}  // namespace cubeswarm::graph
