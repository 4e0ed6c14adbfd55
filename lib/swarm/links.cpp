#include "swarm/links.hpp"

#include <stdexcept>

namespace cubeswarm::swarm {

bool Links::deliver(const graph::Ensemble& ensemble, std::vector<CubeController>& cubes, TrafficCounters& traffic) {
  sending_.swap(resend_);
  resend_.clear();
  for (std::size_t c = 0; c < cubes.size(); ++c) {
    for (auto& [face, message] : cubes[c].outbox()) sending_.push_back({int(c), face, std::move(message)});
    cubes[c].outbox().clear();
  }
  if (sending_.empty()) return false;
  for (InFlight& m : sending_) {
    const int to = ensemble.neighbour(m.from, m.face);
    if (to == graph::kNoCube) throw std::logic_error("swarm: a message left on a face without contact");
    ++traffic.messages;
    traffic.bytes += (long long)m.message.bytes();
    traffic.relays += m.from != m.message.origin;
    if (loss_ > 0 && env::uniform_unit(rng_) < loss_) {
      ++traffic.lost;
      resend_.push_back(std::move(m));
      continue;
    }
    cubes[std::size_t(to)].receive(std::move(m.message), (m.face + 2) % 4);
  }
  sending_.clear();
  return true;
}

long long Links::run_until_quiet(const graph::Ensemble& ensemble, std::vector<CubeController>& cubes, TrafficCounters& traffic) {
  long long rounds = 0;
  while (deliver(ensemble, cubes, traffic)) ++rounds;
  traffic.rounds += rounds;
  return rounds;
}

}  // namespace cubeswarm::swarm
