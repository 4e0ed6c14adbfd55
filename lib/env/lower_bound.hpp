#pragma once
// An admissible lower bound on the number of moves from a configuration to a target (any of its 8
// symmetric placements, any translation), for any N: where the exact optimum (env/solver.hpp, N <= 11)
// is out of reach, evaluations report moves against this bound.
//
// Why it is a lower bound. Every manoeuvre of SPEC §2 displaces exactly one cube, by a vector in
// {−1, 0, 1}² \ {0}: Chebyshev distance exactly 1. Take any legal move sequence from the start to a
// configuration equal to placement P. It ends with cube i on cell P(σ(i)) for some bijection σ, and by the
// triangle inequality cube i moved at least cheb(start_i, P(σ(i))) times, so the sequence has at least
//   A(P) = min_σ Σ_i cheb(start_i, P(σ(i)))
// moves, and every sequence at least min_P A(P) — the assignment bound (exact mode). Weaker bounds of
// A(P) that are cheap to compute for every placement (they prune the search over placements, and are the
// bound itself in separable mode):
//   - cheb ≥ |dx|, and the cheapest matching under |dx| matches the sorted x coordinates in order
//     (1D earth mover's distance), so A(P) ≥ Lx(P) = Σ_k |x_(k) − px_(k)|; likewise Ly(P);
//   - a cube not already on a cell of P costs at least 1, so A(P) ≥ N − |start ∩ P|.
// Exact mode finds min_P A(P) by branch and bound over placements ordered by max(Lx, Ly, N − |start ∩ P|)
// with one O(N³) assignment per placement that could still win; separable mode (N above
// `max_assignment_cubes`) returns min_P max(Lx, Ly, N − |start ∩ P|), still admissible.
#include <cstdint>
#include <vector>

#include "env/assignment.hpp"
#include "env/overlap.hpp"
#include "graph/cell.hpp"

namespace cubeswarm::env {

struct MoveBound {
  int moves = 0;            // the lower bound
  Placement placement;      // a placement attaining it
  bool exact_assignment = true;  // min_P A(P) (true) or the separable bound (false)
  int placements_assigned = 0;   // assignment problems solved (the search's cost)
};

class MoveLowerBound {
 public:
  static constexpr int kDefaultMaxAssignmentCubes = 200;
  explicit MoveLowerBound(std::vector<graph::Cell> target_cells,
                          int max_assignment_cubes = kDefaultMaxAssignmentCubes);

  /// The bound for `cells` (as many cubes as the target). Throws std::invalid_argument otherwise.
  MoveBound operator()(const std::vector<graph::Cell>& cells) { return search(cells, -1); }
  /// The same search over the placements of one symmetry only (the best translation for it).
  MoveBound best_with_symmetry(const std::vector<graph::Cell>& cells, int symmetry) {
    return search(cells, symmetry);
  }
  /// A(P) for one placement; `cube_to_cell`, when given, receives σ (indices into target_cells()).
  std::int64_t assignment_cost(const std::vector<graph::Cell>& cells, const Placement& placement,
                               std::vector<int>* cube_to_cell = nullptr);
  /// The cells of a placement, in target order.
  std::vector<graph::Cell> placed_cells(const Placement& placement) const;
  const std::vector<graph::Cell>& target_cells() const { return target_; }

 private:
  MoveBound search(const std::vector<graph::Cell>& cells, int only_symmetry);

  std::vector<graph::Cell> target_;
  int max_assignment_cubes_;
  AssignmentSolver assignment_;
  std::vector<std::int32_t> cost_;
};

}  // namespace cubeswarm::env
