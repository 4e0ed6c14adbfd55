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

#include "graph/ensemble.hpp"

namespace cubeswarm::env {

class VisitedConfigurations {
 public:
  VisitedConfigurations() : slots_(64) {}
  /// Records the configuration as reached at `move`. When it was recorded before, records nothing and
  /// returns the move it was first reached at (the loop it closes is `move` minus that long). A nonzero
  /// `salt` (a hash of more state the next moves depend on) is part of what must repeat.
  std::optional<int> visit(const graph::Ensemble& ensemble, int move, std::uint64_t salt = 0);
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
  std::uint64_t order_hash() const;

 private:
  std::vector<int> last_moved_;
  std::vector<int> order_;  // the cubes, least recently moved first
};

}  // namespace cubeswarm::env
