#pragma once
// Revisit labels. A shortest reconfiguration never returns to a configuration it had, yet greedy
// policies with a local view fail mostly that way. At N = 9 and 16 (the issue-10 grid; the range model
// of docs/SCALING.md) every greedy loop checked was a 2-cycle, one cube pivoting back and forth; at
// N = 25 they are 5- and 6-cycles in which two cubes take each other's places (scripts/trace_greedy.py,
// docs/SCALING.md). The trainer lowers the probability of every move back to one of the last `window`
// configurations of the episode with the loss −log(1 − Σ_{a revisits} π(a | s)) (TrainConfig::reversal_coef,
// TrainConfig::revisit_window; window 1 = the move straight back), and logs how often the sampled policy
// took such a move.
#include <cstdint>
#include <vector>

#include "env/swarm_model.hpp"
#include "ppo/rollout_buffer.hpp"

namespace cubeswarm::ppo {

/// Label slots per sample: `window` for the moves back to the last `window` configurations, and one for
/// its own move when that was one of a loop that ended the episode (RolloutBuffer::loop_lengths).
inline int revisit_slots(int window) { return window + 1; }

/// revisit[i·revisit_slots(window) + k]: the distinct actions that take sample i's configuration to one
/// of the configurations of the `window` steps before it in the same environment and episode (the step
/// before first: the move straight back), and sample i's own action when it was one of the moves of a
/// loop that ended the episode (buffer.loop_lengths at the closing step, however long the loop; the
/// loop's moves before the rollout's first step are not in the buffer), −1 in the remaining slots.
/// Under the arg-max policy every move of such a loop leads back round it, so each is labelled.
/// A configuration one move away differs from the current one in one cell: its cube there moves to the
/// missing cell, if that move is legal. Steps before the rollout's first or the episode's first are not looked at; an illegal action
/// (nothing moved) gives no label for the step before. Only the buffer is read, so a resumed run labels
/// exactly as an uninterrupted one.
void label_revisits(const RolloutBuffer& buffer, const env::SwarmModel& swarm, int window,
                    std::vector<std::int64_t>& revisit);

}  // namespace cubeswarm::ppo
