#pragma once
// Shared by the harnesses of the weight formats a cube carries: accepted weights must run.
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "graph/ensemble.hpp"
#include "swarm/sync_swarm.hpp"

namespace cubeswarm::fuzz {

/// A swarm of three cubes carrying `weights` decides under global voting: at most one move, an action
/// of the ensemble (cube · 2 + direction).
inline void require_swarm_decides(const swarm::ControllerWeights& weights) {
  const graph::Ensemble three({{0, 0}, {1, 0}, {1, 1}});
  swarm::SyncSwarm swarm(weights, {});
  const swarm::Decision decision = swarm.decide(three);
  require(decision.actions.size() <= 1, std::to_string(decision.actions.size()) + " moves under global voting");
  for (const int action : decision.actions)
    require(action >= 0 && action < 2 * three.size(), "action " + std::to_string(action) + " out of range");
}

}  // namespace cubeswarm::fuzz
