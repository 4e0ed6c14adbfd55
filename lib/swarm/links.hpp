#pragma once
// The face links between the cubes' controllers, in synchronous rounds: a message sent in round t on
// face f of cube c arrives in round t + 1 at the cube across that face, on its opposite face. A link
// loses each transmission with probability `loss`; the sender notices the missing acknowledgement and
// sends it again the next round (every attempt counts as a message).
#include <cstdint>
#include <vector>

#include "env/random.hpp"
#include "graph/ensemble.hpp"
#include "swarm/cube_controller.hpp"

namespace cubeswarm::swarm {

struct TrafficCounters {
  long long rounds = 0;        ///< rounds in which at least one message was on a link
  long long messages = 0;      ///< transmissions, retransmissions included
  long long bytes = 0;
  long long relays = 0;        ///< transmissions by a cube that did not write the message (floods and routes)
  long long lost = 0;          ///< transmissions lost (and sent again)
  void add(const TrafficCounters& o) {
    rounds += o.rounds, messages += o.messages, bytes += o.bytes, relays += o.relays, lost += o.lost;
  }
};

class Links {
 public:
  Links(double loss, std::uint64_t seed) : loss_(loss), rng_(seed) {}

  /// Runs rounds until no controller has anything to send; returns the rounds it took.
  long long run_until_quiet(const graph::Ensemble& ensemble, std::vector<CubeController>& cubes, TrafficCounters& traffic);
  /// Exactly `rounds` rounds (a protocol that runs for a fixed number of rounds, e.g. a flood over the
  /// diameter); `each_round` is called for every cube before each round (it may queue messages).
  template <class EachRound>
  void run_rounds(const graph::Ensemble& ensemble, std::vector<CubeController>& cubes, long long rounds,
                  TrafficCounters& traffic, EachRound each_round) {
    for (long long t = 0; t < rounds; ++t) {
      for (CubeController& cube : cubes) each_round(cube);
      deliver(ensemble, cubes, traffic);
      ++traffic.rounds;
    }
  }

 private:
  // One round: takes every outbox (and the retransmissions), delivers; true if anything was sent.
  bool deliver(const graph::Ensemble& ensemble, std::vector<CubeController>& cubes, TrafficCounters& traffic);

  double loss_;
  env::Rng rng_;
  struct InFlight {
    int from, face;
    Message message;
  };
  std::vector<InFlight> sending_, resend_;
};

}  // namespace cubeswarm::swarm
