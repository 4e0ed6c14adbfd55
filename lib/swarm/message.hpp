#pragma once
// What cubes send each other over their face contacts. Every message travels one face per round (a
// hop); messages for a cube that is not a face neighbour are relayed by the cubes on the route.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::swarm {

struct Message {
  enum class Kind : std::uint8_t {
    kBeacon,      ///< discovery flood: "origin is at −displacement from you"
    kActivation,  ///< a layer's outputs, for the cubes whose stencil holds the origin
    kScore,       ///< local voting: the origin's best legal logit and its action
    kConsensus,   ///< global voting: the best (score, action) the sender has heard of
    kLockRequest, ///< asynchronous mode: the origin asks to be the only mover near the destination
    kLockGrant,
    kLockDeny,
    kLockRelease,
    kRunCount,    ///< straight runs: how many cubes the line holds from the sender on, away from the receiver
  };
  Kind kind = Kind::kBeacon;
  int origin = 0;              ///< the cube that wrote it
  int destination = -1;        ///< −1: for the face neighbour only (floods)
  int hops = 0;                ///< faces crossed so far
  graph::Cell displacement{};  ///< beacon: holder − origin; unicast: origin − destination
  int layer = 0;               ///< activation: index of the layer whose outputs these are (−1: the origin's memory)
  float score = 0;             ///< score, consensus: the best legal logit
  int action = -1;             ///< score, consensus: its action (cube·2 + direction), −1: none
  int moved_at = -1;           ///< score, consensus, with stale ties: the vote's Vote::moved_at (−1: not sent)
  int count = 0;               ///< run count: the sender and the cubes beyond it in the line
  std::vector<float> payload;  ///< activation values

  /// Size on the wire: an 8-byte header (kind, origin, destination, hops), plus 2 bytes of
  /// displacement (beacons and unicasts), 1 byte of layer, 4 per float, 4 + 4 for score and action
  /// (and 4 for moved_at with stale ties), 4 for a run count.
  std::size_t bytes() const {
    std::size_t n = 8 + 2;
    if (kind == Kind::kActivation) n += 1 + 4 * payload.size();
    if (kind == Kind::kScore || kind == Kind::kConsensus) n += moved_at >= 0 ? 12 : 8;
    if (kind == Kind::kRunCount) n += 4;
    return n;
  }
};

}  // namespace cubeswarm::swarm
