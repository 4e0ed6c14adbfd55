#pragma once
// Overlap with the target (SPEC §3): the largest number of cubes that coincide with the target over
// all symmetries of the lattice (the square's 8; the cube's 48 on the cubic lattice) and all
// translations of the target.
//
// OverlapTracker keeps, for every placement (symmetry s, translation t) that can cover a cube, the
// number of cubes it covers, in one dense window of translations per symmetry, plus a histogram of
// those counts so the maximum is known at once. A cube leaving or entering a cell changes the counts of
// the G·T placements covering that cell (G symmetries), so a move costs O(T) (T = target size),
// independent of the grid area. The window grows (copying counts, amortised by a proportional margin) when cubes wander.
#include <cstdint>
#include <vector>

#include "graph/cell.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::env {

/// Target cell q is placed at lattice.apply(symmetry, q) + translation.
struct Placement {
  int symmetry = 0;
  graph::Cell translation;
};

class OverlapTracker {
 public:
  explicit OverlapTracker(std::vector<graph::Cell> target_cells, const graph::Lattice& lattice = graph::Lattice::square());

  /// Counts from scratch for `cells`: O(G·T·N) plus the window volume.
  void reset(const std::vector<graph::Cell>& cells);
  /// One cube moved from `from` (occupied before) to `to`: O(T) amortised.
  void move(graph::Cell from, graph::Cell to);

  /// The overlap: the largest count over all placements (0 for an empty ensemble).
  int value() const { return max_count_; }
  /// A placement reaching value(): O(window volume).
  Placement best_placement() const;
  const std::vector<graph::Cell>& target_cells() const { return target_; }
  /// Cells of the count windows of all symmetries together (memory; bounded by the ensemble's extent).
  std::size_t window_cells() const;

 private:
  // Counts for one symmetry: count[((t.z - origin.z) * height + (t.y - origin.y)) * width + (t.x - origin.x)]
  // (depth 1 on the square lattice).
  struct Window {
    std::vector<graph::Cell> cells;      // the target under this symmetry
    graph::Cell low, high;               // bounding box of `cells`
    graph::Cell origin;                  // lowest translation in the window
    int width = 0, height = 0, depth = 0;
    std::vector<std::int32_t> count;
    std::vector<std::int64_t> flat;      // flat index offset of each target cell in the window
    std::int64_t index(graph::Cell t) const {
      return (std::int64_t(t.z - origin.z) * height + (t.y - origin.y)) * width + (t.x - origin.x);
    }
    graph::Cell translation(std::size_t i) const {
      return {origin.x + int(i % width), origin.y + int(i / width % height), origin.z + int(i / width / height)};
    }
  };
  void fit_window(Window& window, graph::Cell low_translation, graph::Cell high_translation, bool keep_counts);
  void add(graph::Cell cell, int delta);
  void raise(std::int32_t& count);
  void lower(std::int32_t& count);

  std::vector<graph::Cell> target_;
  bool three_d_;
  std::vector<Window> windows_;
  std::vector<std::int64_t> histogram_;  // histogram_[k] = number of placements covering k >= 1 cubes
  int max_count_ = 0;
};

/// One-shot overlap of `cells` with `target_cells` (via OverlapTracker).
int overlap(const std::vector<graph::Cell>& cells, const std::vector<graph::Cell>& target_cells,
            const graph::Lattice& lattice = graph::Lattice::square());

/// Reference implementation for tests: every symmetry, every translation in the bounding range, every
/// target cell looked up in a set. O(G · volume · T).
int overlap_brute_force(const std::vector<graph::Cell>& cells, const std::vector<graph::Cell>& target_cells,
                        const graph::Lattice& lattice = graph::Lattice::square());

}  // namespace cubeswarm::env
