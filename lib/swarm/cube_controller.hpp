#pragma once
// The program every cube runs (issue 12). It holds only its own state: the weights, what it has heard
// from other cubes (their offsets, the face on which the route to each starts, their layer outputs and
// scores) and the faces on which it touches a neighbour (contact sensing). All it learns arrives as
// messages over its faces; messages for other cubes are relayed (Message::destination).
//
// One decision:
//   1. discovery: every cube floods a beacon for `ttl` hops; a cube learns every cube within ttl hops,
//      where it is (the sum of the faces crossed) and the first face of a shortest route to it;
//   2. per k×k layer l ≥ 1, every cube sends its layer-(l−1) outputs to each cube within the layer's
//      stencil radius (relayed along the routes), then every cube computes layer l (the first layer
//      reads only the occupancy, known from discovery; 1×1 layers need no message);
//   3. the heads give the cube's two logits; the cube checks its own pivots with the local rule of
//      SPEC §2 (manoeuvre and connectivity within the test-time radius) from its map alone; its score is
//      its best legal logit (ccw on a tie, as the centralised arg-max takes the first maximum);
//   4. voting (global: max-consensus flood; local: scores exchanged within the voting distance).
// The move rules are env's (the same code as every other check; env has no LibTorch), the arithmetic
// Eigen's.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "env/visited_configurations.hpp"
#include "graph/cell.hpp"
#include "swarm/controller_weights.hpp"
#include "swarm/message.hpp"

namespace cubeswarm::swarm {

/// A candidate move with its score; ordered as the centralised arg-max orders actions.
struct Vote {
  float score = 0;
  int action = -1;  ///< −1: no legal move
  /// With stale ties (CubeController::set_stale_ties): 0 for a cube that never moved, k + 1 for one that
  /// last moved at its decision k; −1 for every vote otherwise.
  int moved_at = -1;
  /// True when this vote wins over `other`: a legal move beats none, a higher score wins, and on equal
  /// scores the smaller moved_at (stale ties: the cube that moved least recently, as eval --ties stale),
  /// then the lower action (the first maximum). A NaN score (logits that overflowed) ranks lowest:
  /// compared as itself it would neither win nor lose, and the cubes' max-consensus would not agree.
  bool beats(const Vote& other) const {
    if (action < 0) return false;
    if (other.action < 0) return true;
    const float mine = ranked(score), theirs = ranked(other.score);
    if (mine != theirs) return mine > theirs;
    return moved_at != other.moved_at ? moved_at < other.moved_at : action < other.action;
  }

 private:
  static float ranked(float score) { return std::isnan(score) ? -std::numeric_limits<float>::infinity() : score; }
};

class CubeController {
 public:
  /// `window`: the Chebyshev radius of the map the cube keeps cells and values for (at least the largest
  /// stencil radius, the connectivity radius, 2 for the manoeuvre and the voting distance).
  CubeController(const ControllerWeights& weights, int id, int window, int connectivity_radius);

  int id() const { return id_; }
  /// A cube whose actuator failed still computes, relays and answers, but never votes for itself.
  void set_actuator_failed(bool failed) { actuator_failed_ = failed; }
  /// No return (an option): the cube remembers its own last move, made by `displacement`, and at its next
  /// decision does not vote for the move straight back (the 2-cycle the reversal loss trains against).
  void set_no_return(bool on) { no_return_ = on; }
  /// No revisit (an option, the runtime form of `eval --no-revisit walk`): the cube dead-reckons its own
  /// moves and keeps the cells of its current walk (its moves at consecutive decisions, env::CubeWalk),
  /// and does not vote for a move into one of them. With global voting one cube moves per decision, so
  /// the walk is eval's.
  void set_no_revisit(bool on) { no_revisit_ = on; }
  /// Stale ties (an option): the cube counts its decisions and remembers the one it last moved at, and its
  /// votes carry it, so that of equal scores the least recently moved cube's wins.
  void set_stale_ties(bool on) { stale_ties_ = on; }
  /// A new episode: the cube forgets its moves (no return's last move, stale ties' decision count).
  void forget_moves() { just_moved_ = false, decisions_ = 0, moved_at_ = 0, walk_.clear(), here_ = {}; }
  /// Called after the move the last decision chose, when it was this cube's.
  void moved(graph::Cell displacement) {
    came_from_ = graph::Cell{0, 0} - displacement, just_moved_ = true, moved_at_ = decisions_;
    walk_.moved(id_, here_, here_ + displacement);
    here_ = here_ + displacement;
  }
  /// The hash of the walk it is on (env::CubeWalk::hash), 0 unless it moved at the last decision: what
  /// no revisit's choices depend on besides the configuration, for finding loops.
  std::uint64_t walk_hash() const { return just_moved_ ? walk_.hash() : 0; }

  // --- messages ---
  /// Messages to send, each with the face (graph::Face) it leaves on. The simulator empties it.
  std::vector<std::pair<int, Message>>& outbox() { return outbox_; }
  /// Handles a message that arrived on `face`: relays it if it is for another cube, else takes it in.
  void receive(Message message, int face);

