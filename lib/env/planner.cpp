#include "env/planner.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "env/overlap.hpp"
#include "env/random.hpp"
#include "graph/connectivity.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;
using CellSet = std::unordered_set<Cell, graph::CellHash>;

// A set of cells as a 64-bit hash, the XOR of its cells' hashes (so a move updates it in O(1)), for
// "never the same configuration twice".
std::uint64_t cell_hash(Cell c) { return mix64((std::uint64_t(std::uint32_t(c.x)) << 32) | std::uint32_t(c.y)); }
std::uint64_t set_hash(const std::vector<Cell>& cells) {
  std::uint64_t h = 0;
  for (Cell c : cells) h ^= cell_hash(c);
  return h;
}

// The occupied cells among the 8 around `cell`, not counting cube `absent`.
int enclosure(const graph::Ensemble& ensemble, Cell cell, int absent) {
  int count = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int there = ensemble.cube_at({cell.x + dx, cell.y + dy});
      count += (dx || dy) && there != graph::kNoCube && there != absent;
    }
  return count;
}

// A candidate walk of one cube and what it does to the placement.
struct Walk {
  int cube = -1;
  Cell to;
  int length = 0;
  int enclosure = 0;  // occupied cells around `to`
  int distance = 0;   // from `to` to the nearest empty cell of the placement
  int score = 0;      // in half units: 2·(empty cells of the placement added) + 3·(dead ones added)
  std::vector<Move> steps;
};

// Could a cube pivot into the empty cell `hole` now: some manoeuvre, first to fit at its start cell
// (empty, or held by the cube that would make it), ends there. Static: ignores whether a cube can get
// to that start cell and the connectivity condition.
bool enterable(const SwarmModel& swarm, const graph::Ensemble& ensemble, Cell hole) {
  for (int direction = 0; direction < swarm.actions_per_cube(); ++direction)
    for (const Manoeuvre& m : swarm.manoeuvres(direction)) {
      const Cell from = hole - m.displacement;
      if (swarm.first_fitting(surrounding_word_at(ensemble, from, ensemble.cube_at(from)), direction) == &m)
        return true;
    }
  return false;
}

// Every cell one cube reaches alone over the fixed rest, with the step that first reached it.
class SoloWalks {
 public:
  void explore(const SwarmModel& swarm, const graph::Ensemble& ensemble, int cube) {
    cube_ = cube;
    start_ = ensemble.position(cube);
    came_from_.clear();
    order_.assign(1, start_);
    came_from_[start_] = {start_, -1, 0};
    for (std::size_t next = 0; next < order_.size(); ++next) {
      const Cell at = order_[next];
      const std::uint32_t word = surrounding_word_at(ensemble, at, cube);
      for (int direction = 0; direction < swarm.actions_per_cube(); ++direction) {
        const Manoeuvre* m = swarm.first_fitting(word, direction);
        if (!m) continue;
        const Cell to = at + m->displacement;
        if (came_from_.emplace(to, Step{at, direction, came_from_[at].length + 1}).second) order_.push_back(to);
      }
    }
  }
  const std::vector<Cell>& reached() const { return order_; }  // in order of walk length
  int length(Cell cell) const { return came_from_.at(cell).length; }
  std::vector<Move> path(Cell to) const {
    std::vector<Move> steps;
    for (Cell at = to; at != start_;) {
      const Step& s = came_from_.at(at);
      steps.push_back({cube_, s.direction, s.from, at});
      at = s.from;
    }
    std::reverse(steps.begin(), steps.end());
    return steps;
  }

 private:
  struct Step {
    Cell from;
    int direction;
    int length;
  };
  int cube_ = -1;
  Cell start_;
  std::unordered_map<Cell, Step, graph::CellHash> came_from_;
  std::vector<Cell> order_;
};

// A plan without moves: reached (the start is the target already) or failed, and why.
Plan without_moves(bool reached, std::string failure = {}) {
  Plan plan;
  plan.reached = reached;
  plan.failure = std::move(failure);
  return plan;
}

}  // namespace

Planner::Planner(Target target, PlannerOptions options)
    : target_(std::move(target)), options_(options), bound_(target_.cells) {
  if (target_.swarm->lattice().dimension() != 2)
    throw std::invalid_argument("the planner and its lower bound handle the square lattice only, not swarm " +
                                target_.swarm->name());
}

