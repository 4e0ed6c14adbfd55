#pragma once
// An independent, deliberately naive transcription of SPEC §2 for tests: the table as cell numbers
// looked up one by one in a set, and connectivity by breadth-first search without the moved cube.
#include <algorithm>
#include <optional>
#include <set>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::testing {

struct ReferenceRow {
  int row, direction;
  std::vector<int> occupied, empty;
  graph::Cell displacement;
};

inline const std::vector<ReferenceRow>& reference_rows() {  // SPEC §2 in order of trial, ccw then cw
  static const std::vector<ReferenceRow> rows = {
      {0, 0, {7, 8}, {12, 16, 17}, {1, 0}},           {1, 0, {6, 11}, {7, 8, 12}, {0, 1}},
      {2, 0, {15, 16}, {6, 7, 11}, {-1, 0}},          {3, 0, {12, 17}, {11, 15, 16}, {0, -1}},
      {8, 0, {16}, {14, 15, 10, 11, 6, 7}, {-1, -1}}, {9, 0, {7}, {8, 9, 12, 13, 16, 17}, {1, 1}},
      {10, 0, {11}, {12, 6, 7, 8, 1, 2}, {-1, 1}},    {11, 0, {12}, {11, 15, 16, 17, 21, 22}, {1, -1}},
      {4, 1, {6, 7}, {11, 15, 16}, {-1, 0}},          {5, 1, {11, 15}, {12, 16, 17}, {0, -1}},
      {6, 1, {16, 17}, {7, 8, 12}, {1, 0}},           {7, 1, {8, 12}, {6, 7, 11}, {0, 1}},
      {12, 1, {12}, {11, 6, 7, 8, 2, 3}, {1, 1}},     {13, 1, {11}, {12, 15, 16, 17, 20, 21}, {-1, -1}},
      {14, 1, {16}, {17, 18, 12, 13, 7, 8}, {1, -1}}, {15, 1, {7}, {5, 6, 10, 11, 15, 16}, {-1, 1}},
  };
  return rows;
}

/// Offset of surrounding cell k, counted by walking the 5×5 grid as SPEC §2 draws it.
inline graph::Cell reference_offset(int k) {
  int n = 0;
  for (int dy = 2; dy >= -2; --dy)
    for (int dx = -2; dx <= 2; ++dx) {
      if (dx == 0 && dy == 0) continue;
      if (n++ == k) return {dx, dy};
    }
  return {0, 0};
}

/// Do the other cells stay connected without `removed`, searching only cells within Chebyshev
/// `radius` of it (radius < 0: everywhere), between its face neighbours?
inline bool reference_connected_without(const std::vector<graph::Cell>& cells, graph::Cell removed, int radius) {
  const std::set<graph::Cell> all(cells.begin(), cells.end());
  std::vector<graph::Cell> faces;
  for (graph::Cell d : graph::kFaceOffsets)
    if (all.count(removed + d)) faces.push_back(removed + d);
  if (faces.size() <= 1) return true;
  std::set<graph::Cell> seen{faces[0]};
  std::vector<graph::Cell> queue{faces[0]};
  while (!queue.empty()) {
    const graph::Cell c = queue.back();
    queue.pop_back();
    for (graph::Cell d : graph::kFaceOffsets) {
      const graph::Cell v = c + d;
      if (v == removed || !all.count(v) || seen.count(v)) continue;
      if (radius >= 0 && graph::chebyshev(v, removed) > radius) continue;
      seen.insert(v);
      queue.push_back(v);
    }
  }
  return std::all_of(faces.begin(), faces.end(), [&](graph::Cell f) { return seen.count(f) > 0; });
}

/// The destination of cube `cube` moving in `direction`, or nullopt (radius < 0: global check).
inline std::optional<graph::Cell> reference_move(const std::vector<graph::Cell>& cells, int cube, int direction,
                                                 int radius) {
  const std::set<graph::Cell> all(cells.begin(), cells.end());
  const graph::Cell c = cells[cube];
  if (!reference_connected_without(cells, c, radius)) return std::nullopt;
  for (const ReferenceRow& r : reference_rows()) {
    if (r.direction != direction) continue;
    const bool fits =
        std::all_of(r.occupied.begin(), r.occupied.end(), [&](int k) { return all.count(c + reference_offset(k)); }) &&
        std::none_of(r.empty.begin(), r.empty.end(), [&](int k) { return all.count(c + reference_offset(k)); });
    if (fits) return c + r.displacement;
  }
  return std::nullopt;
}

}  // namespace cubeswarm::testing