  // --- one decision ---
  /// Forgets everything heard (the ensemble may have changed) and senses the faces in contact.
  void begin_decision(const std::array<bool, 4>& contacts);
  /// Sends this cube's beacon; relays others' while they have crossed fewer than `ttl` faces.
  void start_discovery(int ttl);
  /// Runs (for a network that reads them): starts counting, along each axis, the cubes of the unbroken
  /// line through this cube. A cube tells the face neighbour on face f how many cubes the line holds from
  /// itself on away from that neighbour, 1 + what its neighbour on the opposite face told it, as soon as it
  /// knows that (at once at the line's end): one message per face in contact, a line of L cubes counted in
  /// L − 1 rounds. Every cube knows the swarm's size N, and reads its runs over N.
  void start_run_count(int swarm_size);
  /// The runs along x and y once the counting is quiet: 1 + what arrived from both sides.
  std::array<int, 2> runs() const;
  /// Sends the outputs of layer `layer − 1` to every known cube within layer `layer`'s stencil radius
  /// (layer 0: what the network reads beside presence, whether this cube has moved in the episode and its
  /// runs over N).
  void send_inputs_of(int layer);
  /// Computes layer `layer` from what arrived (layer 0 from the map's occupancy and the memory heard).
  void compute_layer(int layer);
  /// Heads and the local legality check; returns the cube's vote.
  Vote decide_candidate();
  /// Global voting: starts the flood of the best vote heard (sent again only when it improves).
  void start_consensus();
  void relay_consensus();  ///< one round: sends the best vote heard if it improved since the last round
  const Vote& best_heard() const { return best_heard_; }
  /// Local voting: sends the vote to every known cube within Chebyshev `distance`.
  void send_vote(int distance);
  /// Local voting: true when the own vote beats every vote that arrived.
  bool wins_locally() const;

  // --- what it knows ---
  const Vote& vote() const { return vote_; }
  std::array<float, 2> logits() const { return logits_; }
  std::array<bool, 2> legal() const { return legal_; }
  /// Cubes known within Chebyshev `radius` (the cube itself excluded).
  int known_within(int radius) const;
  /// The known cubes within Chebyshev `radius`, each with the hops of its route.
  std::vector<std::pair<int, int>> routes_within(int radius) const;
  const std::vector<float>& activation(int layer) const { return own_[std::size_t(layer)]; }
  /// Bytes of buffers (map, stored inputs, activations), not counting the weights.
  std::size_t buffer_bytes() const;
  /// Multiply-adds of the last decision's layers and heads.
  long long multiply_adds() const { return multiply_adds_; }
  /// Messages that named a destination this cube had no route to (dropped).
  long long undeliverable() const { return undeliverable_; }

 private:
  struct Route {
    graph::Cell offset;  ///< where the cube is, relative to this one
    int face;            ///< the first face of the route to it
    int hops;
  };
  int slot(graph::Cell offset) const;  // index into the map window, −1 outside
  void unicast(Message message, graph::Cell destination_offset);
  // A copy of `m` on every face in contact but `except_face` (a beacon's displacement grows by the face).
  void flood(const Message& m, int except_face);
  // A copy of `m` routed to every known cube within Chebyshev `radius`.
  void send_within(int radius, const Message& m);
  int input_width(int layer) const;
  void send_run_count(int face);  // 1 + the count heard from the opposite face

  const ControllerWeights* weights_;
  int id_, window_, side_, connectivity_radius_;
  std::array<bool, 4> contacts_{};
  std::unordered_map<int, Route> routes_;
  std::vector<int> map_;                       // [side²]: cube at the offset, −1 none
  std::vector<std::vector<float>> inputs_;     // per layer: [side²][width of its input]
  std::vector<std::vector<float>> own_;        // per layer: this cube's outputs
  std::vector<Vote> votes_heard_;
  Eigen::MatrixXf gathered_;                   // [columns][1 or 2]
  Eigen::MatrixXf product_;
  std::array<float, 2> logits_{};
  std::array<bool, 2> legal_{};
  Vote vote_, best_heard_;
  bool best_changed_ = false;
  std::vector<std::pair<int, Message>> outbox_;
  long long multiply_adds_ = 0, undeliverable_ = 0;
  int ttl_ = 0;
  bool actuator_failed_ = false;
  bool no_return_ = false, no_revisit_ = false, just_moved_ = false, stale_ties_ = false;
  env::CubeWalk walk_;  // no revisit: the cells of its walk, in its dead-reckoned frame
  graph::Cell here_{};  // where it is in that frame (its episode's start is the origin)
  int decisions_ = 0, moved_at_ = 0;  // decisions begun; moved_at as in Vote (0: never moved)
  std::array<int, 4> beyond_{};       // run counts heard per face: the line's cubes beyond that neighbour, it included
  int swarm_size_ = 0;
  graph::Cell came_from_{};
};

}  // namespace cubeswarm::swarm
