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

}  // namespace cubeswarm::env
