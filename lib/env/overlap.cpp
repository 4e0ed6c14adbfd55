#include "env/overlap.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "graph/ensemble.hpp"

namespace cubeswarm::env {

OverlapTracker::OverlapTracker(std::vector<graph::Cell> target_cells) : target_(std::move(target_cells)) {
  if (target_.empty()) throw std::invalid_argument("overlap: empty target");
  planes_.resize(graph::kNumSymmetries);
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    Plane& p = planes_[s];
    for (graph::Cell q : target_) p.cells.push_back(graph::apply_symmetry(s, q));
    const graph::Bounds b = graph::bounds_of(p.cells);
    p.low = {b.min_x, b.min_y};
    p.high = {b.max_x, b.max_y};
  }
  histogram_.assign(target_.size() + 1, 0);
}

void OverlapTracker::fit_window(Plane& p, graph::Cell lo, graph::Cell hi, bool keep_counts) {
  if (keep_counts && p.width > 0) {
    const graph::Cell old_hi = {p.origin.x + p.width - 1, p.origin.y + p.height - 1};
    if (lo.x >= p.origin.x && lo.y >= p.origin.y && hi.x <= old_hi.x && hi.y <= old_hi.y) return;
    // Keep only the translations that still cover a cube, so that the window follows an ensemble that
    // crawls away instead of growing over all the ground it has covered.
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        if (p.count[std::size_t(y) * p.width + x] != 0) {
          lo = {std::min(lo.x, p.origin.x + x), std::min(lo.y, p.origin.y + y)};
          hi = {std::max(hi.x, p.origin.x + x), std::max(hi.y, p.origin.y + y)};
        }
  }
  // A margin proportional to the extent keeps regrowth amortised O(1) per move.
  const int margin_x = std::max(4, (hi.x - lo.x + 1) / 4), margin_y = std::max(4, (hi.y - lo.y + 1) / 4);
  const graph::Cell origin = {lo.x - margin_x, lo.y - margin_y};
  const int width = hi.x - lo.x + 1 + 2 * margin_x, height = hi.y - lo.y + 1 + 2 * margin_y;
  std::vector<std::int32_t> count(std::size_t(width) * height, 0);
  if (keep_counts)
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        if (const std::int32_t c = p.count[std::size_t(y) * p.width + x])
          count[std::size_t(y + p.origin.y - origin.y) * width + (x + p.origin.x - origin.x)] = c;
  p.origin = origin;
  p.width = width;
  p.height = height;
  p.count = std::move(count);
  p.flat.resize(p.cells.size());
  for (std::size_t k = 0; k < p.cells.size(); ++k) p.flat[k] = std::int64_t(p.cells[k].y) * width + p.cells[k].x;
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
  for (Plane& p : planes_) {
    // Placements covering `cell` have translations cell - q for q in p.cells.
    if (delta > 0) fit_window(p, cell - p.high, cell - p.low, true);
    const std::int64_t base = std::int64_t(cell.y - p.origin.y) * p.width + (cell.x - p.origin.x);
    std::int32_t* count = p.count.data();
    if (delta > 0)
      for (std::int64_t f : p.flat) raise(count[base - f]);
    else
      for (std::int64_t f : p.flat) lower(count[base - f]);
  }
}

void OverlapTracker::reset(const std::vector<graph::Cell>& cells) {
  std::fill(histogram_.begin(), histogram_.end(), 0);
  max_count_ = 0;
  const graph::Bounds b = graph::bounds_of(cells);
  for (Plane& p : planes_)
    fit_window(p, graph::Cell{b.min_x, b.min_y} - p.high, graph::Cell{b.max_x, b.max_y} - p.low, false);
  for (graph::Cell c : cells) add(c, +1);
}

void OverlapTracker::move(graph::Cell from, graph::Cell to) {
  add(from, -1);
  add(to, +1);
}

std::size_t OverlapTracker::window_cells() const {
  std::size_t cells = 0;
  for (const Plane& p : planes_) cells += p.count.size();
  return cells;
}

Placement OverlapTracker::best_placement() const {
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    const Plane& p = planes_[s];
    for (std::size_t i = 0; i < p.count.size(); ++i)
      if (p.count[i] == max_count_)
        return {s, {p.origin.x + int(i % p.width), p.origin.y + int(i / p.width)}};
  }
  return {0, {0, 0}};
}

int overlap(const std::vector<graph::Cell>& cells, const std::vector<graph::Cell>& target_cells) {
  OverlapTracker tracker(target_cells);
  tracker.reset(cells);
  return tracker.value();
}

int overlap_brute_force(const std::vector<graph::Cell>& cells, const std::vector<graph::Cell>& target_cells) {
  const std::set<graph::Cell> occupied(cells.begin(), cells.end());
  const graph::Bounds b = graph::bounds_of(cells);
  int best = 0;
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    std::vector<graph::Cell> placed;
    for (graph::Cell q : target_cells) placed.push_back(graph::apply_symmetry(s, q));
    const graph::Bounds t = graph::bounds_of(placed);
    for (int ty = b.min_y - t.max_y; ty <= b.max_y - t.min_y; ++ty)
      for (int tx = b.min_x - t.max_x; tx <= b.max_x - t.min_x; ++tx) {
        int covered = 0;
        for (graph::Cell q : placed) covered += int(occupied.count(q + graph::Cell{tx, ty}));
        best = std::max(best, covered);
      }
  }
  return best;
}

}  // namespace cubeswarm::env