void Planner::next_move_labels(const std::vector<Cell>& cells, const std::uint8_t* legal, std::uint8_t* out) {
  std::fill_n(out, target_.swarm->num_actions(target_.size()), std::uint8_t(0));
  std::string key(reinterpret_cast<const char*>(cells.data()), cells.size() * sizeof(Cell));
  auto known = next_move_memo_.find(key);
  if (known == next_move_memo_.end()) {
    const Plan p = plan(cells);
    const int action = p.reached && !p.moves.empty() ? action_of(p.moves.front().cube, p.moves.front().direction) : -1;
    if (next_move_memo_.size() >= (std::size_t(1) << 17)) next_move_memo_.clear();
    known = next_move_memo_.emplace(std::move(key), action).first;
  }
  if (known->second >= 0 && legal[known->second]) out[known->second] = 1;
}

Plan Planner::plan(const std::vector<Cell>& cells) {
  if (cells.size() != target_.cells.size())
    throw std::invalid_argument("planner: " + std::to_string(cells.size()) + " cubes, but target '" + target_.name +
                                "' has " + std::to_string(target_.size()));
  if (const std::string error = graph::validate_cells(cells, true); !error.empty())
    throw std::invalid_argument("planner: " + error);
  const long long max_moves = options_.max_moves > 0 ? options_.max_moves : 4LL * target_.max_steps;
  if (overlap(cells, target_.cells) == target_.size()) return without_moves(true);

  // The best placement of each symmetry, best first, without repeating a set of cells.
  std::vector<std::pair<int, Placement>> ranked;
  for (int s = 0; s < graph::kNumSymmetries; ++s) {
    const MoveBound b = bound_.best_with_symmetry(cells, s);
    ranked.push_back({b.moves, b.placement});
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Placement> placements;
  std::unordered_set<std::uint64_t> seen_sets;
  for (const auto& [moves, placement] : ranked)
    if (int(placements.size()) < options_.placements &&
        seen_sets.insert(set_hash(bound_.placed_cells(placement))).second)
      placements.push_back(placement);

  Plan best;
  best.failure = "no placement tried";
  int attempts = 0;
  // A direct plan much longer than the bound has lost its way (it walks cubes around dead cells): stop
  // it early and leave such starts to the detour over a line.
  const long long direct_limit = std::min(max_moves, 4LL * ranked[0].first + 8LL * target_.size());
  for (const Placement& placement : placements)
    for (Strategy strategy : {Strategy{false, false}, Strategy{true, false}, Strategy{false, true}}) {
      ++attempts;
      const long long limit = best.reached ? (long long)best.moves.size() - 1 : direct_limit;
      Plan p = plan_for(cells, placement, strategy, limit, false);
      if (p.reached && (!best.reached || p.moves.size() < best.moves.size())) best = std::move(p);
      else if (!best.reached && attempts == 1) best = std::move(p);
    }
  if (target_.size() <= options_.search_cubes) {
    ++attempts;
    const long long limit = best.reached ? (long long)best.moves.size() - 1 : max_moves;
    Plan p = search(cells, limit);
    if (p.reached && (!best.reached || p.moves.size() < best.moves.size())) best = std::move(p);
  }
  if (!best.reached && options_.detour) {
    ++attempts;
    Plan p = via_line(cells, ranked[0].second, max_moves);
    if (p.reached) best = std::move(p);
    else best.failure += "; via a line: " + p.failure;
  }
  best.attempts = attempts;
  return best;
}

Plan Planner::via_line(const std::vector<Cell>& cells, const Placement& placement, long long max_moves) {
  // Both the start and the placed target are planned into one and the same line, and the target's plan
  // is appended backwards: every legal move has a legal inverse (env/solver.hpp). One side is planned
  // freely (the whole planner, any placement of the line); the other must then end on the very line the
  // first reached. First the target side free, then, if that fails, the start side.
  const int n = target_.size();
  PlannerOptions line_options = options_;
  line_options.search_cubes = 0;
  line_options.max_moves = max_moves;
  line_options.detour = false;  // one level: the line's own plans go direct
  Target line_shape = line_target(n);
  line_shape.swarm = target_.swarm;
  Planner liner(std::move(line_shape), line_options);
  const std::vector<Cell> placed = bound_.placed_cells(placement);
  auto end_of = [](const std::vector<Cell>& from, const Plan& p) {
    graph::Ensemble ensemble(from);
    for (const Move& m : p.moves) apply(ensemble, m);
    return ensemble.positions();
  };
  auto onto = [&](const std::vector<Cell>& from, const Placement& line) {
    Plan p;
    for (Strategy strategy : {Strategy{false, false}, Strategy{false, true}, Strategy{true, false}})
      if ((p = liner.plan_for(from, line, strategy, max_moves, true)).reached) break;
    return p;
  };
  Plan plan = without_moves(false, "no order tried"), unbuild;
  for (int order = 0; order < 2 && !plan.reached; ++order) {
    const std::vector<Cell>& free_side = order == 0 ? placed : cells;
    const Plan free_plan = liner.plan(free_side);
    if (!free_plan.reached) {
      plan.failure = std::string(order == 0 ? "the target" : "the start") + " into a line: " + free_plan.failure;
      continue;
    }
    const Placement line = liner.bound_(end_of(free_side, free_plan)).placement;  // bound 0: exactly it
    const Plan other = onto(order == 0 ? cells : placed, line);
    if (!other.reached) {
      plan.failure = std::string(order == 0 ? "the start" : "the target") + " onto that line: " + other.failure;
      continue;
    }
    plan = order == 0 ? other : free_plan;
    unbuild = order == 0 ? free_plan : other;
  }
  if (!plan.reached) return plan;
  graph::Ensemble ensemble(end_of(cells, plan));
  for (auto m = unbuild.moves.rbegin(); m != unbuild.moves.rend(); ++m) {
    const std::optional<Move> inverse = target_.swarm->move_back(ensemble, ensemble.cube_at(m->to), m->from);
    if (!inverse) return without_moves(false, "a move without a legal inverse");
    apply(ensemble, *inverse);
    plan.moves.push_back(*inverse);
  }
  plan.placement = placement;
  return plan;
}

Plan Planner::search(const std::vector<Cell>& cells, long long max_moves) {
  struct Node {
    std::vector<Cell> cells;
    int moves;
    int parent;
    Move move;
  };
  std::vector<Node> nodes{{cells, 0, -1, {}}};
  std::unordered_map<std::uint64_t, int> best_moves{{set_hash(normalised(cells)), 0}};
  using Entry = std::pair<double, int>;  // (f, node), smallest f first
  std::vector<Entry> open{{options_.search_weight * bound_(cells).moves, 0}};
  const auto later = [](const Entry& a, const Entry& b) { return a.first > b.first || (a.first == b.first && a.second > b.second); };
  LegalMoves legal(*target_.swarm);
  Plan plan;
  plan.failure = "search: no plan within " + std::to_string(options_.search_expansions) + " expansions";
  for (int expanded = 0; !open.empty() && expanded < options_.search_expansions;) {
    std::pop_heap(open.begin(), open.end(), later);
    const int id = open.back().second;
    open.pop_back();
    if (best_moves.at(set_hash(normalised(nodes[id].cells))) < nodes[id].moves) continue;  // stale
    if (overlap(nodes[id].cells, target_.cells) == target_.size()) {
      for (int at = id; nodes[at].parent >= 0; at = nodes[at].parent) plan.moves.push_back(nodes[at].move);
      std::reverse(plan.moves.begin(), plan.moves.end());
      plan.reached = true;
      plan.failure.clear();
      return plan;
    }
    ++expanded;
    if (nodes[id].moves >= max_moves) continue;
    const graph::Ensemble ensemble(nodes[id].cells);
    const std::vector<std::uint8_t> mask = legal.compute(ensemble, Connectivity::global());
    for (int action = 0; action < int(mask.size()); ++action) {
      if (!mask[action]) continue;
      const Move move = target_.swarm->move_of_legal_action(ensemble, action);
      std::vector<Cell> next = nodes[id].cells;
      next[move.cube] = move.to;
      const int moves = nodes[id].moves + 1;
      const auto [it, fresh] = best_moves.emplace(set_hash(normalised(next)), moves);
      if (!fresh && it->second <= moves) continue;
      it->second = moves;
      const double f = moves + options_.search_weight * bound_(next).moves;
      nodes.push_back({std::move(next), moves, id, move});
      open.push_back({f, int(nodes.size()) - 1});
      std::push_heap(open.begin(), open.end(), later);
    }
  }
  return plan;
}

Plan Planner::plan_for(const std::vector<Cell>& cells, const Placement& placement, Strategy strategy,
                       long long max_moves, bool exact_placement) {
  const int n = int(cells.size());
  graph::Ensemble ensemble(cells);
  OverlapTracker tracker(target_.cells);
  tracker.reset(cells);
  const std::vector<Cell> placed = bound_.placed_cells(placement);
  const CellSet in_placement(placed.begin(), placed.end());
  std::uint64_t here = set_hash(cells);
  std::unordered_set<std::uint64_t> visited{here};
  int filled = int(std::count_if(cells.begin(), cells.end(), [&](Cell c) { return in_placement.count(c) > 0; }));
  // Done: the target in some placement, or (exact_placement) in this one.
  auto done = [&] { return exact_placement ? filled == n : tracker.value() == n; };
  std::vector<std::uint8_t> cut;
  graph::CutVertexScratch scratch;
  SoloWalks walks;
  Plan plan;
  plan.placement = placement;

  // Chebyshev distance from `cell` to the nearest empty cell of the placement.
  auto distance_to_empty = [&](Cell cell) {
    int nearest = std::numeric_limits<int>::max();
    for (Cell p : placed)
      if (ensemble.cube_at(p) == graph::kNoCube) nearest = std::min(nearest, graph::chebyshev(cell, p));
    return nearest;
  };
  // The change in empty cells of the placement that no cube could enter ("dead"), when `cube` walks
  // from where it is to `to`: only cells within reach of the 5×5 rules of either end can change.
  std::vector<Cell> near;
  auto dead_change = [&](int cube, Cell to) {
    const Cell start = ensemble.position(cube);
    near.clear();
    for (Cell p : placed)
      if (p != to && ensemble.cube_at(p) == graph::kNoCube &&
          std::min(graph::chebyshev(p, to), graph::chebyshev(p, start)) <= 4)
        near.push_back(p);
    int change = 0;
    for (Cell p : near) change -= !enterable(*target_.swarm, ensemble, p);
    ensemble.move(cube, to);
    for (Cell p : near) change += !enterable(*target_.swarm, ensemble, p);
    if (in_placement.count(start)) change += !enterable(*target_.swarm, ensemble, start);
    ensemble.move(cube, start);
    return change;
  };
  auto better = [strategy](const Walk& a, const Walk& b) {  // is a preferred to b
    if (b.cube < 0) return true;
    if (a.score != b.score) return a.score < b.score;
    if (a.score >= 0 && a.distance != b.distance) return a.distance < b.distance;
    if (strategy.enclosed_first && a.enclosure != b.enclosure) return a.enclosure > b.enclosure;
    if (a.length != b.length) return a.length < b.length;
    return a.enclosure > b.enclosure;
  };

  while (!done()) {
    graph::cut_vertices(ensemble, cut, scratch);
    Walk chosen;
    for (int cube = 0; cube < n; ++cube) {
      if (cut[cube]) continue;
      const Cell start = ensemble.position(cube);
      const int leaves = int(in_placement.count(start));
      walks.explore(*target_.swarm, ensemble, cube);
      for (Cell to : walks.reached()) {
        if (to == start || visited.count(here ^ cell_hash(start) ^ cell_hash(to))) continue;
        Walk w;
        w.cube = cube, w.to = to, w.length = walks.length(to);
        w.enclosure = enclosure(ensemble, to, cube);
        w.distance = distance_to_empty(to);
        const int fills = int(in_placement.count(to));
        w.score = 2 * (leaves - fills);  // in half units: an empty cell filled −1, a dead one +1.5
        if (strategy.dead_cells) w.score += 3 * dead_change(cube, to);
        if (!better(w, chosen)) continue;
        w.steps = walks.path(to);
        chosen = std::move(w);
      }
    }
    if (chosen.cube < 0) {
      plan.failure = "stuck after " + std::to_string(plan.moves.size()) +
                     " moves: no removable cube can walk anywhere not seen before";
      return plan;
    }
    if ((long long)(plan.moves.size() + chosen.steps.size()) > max_moves) {
      plan.failure = "gave up: the plan would exceed " + std::to_string(max_moves) + " moves";
      return plan;
    }
    for (const Move& m : chosen.steps) {
      apply(ensemble, m);
      tracker.move(m.from, m.to);
      here ^= cell_hash(m.from) ^ cell_hash(m.to);
      filled += int(in_placement.count(m.to)) - int(in_placement.count(m.from));
      plan.moves.push_back(m);
      if (done()) break;
    }
    visited.insert(here);
  }
  plan.reached = true;
  return plan;
}

}  // namespace cubeswarm::env
