#include "graph/ensemble.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace cubeswarm::graph {
namespace {

// The occupancy window is dense; refuse sets so sparse that it would not fit comfortably in memory.
constexpr long long kMaxGridCells = 1LL << 26;
constexpr int kMinMargin = 4;

std::string cell_text(Cell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + (c.z != 0 ? ", " + std::to_string(c.z) : "") + ")";
}

}  // namespace

Bounds bounds_of(const std::vector<Cell>& cells) {
  Bounds b;
  if (cells.empty()) return b;
  b = {cells[0].x, cells[0].y, cells[0].x, cells[0].y, cells[0].z, cells[0].z};
  for (Cell c : cells) {
    b.min_x = std::min(b.min_x, c.x);
    b.max_x = std::max(b.max_x, c.x);
    b.min_y = std::min(b.min_y, c.y);
    b.max_y = std::max(b.max_y, c.y);
    b.min_z = std::min(b.min_z, c.z);
    b.max_z = std::max(b.max_z, c.z);
  }
  return b;
}

std::string validate_cells(const std::vector<Cell>& cells, bool require_connected) {
  if (cells.empty()) return "empty ensemble: at least one cell is needed";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell c = cells[i];
    if (std::abs(c.x) > kMaxCoordinate || std::abs(c.y) > kMaxCoordinate || std::abs(c.z) > kMaxCoordinate)
      return "coordinate out of range at index " + std::to_string(i) + ": " + cell_text(c) +
             " (|x|, |y|, |z| must be at most " + std::to_string(kMaxCoordinate) + ")";
  }
  std::vector<int> order(cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return cells[a] < cells[b] || (cells[a] == cells[b] && a < b);
  });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (cells[order[k]] == cells[order[k - 1]])
      return "duplicate cell " + cell_text(cells[order[k]]) + " at indices " + std::to_string(order[k - 1]) +
             " and " + std::to_string(order[k]);
  if (!require_connected) return {};

  // Breadth-first search from cube 0, neighbours found by binary search in the sorted order.
  auto find = [&](Cell c) -> int {
    auto it = std::lower_bound(order.begin(), order.end(), c, [&](int a, Cell v) { return cells[a] < v; });
    return (it != order.end() && cells[*it] == c) ? *it : kNoCube;
  };
  std::vector<char> seen(cells.size(), 0);
  std::vector<int> queue{0};
  seen[0] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head)
    for (Cell d : kFaceOffsets) {
      const int n = find(cells[queue[head]] + d);
      if (n != kNoCube && !seen[n]) {
        seen[n] = 1;
        queue.push_back(n);
      }
    }
  if (queue.size() != cells.size()) {
    const int lost = int(std::find(seen.begin(), seen.end(), 0) - seen.begin());
    return "disconnected ensemble: cube " + std::to_string(lost) + " at " + cell_text(cells[lost]) +
           " is not face-connected to cube 0 (" + std::to_string(cells.size() - queue.size()) + " of " +
           std::to_string(cells.size()) + " cubes unreachable)";
  }
  return {};
}

Ensemble::Ensemble(const std::vector<Cell>& cells) : positions_(cells), neighbours_(cells.size()) {
  if (std::string err = validate_cells(cells, false); !err.empty()) throw std::invalid_argument(err);
  const Bounds b = bounds_of(cells);
  if (1LL * b.width() * b.height() * b.depth() > kMaxGridCells)
    throw std::invalid_argument("cells span " + std::to_string(b.width()) + " x " + std::to_string(b.height()) +
                                " x " + std::to_string(b.depth()) +
                                " grid cells, more than the occupancy grid allows (" +
                                std::to_string(kMaxGridCells) + ")");
  spans_depth_ = b.min_z != 0 || b.max_z != 0;
  rebuild_grid(b);
}

int Ensemble::degree(int cube) const {
  int d = 0;
  for (int n : neighbours_[cube]) d += n != kNoCube;
  return d;
}

void Ensemble::rebuild_grid(Bounds b) {
  // A margin proportional to each side keeps regrowth amortised O(1) per move.
  const int margin_x = std::max(kMinMargin, b.width() / 4), margin_y = std::max(kMinMargin, b.height() / 4);
  const int margin_z = spans_depth_ ? std::max(kMinMargin, b.depth() / 4) : 0;
  origin_ = {b.min_x - margin_x, b.min_y - margin_y, b.min_z - margin_z};
  width_ = b.width() + 2 * margin_x;
  height_ = b.height() + 2 * margin_y;
  depth_ = b.depth() + 2 * margin_z;
  grid_.assign(std::size_t(width_) * height_ * depth_, kNoCube);
  for (int i = 0; i < size(); ++i) grid_[grid_index(positions_[i])] = i;
  for (int i = 0; i < size(); ++i)
    for (int f = 0; f < kNumFaces; ++f) neighbours_[i][f] = f < num_faces() ? cube_at(positions_[i] + kFaceOffsets[f]) : kNoCube;
}

void Ensemble::unlink(int cube) {
  for (int f = 0; f < num_faces(); ++f) {
    const int n = neighbours_[cube][f];
    if (n != kNoCube) neighbours_[n][opposite_face(f)] = kNoCube;
    neighbours_[cube][f] = kNoCube;
  }
  grid_[grid_index(positions_[cube])] = kNoCube;
}

void Ensemble::link(int cube) {
  grid_[grid_index(positions_[cube])] = cube;
  for (int f = 0; f < num_faces(); ++f) {
    const int n = cube_at(positions_[cube] + kFaceOffsets[f]);
    neighbours_[cube][f] = n;
    if (n != kNoCube) neighbours_[n][opposite_face(f)] = cube;
  }
}

void Ensemble::move(int cube, Cell to) {
  if (cube_at(to) != kNoCube)
    throw std::invalid_argument("cannot move cube " + std::to_string(cube) + " to occupied cell " + cell_text(to));
  unlink(cube);
  positions_[cube] = to;
  const int gx = to.x - origin_.x, gy = to.y - origin_.y, gz = to.z - origin_.z;
  if (unsigned(gx) >= unsigned(width_) || unsigned(gy) >= unsigned(height_) || unsigned(gz) >= unsigned(depth_)) {
    // Left the window: regrow (with a margin in z from the first move off the plane z = 0).
    spans_depth_ |= to.z != 0;
    rebuild_grid(bounds());
    return;
  }
  link(cube);
}

}  // namespace cubeswarm::graph
