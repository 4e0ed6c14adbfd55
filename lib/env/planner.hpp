#pragma once
// A planner for any N: a legal move sequence from a configuration to the target (an upper bound on the
// optimum, and the comparator for learned policies where BFS cannot go).
//
// Method (constructive, one cube at a time). Fix a placement P of the target (from the assignment
// bound, env/lower_bound.hpp). Repeat: among the cubes that are not on a cell of P and may be removed
// (not cut vertices, so the others stay connected whatever this cube does), walk each one alone over the
// fixed rest — every step a SPEC §2 manoeuvre, hence a legal move — to every cell it can reach, and send
// the chosen cube along its shortest walk into a chosen empty cell of P. Each such walk raises |ensemble ∩
// P| by one, so at most N walks reach P. The choice of (cube, cell) follows an ordering: `nearest` (the
// shortest walk first) or `enclosed` (first the empty cell of P with the most occupied surrounding cells,
// which a pivoting cube can no longer enter once it becomes a one-cell notch). When no walk reaches an
// empty cell of P, a cube of P that can be removed walks into one instead (the count stays, the shape
// changes), never to a configuration seen before; when neither can, any cube walks anywhere new. Several
// placements (the best of each symmetry) and
// both orderings are tried; the shortest plan that reaches the target is returned. Direct plans stop at
// 4·bound + 8·N moves. When none reaches it, a detour: the placed target is planned into a line, the
// start into that same line, and the first plan is appended backwards (moves are reversible), which is
// robust where the direct walks meet cells no pivot can enter, at about twice a line's cost (~N²/2). It stops as soon as
// the overlap (any placement) is N. For small N a weighted A* search over single moves (guided by the
// lower bound, so an optimal plan when weight = 1 and the search completes) competes too. Cost per walk O(N) for cut vertices plus O(perimeter) per walking
// cube.
#include <string>
#include <vector>

#include "env/lower_bound.hpp"
#include "env/moves.hpp"
#include "env/target.hpp"

namespace cubeswarm::env {

struct PlannerOptions {
  int placements = 8;      // placements tried: the best of each symmetry, best first (distinct ones)
  long long max_moves = 0;  // give up beyond this many moves; 0: 4·S_max of the target
  // Weighted A* over single moves, f = g + weight·h with h the lower bound (exact mode), run beside the
  // constructive plans up to `search_cubes` cubes, at most `search_expansions` configurations expanded.
  int search_cubes = 16;
  double search_weight = 1.5;
  int search_expansions = 4000;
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
};

}  // namespace cubeswarm::env
