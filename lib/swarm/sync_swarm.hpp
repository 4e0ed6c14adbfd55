#pragma once
// The swarm in synchronous rounds: every cube runs a CubeController, all talk over Links, and each
// decision ends with the moves the vote allows (issue 12).
//
// Voting:
//   global — max-consensus: every cube floods the best vote it has heard for as many rounds as the face
//            graph's diameter, so every cube ends with the global arg-max; its owner moves. This is the
//            centralised greedy policy, move for move (up to float rounding of near-ties).
//   local  — a cube moves when its vote beats every vote from the cubes within Chebyshev distance d,
//            d = max(R + 1, 4), R = max(2, r) and r the connectivity radius of the test-time rule.
//            Why no two such moves can collide or break connectivity: two movers beat each other unless
//            they are more than d apart, so any two movers a, b have |a − b| ≥ d + 1 = max(R + 2, 5).
//            (i) A move changes only its cube's old and new cell, both within 1 of where it starts. The
//            legality of a move (SPEC §2: the manoeuvre reads cells within 2, the local connectivity
//            search cubes within r) reads only cells within R of its cube. With |a − b| ≥ R + 2 the
//            cells b changes are outside what a's legality reads and vice versa, so performing the moves
//            one after the other in any order, each is still legal when its turn comes; each is legal
//            under the local rule, which is never looser than the global one, so the ensemble stays
//            face-connected after every move and hence after all of them. The simultaneous result is
//            that of the sequence, because no move reads or writes another's cells.
//            (ii) A moving cube occupies only its start and end cell and the cells its manoeuvre needs
//            empty (SPEC §2), all within Chebyshev 2 of its start; |a − b| ≥ 5 keeps those of a and b
//            disjoint, so two moving cubes never meet.
//            The simulator checks every round globally anyway (collisions, globally illegal moves).
//   gated local — local voting, but only moves nearly as likely as the policy's best (SwarmConfig::gate);
//            the gate costs the consensus flood's rounds, the safety argument is the same.
#include <cstdint>
#include <string>
#include <vector>

#include "graph/ensemble.hpp"
#include "swarm/controller_weights.hpp"
#include "swarm/cube_controller.hpp"
#include "swarm/links.hpp"

namespace cubeswarm::swarm {

enum class Voting { kGlobal, kLocal };
Voting parse_voting(const std::string& text);  ///< "global" or "local"; throws std::invalid_argument
std::string to_string(Voting voting);

struct SwarmConfig {
  Voting voting = Voting::kGlobal;
  int connectivity_radius = -1;  ///< the local rule's radius; −1: the network's receptive radius (as eval)
  int relay_hops = 0;            ///< discovery floods this many faces; 0: as many as the ensemble needs
  int vote_distance = 0;         ///< local voting's d; 0: the smallest safe one (local_vote_distance), larger: fewer, surer moves
  /// Local voting with a gate: the cubes also learn the best score S* (the max-consensus flood of global
  /// voting), and a local winner moves only if its score is at least S* − gate, i.e. if the policy finds
  /// its move at least e^−gate times as likely as its best one. < 0: no gate (pure local voting).
  double gate = -1;
  int lock_radius = 0;           ///< asynchronous mode: the map also covers the lock region (async_swarm.hpp)
  bool no_return = false;        ///< a cube does not vote to undo its own last move (CubeController::set_no_return)
  bool stale_ties = false;       ///< of equal scores the least recently moved cube wins (CubeController::set_stale_ties)
  bool no_revisit = false;       ///< a cube does not vote to go back into a cell of its walk (CubeController::set_no_revisit)
  double loss = 0;               ///< per transmission; lost ones are sent again the next round
  std::uint64_t seed = 1;        ///< of the losses
};

/// The voting distance d of local voting for a connectivity radius r (see above).
int local_vote_distance(int connectivity_radius);

struct Decision {
  std::vector<int> actions;   ///< the moves the vote allows, by cube
  TrafficCounters traffic;    ///< messages and rounds of this decision (the move round not included)
  int relay_hops = 0;         ///< the discovery's hop limit
  int missed_neighbours = 0;  ///< cubes within a map window that discovery did not reach (0 unless relay_hops is set)
};

class SyncSwarm {
 public:
  SyncSwarm(const ControllerWeights& weights, SwarmConfig config);

  /// One decision on `ensemble` (cube i runs controller i).
  Decision decide(const graph::Ensemble& ensemble);

  const SwarmConfig& config() const { return config_; }
  int vote_distance() const { return vote_distance_; }
  int window() const { return window_; }
  const std::vector<CubeController>& cubes() const { return cubes_; }
  /// Cubes whose actuator failed (they never vote for themselves); resized to the ensemble as needed.
  void set_failed(const std::vector<char>& failed) { failed_ = failed; }
  /// A new episode on the same swarm: every cube forgets its moves (CubeController::forget_moves).
  void forget_moves() {
    for (CubeController& cube : cubes_) cube.forget_moves();
  }
  /// Tells `cube` that it moved by `displacement` (what its own actuator knows).
  void moved(int cube, graph::Cell displacement) { cubes_[std::size_t(cube)].moved(displacement); }

 private:
  const ControllerWeights& weights_;
  SwarmConfig config_;
  int vote_distance_, window_;
  std::vector<CubeController> cubes_;
  std::vector<char> failed_;
  Links links_;
};

/// Hops of the longest shortest face path from a cube to another cube within Chebyshev `window` of it
/// (what discovery must cover so that every cube hears of every cube in its window).
int hops_needed(const graph::Ensemble& ensemble, int window);
/// The face graph's diameter (hops).
int face_diameter(const graph::Ensemble& ensemble);

}  // namespace cubeswarm::swarm
