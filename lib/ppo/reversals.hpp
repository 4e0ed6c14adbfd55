#pragma once
// Reversal labels. A shortest reconfiguration never undoes its previous move (that returns to the state
// before it), yet greedy policies with a local view fail mostly that way: every greedy loop of the
// cnn 3×3 line models checked (N = 9, the issue-10 grid; N = 16, the range model of docs/SCALING.md) was
// a 2-cycle, one cube pivoting back and forth. The trainer lowers the probability of the move straight
// back with the loss −log(1 − π(reverse | s)) (TrainConfig::reversal_coef), and logs how often the
// sampled policy took it.
#include <cstdint>
#include <vector>

#include "env/swarm_model.hpp"
#include "ppo/rollout_buffer.hpp"

namespace cubeswarm::ppo {

/// reverse[i] = the action that moves the cube of the previous step (same environment, same episode)
/// straight back to where it was, or −1 where the previous step is not in the rollout (the rollout's
/// first step, an episode's first step) or moved nothing (an illegal action). Every legal move has such
/// an inverse (test Moves.EveryLegalMoveIsReversible). Only the buffer is read, so a resumed run labels
/// exactly as an uninterrupted one.
void label_reversals(const RolloutBuffer& buffer, const env::SwarmModel& swarm, std::vector<std::int64_t>& reverse);

}  // namespace cubeswarm::ppo
