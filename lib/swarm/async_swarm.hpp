#pragma once
// The swarm without a global clock (issue 12): cubes wake at their own random times and move only
// while they hold locks on every cube around them, over links that delay and lose messages, while
// some cubes' actuators have failed.
//
// Time is continuous. A hop takes 1 + Exp(jitter) time units; a transmission is lost with probability
// `loss`, then resent after 2 units, at most `retries` times, after which it is gone. Every cube wakes
// at the times of its own Poisson process (rate `wake_rate`). The network's state is kept up to date
// by the cubes: after a move every cube recomputes (the synchronous decision's messages are charged,
// and its rounds, one hop time each, pass before the new scores count). A cube that wakes and, by its
// current scores, beats every cube within the voting distance d of local voting starts a transaction:
//   1. lock requests to every cube within Chebyshev L = d + R + 1 (R the network's receptive radius),
//      each carrying the lease ℓ; a cube grants when it holds no lock of another live lease and runs
//      no transaction of its own, else it denies;
//   2. with every grant back before its timeout the cube checks that it still wins (fresh scores) and
//      that its lease, counted from when it sent the requests, outlasts the move, and moves (1 unit);
//      on a denial, a timeout or a lapsed lease it gives up;
//   3. it releases the locks (a lost release is cured by the lease running out).
// Why no two moves conflict: two cubes that move at overlapping times both held locks with live
// leases; a cube grants one live lock at a time and denies while it runs its own transaction, so each
// mover was outside the other's lock region: more than L ≥ d apart, the case of local voting
// (sync_swarm.hpp). No cube can come closer while the locks hold: a move needs the locks of the cubes
// within L of it, and the lock holder is one of them, so a cube outside L stays at distance ≥ L > R + 1
// (its one move brings it at most one cell closer) and never touches the cells the holder's legality
// and scores read. The simulator checks every move globally anyway.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/target.hpp"
#include "swarm/controller_weights.hpp"
#include "swarm/swarm_episodes.hpp"

namespace cubeswarm::swarm {

struct AsyncConfig {
  double wake_rate = 0.05;  ///< wake-ups per cube per time unit
  double jitter = 0.5;      ///< mean extra delay of a hop (exponential), time units
  int retries = 3;          ///< resends of a lost transmission before it is gone
  int failed_cubes = 0;     ///< cubes per episode (drawn at random) whose actuator fails at the start
  double time_per_step = 40;  ///< an episode ends unsuccessfully after S_max × this many time units
};

struct AsyncEpisode {
  bool success = false;
  double time = 0;  ///< until success (or the limit)
  int moves = 0, wakes = 0, transactions = 0, aborted = 0;
  long long messages = 0, bytes = 0, lost_for_good = 0;
  int collisions = 0, globally_illegal = 0;
  std::vector<std::vector<graph::Cell>> path;  ///< after every move (config.record_paths)
};

struct AsyncSummary {
  int num_cubes = 0, episodes = 0, lock_radius = 0;
  double success_rate = 0, moves_per_cube = 0, time_per_cube = 0;
  double messages_per_cube_per_move = 0, bytes_per_cube_per_move = 0;
  long long wakes = 0, transactions = 0, aborted = 0, lost_for_good = 0, collisions = 0, globally_illegal_moves = 0;
  AsyncConfig async;
  SwarmRunConfig config;
  std::vector<AsyncEpisode> results;
};

/// Episodes from eval's starts (config.episodes, config.seed); config.swarm.loss is the link loss.
AsyncSummary run_async_swarm(const ControllerWeights& weights, const env::Target& target, const SwarmRunConfig& config,
                             const AsyncConfig& async);

nlohmann::json to_json(const AsyncSummary& summary);

}  // namespace cubeswarm::swarm
