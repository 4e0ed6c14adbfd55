#include "env/overlap.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

graph::Cell low_corner(const graph::Bounds& b) { return {b.min_x, b.min_y, b.min_z}; }
graph::Cell high_corner(const graph::Bounds& b) { return {b.max_x, b.max_y, b.max_z}; }

}  // namespace

OverlapTracker::OverlapTracker(std::vector<graph::Cell> target_cells, const graph::Lattice& lattice)
    : target_(std::move(target_cells)), three_d_(lattice.dimension() == 3) {
  if (target_.empty()) throw std::invalid_argument("overlap: empty target");
  windows_.resize(lattice.num_symmetries());
  for (int s = 0; s < lattice.num_symmetries(); ++s) {
    Window& w = windows_[s];
    for (graph::Cell q : target_) w.cells.push_back(lattice.apply(s, q));
    const graph::Bounds b = graph::bounds_of(w.cells);
    w.low = low_corner(b);
    w.high = high_corner(b);
  }
  histogram_.assign(target_.size() + 1, 0);
}

void OverlapTracker::fit_window(Window& w, graph::Cell lo, graph::Cell hi, bool keep_counts) {
  if (keep_counts && w.width > 0) {
    const graph::Cell old_hi = w.origin + graph::Cell{w.width - 1, w.height - 1, w.depth - 1};
    if (lo.x >= w.origin.x && lo.y >= w.origin.y && lo.z >= w.origin.z && hi.x <= old_hi.x && hi.y <= old_hi.y &&
        hi.z <= old_hi.z)
      return;
    // Keep only the translations that still cover a cube, so that the window follows an ensemble that
    // crawls away instead of growing over all the ground it has covered.
    for (std::size_t i = 0; i < w.count.size(); ++i)
      if (w.count[i] != 0) {
        const graph::Cell t = w.translation(i);
        lo = {std::min(lo.x, t.x), std::min(lo.y, t.y), std::min(lo.z, t.z)};
        hi = {std::max(hi.x, t.x), std::max(hi.y, t.y), std::max(hi.z, t.z)};
      }
  }
  // A margin proportional to the extent keeps regrowth amortised O(1) per move (none across the square
  // lattice's single plane).
  const int margin_x = std::max(4, (hi.x - lo.x + 1) / 4), margin_y = std::max(4, (hi.y - lo.y + 1) / 4);
  const int margin_z = three_d_ ? std::max(4, (hi.z - lo.z + 1) / 4) : 0;
  Window grown;  // the new extent; the target cells stay in w
  grown.origin = {lo.x - margin_x, lo.y - margin_y, lo.z - margin_z};
  grown.width = hi.x - lo.x + 1 + 2 * margin_x;
  grown.height = hi.y - lo.y + 1 + 2 * margin_y;
  grown.depth = hi.z - lo.z + 1 + 2 * margin_z;
  grown.count.assign(std::size_t(grown.width) * grown.height * grown.depth, 0);
  if (keep_counts)
    for (std::size_t i = 0; i < w.count.size(); ++i)
      if (const std::int32_t c = w.count[i]) grown.count[std::size_t(grown.index(w.translation(i)))] = c;
  w.origin = grown.origin;
  w.width = grown.width;
  w.height = grown.height;
  w.depth = grown.depth;
  w.count = std::move(grown.count);
  w.flat.resize(w.cells.size());
  for (std::size_t k = 0; k < w.cells.size(); ++k) {
    const graph::Cell q = w.cells[k];
    w.flat[k] = (std::int64_t(q.z) * w.height + q.y) * w.width + q.x;
  }
}

void OverlapTracker::raise(std::int32_t& count) {
  if (count > 0) --histogram_[count];
  ++count;
  ++histogram_[count];
  if (count > max_count_) max_count_ = count;
}

void OverlapTracker::lower(std::int32_t& count) {
  --histogram_[count];
  if (count == max_count_ && histogram_[count] == 0) --max_count_;
  --count;
  if (count > 0) ++histogram_[count];
}

void OverlapTracker::add(graph::Cell cell, int delta) {
  for (Window& w : windows_) {
    // Placements covering `cell` have translations cell - q for q in w.cells.
    if (delta > 0) fit_window(w, cell - w.high, cell - w.low, true);
    const std::int64_t base = w.index(cell);
    std::int32_t* count = w.count.data();
    if (delta > 0)
      for (std::int64_t f : w.flat) raise(count[base - f]);
    else
      for (std::int64_t f : w.flat) lower(count[base - f]);
  }
}

void OverlapTracker::reset(const std::vector<graph::Cell>& cells) {
  std::fill(histogram_.begin(), histogram_.end(), 0);
  max_count_ = 0;
  const graph::Bounds b = graph::bounds_of(cells);
  for (Window& w : windows_) fit_window(w, low_corner(b) - w.high, high_corner(b) - w.low, false);
  for (graph::Cell c : cells) add(c, +1);
}

void OverlapTracker::move(graph::Cell from, graph::Cell to) {
  add(from, -1);
  add(to, +1);
}

std::size_t OverlapTracker::window_cells() const {
  std::size_t cells = 0;
  for (const Window& w : windows_) cells += w.count.size();
  return cells;
}

Placement OverlapTracker::best_placement() const {
  for (int s = 0; s < int(windows_.size()); ++s) {
    const Window& w = windows_[s];
    for (std::size_t i = 0; i < w.count.size(); ++i)
      if (w.count[i] == max_count_) return {s, w.translation(i)};
  }
  return {0, {0, 0}};
}

int overlap(const std::vector<graph::Cell>& cells, const std::vector<graph::Cell>& target_cells,
            const graph::Lattice& lattice) {
  OverlapTracker tracker(target_cells, lattice);
  tracker.reset(cells);
  return tracker.value();
}

int overlap_brute_force(const std::vector<graph::Cell>& cells, const std::vector<graph::Cell>& target_cells,
                        const graph::Lattice& lattice) {
  const std::set<graph::Cell> occupied(cells.begin(), cells.end());
  const graph::Bounds b = graph::bounds_of(cells);
  int best = 0;
  for (int s = 0; s < lattice.num_symmetries(); ++s) {
    std::vector<graph::Cell> placed;
    for (graph::Cell q : target_cells) placed.push_back(lattice.apply(s, q));
    const graph::Bounds t = graph::bounds_of(placed);
    for (int tz = b.min_z - t.max_z; tz <= b.max_z - t.min_z; ++tz)
      for (int ty = b.min_y - t.max_y; ty <= b.max_y - t.min_y; ++ty)
        for (int tx = b.min_x - t.max_x; tx <= b.max_x - t.min_x; ++tx) {
          int covered = 0;
          for (graph::Cell q : placed) covered += int(occupied.count(q + graph::Cell{tx, ty, tz}));
          best = std::max(best, covered);
        }
  }
  return best;
}

}  // namespace cubeswarm::env
