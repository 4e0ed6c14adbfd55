#include "env/lower_bound.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace cubeswarm::env {
namespace {

using graph::Cell;

// f(t) = Σ_k |d_k − t| over sorted d, with prefix sums: convex, smallest at the median.
class AbsoluteSum {
 public:
  explicit AbsoluteSum(std::vector<long long> d) : d_(std::move(d)), prefix_(d_.size() + 1, 0) {
    std::sort(d_.begin(), d_.end());
    for (std::size_t k = 0; k < d_.size(); ++k) prefix_[k + 1] = prefix_[k] + d_[k];
  }
  long long median() const { return d_[d_.size() / 2]; }
  long long at(long long t) const {
    const long long below = std::lower_bound(d_.begin(), d_.end(), t) - d_.begin();
    const long long n = (long long)d_.size();
    return t * below - prefix_[below] + (prefix_[n] - prefix_[below]) - t * (n - below);
  }
  // The integer interval {t : f(t) < limit} (convexity: an interval around the median), or lo > hi.
  std::pair<long long, long long> below(long long limit) const {
    const long long m = median();
    if (at(m) >= limit) return {1, 0};
    // f grows by n per unit beyond the range of d, so the interval lies within this reach of m.
    const long long reach = (d_.back() - d_.front()) + limit / (long long)d_.size() + 1;
    long long lo = m - reach, hi = m;  // f(lo) >= limit > f(hi): smallest t with f(t) < limit
    while (hi - lo > 1) (at((lo + hi) / 2) < limit ? hi : lo) = (lo + hi) / 2;
    const long long first = hi;
    lo = m, hi = m + reach;  // f(lo) < limit <= f(hi): largest t with f(t) < limit
    while (hi - lo > 1) (at((lo + hi) / 2) < limit ? lo : hi) = (lo + hi) / 2;
    return {first, lo};
  }

 private:
  std::vector<long long> d_, prefix_;
};

// The sorted-coordinate differences x_(k) − px_(k) (axis 0) or y (axis 1) of cubes and placed cells.
std::vector<long long> sorted_differences(const std::vector<Cell>& cells, const std::vector<Cell>& placed, int axis) {
  std::vector<long long> a, b;
  for (Cell c : cells) a.push_back(axis == 0 ? c.x : c.y);
  for (Cell c : placed) b.push_back(axis == 0 ? c.x : c.y);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  for (std::size_t k = 0; k < a.size(); ++k) a[k] -= b[k];
  return a;
}

struct Candidate {
  long long cheap;
  int symmetry;
  Cell translation;
};

}  // namespace

MoveLowerBound::MoveLowerBound(std::vector<Cell> target_cells, int max_assignment_cubes)
    : target_(std::move(target_cells)), max_assignment_cubes_(max_assignment_cubes) {
  if (target_.empty()) throw std::invalid_argument("lower bound: empty target");
}

std::vector<Cell> MoveLowerBound::placed_cells(const Placement& placement) const {
  std::vector<Cell> placed;
  placed.reserve(target_.size());
  for (Cell q : target_) placed.push_back(graph::apply_symmetry(placement.symmetry, q) + placement.translation);
  return placed;
}

std::int64_t MoveLowerBound::assignment_cost(const std::vector<Cell>& cells, const Placement& placement,
                                             std::vector<int>* cube_to_cell) {
  const int n = int(cells.size());
  const std::vector<Cell> placed = placed_cells(placement);
  cost_.resize(std::size_t(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cost_[std::size_t(i) * n + j] = graph::chebyshev(cells[i], placed[j]);
  const std::int64_t total = assignment_.solve(cost_, n);
  if (cube_to_cell) *cube_to_cell = assignment_.row_to_column();
  return total;
}

MoveBound MoveLowerBound::search(const std::vector<Cell>& cells, int only_symmetry) {
  const int n = int(cells.size());
  if (n != int(target_.size()))
    throw std::invalid_argument("lower bound: " + std::to_string(n) + " cubes, but the target has " +
                                std::to_string(target_.size()));
  const bool exact = n <= max_assignment_cubes_;
  std::vector<std::vector<Cell>> oriented;  // the target under each symmetry, untranslated
  std::vector<AbsoluteSum> along_x, along_y;
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    oriented.push_back(placed_cells({s, {0, 0}}));
    along_x.emplace_back(sorted_differences(cells, oriented[s], 0));
    along_y.emplace_back(sorted_differences(cells, oriented[s], 1));
  }

  // A first placement: the symmetry whose separable bound is smallest, at the median translations.
  auto allowed = [&](int s) { return only_symmetry < 0 || s == only_symmetry; };
  auto separable = [&](int k) {
    return std::max(along_x[k].at(along_x[k].median()), along_y[k].at(along_y[k].median()));
  };
  int first = only_symmetry < 0 ? 0 : only_symmetry;
  for (int s = 0; s < graph::kNumSymmetries; ++s)
    if (allowed(s) && separable(s) < separable(first)) first = s;
  MoveBound result;
  result.exact_assignment = exact;
  result.placement = {first, {int(along_x[first].median()), int(along_y[first].median())}};
  long long best;
  if (exact) {
    best = assignment_cost(cells, result.placement);
    result.placements_assigned = 1;
  } else {
    const std::vector<Cell> placed = placed_cells(result.placement);
    const std::unordered_set<Cell, graph::CellHash> on(placed.begin(), placed.end());
    const long long covered = std::count_if(cells.begin(), cells.end(), [&](Cell c) { return on.count(c) > 0; });
    best = std::max({along_x[first].at(result.placement.translation.x),
                     along_y[first].at(result.placement.translation.y), (long long)n - covered});
  }

  // Every placement whose cheap bound is below `best`, by symmetry: counts |start ∩ P| over the box of
  // translations where Lx < best and Ly < best.
  std::vector<Candidate> candidates;
  std::vector<std::int32_t> count;
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    if (!allowed(s)) continue;
    const auto [x0, x1] = along_x[s].below(best);
    const auto [y0, y1] = along_y[s].below(best);
    if (x0 > x1 || y0 > y1) continue;
    const long long width = x1 - x0 + 1, height = y1 - y0 + 1;
    count.assign(std::size_t(width * height), 0);
    for (Cell c : cells)
      for (Cell q : oriented[s]) {
        const long long tx = c.x - q.x - x0, ty = c.y - q.y - y0;
        if (tx >= 0 && tx < width && ty >= 0 && ty < height) ++count[std::size_t(ty * width + tx)];
      }
    std::vector<long long> lx(width), ly(height);
    for (long long k = 0; k < width; ++k) lx[k] = along_x[s].at(x0 + k);
    for (long long k = 0; k < height; ++k) ly[k] = along_y[s].at(y0 + k);
    for (long long ty = 0; ty < height; ++ty)
      for (long long tx = 0; tx < width; ++tx) {
        const long long cheap = std::max({lx[tx], ly[ty], (long long)n - count[std::size_t(ty * width + tx)]});
        if (cheap >= best) continue;
        const Cell translation{int(x0 + tx), int(y0 + ty)};
        if (exact) {
          candidates.push_back({cheap, s, translation});
        } else {
          best = cheap;
          result.placement = {s, translation};
        }
      }
  }
  if (exact) {
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.cheap < b.cheap; });
    for (const Candidate& c : candidates) {
      if (c.cheap >= best) break;
      const Placement placement{c.symmetry, c.translation};
      const long long cost = assignment_cost(cells, placement);
      ++result.placements_assigned;
      if (cost < best) best = cost, result.placement = placement;
    }
  }
  result.moves = int(best);
  return result;
}

}  // namespace cubeswarm::env
