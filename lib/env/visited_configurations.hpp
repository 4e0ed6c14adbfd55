#pragma once
// The configurations one episode has been in, for ending or steering an episode that returns to one:
// greedy evaluation (`eval --end-loops`) and the greedy shadow environments of training. Stored as 64-bit
// hashes of the cube positions (cube for cube) with the move each was first reached at, in an
// open-addressing table allocated once. (A set of strings allocated small blocks every step between the
// forward's tensors and fragmented glibc's heap: 1.9 GB held for 56 MB in use on 100 sunshield
// episodes.) A hash collision would count as a revisit: one episode ended early, nothing worse.
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <vector>

#include "graph/cell.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

class VisitedConfigurations {
 public:
  VisitedConfigurations() : slots_(64) {}
  /// Records the configuration as reached at `move`. When it was recorded before, records nothing and
  /// returns the move it was first reached at (the loop it closes is `move` minus that long). A nonzero
  /// `salt` (a hash of more state the next moves depend on) is part of what must repeat.
  std::optional<int> visit(const graph::Ensemble& ensemble, int move, std::uint64_t salt = 0);
  /// True when the configuration `ensemble` would be in once `cube` moved to `to` was recorded with
  /// `salt` (what that moment's salt will be): a look ahead, recording nothing. O(N).
  bool contains_after(const graph::Ensemble& ensemble, int cube, graph::Cell to, std::uint64_t salt) const;
  void clear();
  /// Text form (count, then hash and move pairs) and its inverse, for checkpoints; read sets the stream's
  /// failbit on malformed input.
  void write(std::ostream& os) const;
  void read(std::istream& is);

 private:
  struct Slot {
    std::uint64_t hash = 0;  // 0: empty
    int move = 0;
  };
  // The configuration's hash, with `cube` (≥ 0) at `to` instead of its position.
  static std::uint64_t hash(const std::vector<graph::Cell>& positions, std::uint64_t salt, int cube, graph::Cell to);
  std::optional<int> place(std::uint64_t hash, int move);
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

/// The cubes' order of last moves, as the tie rules that prefer the least recently moved cube see it
/// (`eval --ties stale`, `swarm --stale-ties`). Their choices depend on that order, so under them a
/// return to a configuration proves a loop only where the order repeats too: order_hash() is the salt
/// of VisitedConfigurations::visit.
class MoveRecency {
 public:
  explicit MoveRecency(int cubes);
  /// `cube` moved at `move` (moves come in nondecreasing order; cubes that move together share one).
  void moved(int cube, int move);
  /// Per cube: the move it last made, −1: none yet.
  const std::vector<int>& last_moved() const { return last_moved_; }
  /// A nonzero hash of the cubes ordered by last move (those that never moved first, by index), with
  /// which neighbours in that order share a move: the whole of what the tie rules compare.
  std::uint64_t order_hash() const { return order_hash_after(-1); }
  /// order_hash() once `cube` has made the next move, alone (−1: now).
  std::uint64_t order_hash_after(int cube) const;

 private:
  std::vector<int> last_moved_;
  std::vector<int> order_;  // the cubes, least recently moved first
};

/// The walk of the cube that moved last: the cells it has held during its run of consecutive moves (no
/// other cube's move between them), the one it started from included. The no-revisit rule (`eval
/// --no-revisit`, `swarm --no-revisit`) keeps the walker from moving into one of them: while one cube
/// walks, only its cell changes, so such a move would return the ensemble to a configuration it had,
/// the one-cube loop greedy policies fall into on long lines (docs/SCALING.md). A cube needs only its own
/// moves to keep it: the swarm's cubes keep theirs in their own frame.
class CubeWalk {
 public:
  /// `cube` moved from `from` to `to`; unless it made the last move, a new walk begins at `from`.
  void moved(int cube, graph::Cell from, graph::Cell to);
  /// No walk: a new episode, or (in the swarm) a decision at which this cube did not move.
  void clear();
  /// The walking cube, −1: none.
  int cube() const { return cube_; }
  /// True when `cube` is walking and its walk has held `cell`.
  bool revisits(int cube, graph::Cell cell) const;
  /// The walker and the set of its cells as a hash, 0 without a walk: the state that the rule's choices
  /// depend on beside the configuration (a salt of VisitedConfigurations::visit).
  std::uint64_t hash() const;

 private:
  int cube_ = -1;
  std::vector<graph::Cell> cells_;
};

}  // namespace cubeswarm::env
