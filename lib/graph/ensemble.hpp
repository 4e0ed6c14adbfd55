#pragma once
// The ensemble as a graph: cubes are nodes at integer cells, face contacts are edges typed E/N/W/S
// (and up/down for cells off the plane z = 0: the cubic lattice).
#include <array>
#include <string>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::graph {

inline constexpr int kNoCube = -1;
/// Coordinates accepted from users: |x|, |y|, |z| <= kMaxCoordinate.
inline constexpr int kMaxCoordinate = 1 << 20;

/// Axis-aligned bounding box, inclusive on both ends (z: [0, 0] for 2D cells).
struct Bounds {
  int min_x = 0, min_y = 0, max_x = -1, max_y = -1;
  int min_z = 0, max_z = 0;
  int width() const { return max_x - min_x + 1; }
  int height() const { return max_y - min_y + 1; }
  int depth() const { return max_z - min_z + 1; }
};
Bounds bounds_of(const std::vector<Cell>& cells);

/// Checks a list of cells for use as an ensemble: non-empty, coordinates in range, no duplicates and,
/// when `require_connected`, face-connected. Returns an empty string when fine, else what is wrong and
/// where (the offending list indices). O(N log N).
std::string validate_cells(const std::vector<Cell>& cells, bool require_connected = true);

/// A set of distinct cubes with O(1) "which cube is at this cell" (a dense occupancy window over the
/// bounding box plus a margin, regrown when a cube leaves it) and per-cube face neighbours, updated in
/// O(degree) when one cube moves. Cube indices never change. The window has depth 1 (the plane z = 0)
/// until a cube is off that plane; from then on it has a margin in z too.
class Ensemble {
 public:
  /// Throws std::invalid_argument with validate_cells' message (connectivity is not required here).
  explicit Ensemble(const std::vector<Cell>& cells);

  int size() const { return int(positions_.size()); }
  const std::vector<Cell>& positions() const { return positions_; }
  Cell position(int cube) const { return positions_[cube]; }

  /// Index of the cube at `cell`, or kNoCube.
  int cube_at(Cell cell) const {
    const int gx = cell.x - origin_.x, gy = cell.y - origin_.y, gz = cell.z - origin_.z;
    // One branch for the three range checks (this is the legal mask's innermost lookup).
    if ((unsigned(gx) >= unsigned(width_)) | (unsigned(gy) >= unsigned(height_)) | (unsigned(gz) >= unsigned(depth_)))
      return kNoCube;
    return grid_[(std::size_t(gz) * height_ + gy) * width_ + gx];
  }
  /// The cube across face `face` (graph::Face) of `cube`, or kNoCube.
  int neighbour(int cube, int face) const { return neighbours_[cube][face]; }
  const std::array<int, kNumFaces>& neighbours(int cube) const { return neighbours_[cube]; }
  int degree(int cube) const;
  /// Whether a cube has ever been off the plane z = 0 (then the ensemble is 3D).
  bool spans_depth() const { return spans_depth_; }
  /// The faces that can hold a neighbour: 4 (E, N, W, S) until the ensemble spans depth, then 6.
  int num_faces() const { return spans_depth_ ? kNumFaces : 4; }

  /// Moves `cube` to the empty cell `to`, updating occupancy and the face edges of the old and new
  /// neighbours. Throws std::invalid_argument if `to` is occupied.
  void move(int cube, Cell to);

  Bounds bounds() const { return bounds_of(positions_); }

 private:
  void rebuild_grid(Bounds around);
  void link(int cube);
  void unlink(int cube);
  std::size_t grid_index(Cell c) const {
    return (std::size_t(c.z - origin_.z) * height_ + (c.y - origin_.y)) * width_ + (c.x - origin_.x);
  }

  std::vector<Cell> positions_;
  std::vector<std::array<int, kNumFaces>> neighbours_;
  Cell origin_;
  int width_ = 0, height_ = 0, depth_ = 0;
  bool spans_depth_ = false;
  std::vector<int> grid_;
};

}  // namespace cubeswarm::graph
