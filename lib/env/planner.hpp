#pragma once
// A planner for any N: a legal move sequence from a configuration to the target (an upper bound on the
// optimum, and the comparator for learned policies where BFS cannot go).
//
// Method (constructive, one cube at a time). Fix a placement P of the target (the best of a symmetry by
// the assignment bound, env/lower_bound.hpp). Repeat: walk every removable cube (not a cut vertex, so the
// others stay connected whatever it does) alone over the fixed rest — every step a SPEC §2 manoeuvre,
// hence a legal move — to every cell it can reach, and take the best walk by a score: +1 per empty cell
// of P it leaves, −1 per one it fills, optionally +1.5 per empty cell of P it makes "dead" (no manoeuvre
// could end there: a one-cell slot is never enterable by these rules); then the nearest to an empty cell
// of P, then the shortest walk, or first the most enclosed cell. Never to a configuration seen before.
// Up to 8 placements × 3 such rules are tried and the shortest plan kept; each stops at 4·bound + 8·N
// moves, and as soon as the overlap (any placement) is N. Below 17 cubes a weighted A* search over
// single moves (f = g + w·bound; optimal with w = 1 when it completes) competes. When nothing reaches
// the target, a detour: the placed target is planned into a line (this whole planner, any placement of
// the line), the start onto that very line, and the first plan is appended backwards (every legal move
// has a legal inverse); if that fails, the other way round. Robust where direct walks meet cells no
// pivot can enter, at about twice a line's cost (~N²/2 moves). Cost per walk: O(N) for the cut vertices
// plus O(perimeter) per walking cube.
#include <string>
#include <unordered_map>
#include <vector>

#include "env/lower_bound.hpp"
#include "env/moves.hpp"
#include "env/target.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

struct PlannerOptions {
  int placements = 8;      // placements tried: the best of each symmetry, best first (distinct ones)
  long long max_moves = 0;  // give up beyond this many moves; 0: 4·S_max of the target
  // Weighted A* over single moves, f = g + weight·h with h the lower bound (exact mode), run beside the
  // constructive plans up to `search_cubes` cubes, at most `search_expansions` configurations expanded.
  int search_cubes = 16;
  double search_weight = 1.5;
  int search_expansions = 4000;
  bool detour = true;  // the detour over a line when direct plans fail (off inside the detour itself)
};

struct Plan {
  bool reached = false;
  std::vector<Move> moves;  // legal in sequence from the start (global check)
  std::string failure;      // why not, when !reached
  Placement placement;      // the placement the plan aimed at
  int attempts = 0;         // (placement, ordering) pairs tried
};

class Planner {
 public:
  explicit Planner(Target target, PlannerOptions options = {});
  /// Throws std::invalid_argument for a wrong number of cubes or an invalid configuration.
  Plan plan(const std::vector<graph::Cell>& cells);
  /// Demonstration labels (the format of OptimalSolver::optimal_actions): out[a] = 1 for the first move of
  /// plan(cells) when `legal` allows it, all A·N bytes 0 otherwise (at the target, no plan
  /// found, or a move the local mask forbids). Replanning after every move is itself a policy; it reached
  /// the target from 10 of 10 random-growth line:25 starts, in 132 moves on average against 138 for the
  /// first plans (docs/SCALING.md, "The planner as demonstrator"). The planned move of the last 2^17
  /// configurations (cube for cube) is remembered: a looping arg-max policy revisits its states.
  void next_move_labels(const std::vector<graph::Cell>& cells, const std::uint8_t* legal, std::uint8_t* out);
  const Target& target() const { return target_; }

 private:
  struct Strategy {
    bool enclosed_first;  // the most enclosed empty cell first (else the shortest walk first)
    bool dead_cells;      // count empty cells of the placement that no cube can enter any more
  };
  Plan plan_for(const std::vector<graph::Cell>& cells, const Placement& placement, Strategy strategy,
                long long max_moves, bool exact_placement);
  Plan via_line(const std::vector<graph::Cell>& cells, const Placement& placement, long long max_moves);
  Plan search(const std::vector<graph::Cell>& cells, long long max_moves);

  Target target_;
  PlannerOptions options_;
  MoveLowerBound bound_;
  std::unordered_map<std::string, int> next_move_memo_;  // cells' bytes → next_move_labels' action (−1: none)
};

}  // namespace cubeswarm::env
