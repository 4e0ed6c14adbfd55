#pragma once
// The optimal reference of SPEC §4: exact minimum numbers of moves to reach a target (in any of its
// symmetric placements: 8 on the square lattice, 48 on the cubic one; any translation) for N <= 11
// (N <= 9 in 3D), by one breadth-first search over the whole state space of N-cube configurations up to
// translation, started from the target's placements, with the target's swarm model's moves.
//
// The search expands states by forward moves. That equals the search over reversed moves because every
// legal move has a legal inverse (the state graph is undirected; tests/env checks this for every state
// of the 9- and 11-cube spaces).
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "env/moves.hpp"
#include "env/target.hpp"
#include "graph/cell.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

inline constexpr int kMaxSolverCubes = 11;
inline constexpr int kMaxSolverCubes3d = 9;  // 1 152 870 states (the fixed 9-cubes)
/// kMaxSolverCubes, or kMaxSolverCubes3d for a swarm on the cubic lattice.
int max_solver_cubes(const Target& target);

/// A configuration up to translation as a 64-bit key: the cells shifted to min x = min y = min z = 0,
/// as a bit grid of the bounding box w × h × d (bit (z·h + y)·w + x), with w in bits 48..55 and, when
/// d > 1, h in bits 56..63. Exact for N <= 11 in 2D (w + h <= N + 1, so w·h <= 36 bits) and N <= 9 in 3D
/// (w + h + d <= N + 2, so w·h·d <= 48).
std::uint64_t canonical_key(const std::vector<graph::Cell>& cells);
std::vector<graph::Cell> cells_of_key(std::uint64_t key);  // sorted by (z, y, x)

class OptimalSolver {
 public:
  /// Searches the whole state space. Throws std::invalid_argument for more than 11 cubes.
  explicit OptimalSolver(const Target& target);

  /// Minimum number of moves from `cells` to the target, nullopt when it cannot be reached. Throws
  /// std::invalid_argument for a wrong number of cubes or an invalid configuration.
  std::optional<int> distance(const std::vector<graph::Cell>& cells) const;
  /// A shortest sequence of moves (cube indices of `cells`); empty when already at the target. Throws
  /// std::invalid_argument when unreachable.
  std::vector<Move> optimal_path(const std::vector<graph::Cell>& cells) const;
  /// The optimal next actions (demonstration labels): out[a] = 1 iff action a is legal (global check)
  /// and leads to a configuration one move closer to the target; all 0 at the target or when
  /// unreachable. `legal` holds the ensemble's global mask, `out` 2N bytes. O(number of legal moves).
  void optimal_actions(const graph::Ensemble& ensemble, const std::uint8_t* legal, std::uint8_t* out) const;

  /// Calls f(key, distance) for every configuration that reaches the target (keys as canonical_key).
  template <class F>
  void for_each_state(F&& f) const {
    for (const auto& [key, distance] : distance_) f(key, int(distance));
  }

  const Target& target() const { return target_; }
  std::size_t num_states() const { return distance_.size(); }  // configurations reached, up to translation
  int max_distance() const { return max_distance_; }
  double build_seconds() const { return build_seconds_; }

 private:
  void check(const std::vector<graph::Cell>& cells) const;
  std::optional<int> lookup(const std::vector<graph::Cell>& cells) const;

  Target target_;
  std::unordered_map<std::uint64_t, std::uint8_t> distance_;
  int max_distance_ = 0;
  double build_seconds_ = 0;
};

/// The solver of a target, built on first use and kept in memory per target shape (thread-safe).
std::shared_ptr<const OptimalSolver> cached_solver(const Target& target);

}  // namespace cubeswarm::env
