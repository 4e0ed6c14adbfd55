#pragma once
// Global voting against the centralised greedy evaluation, move for move (issue 12): where two runs
// from the same start part, the swarm's arithmetic order (per-cube float products) and the batched
// forward's rounded a near-tie differently; the margin there says how near.
#include <vector>

#include <nlohmann/json.hpp>

#include "graph/cell.hpp"
#include "swarm/swarm_episodes.hpp"

namespace cubeswarm::swarm {

struct PathComparison {
  int episodes = 0;
  int identical = 0;          ///< episodes with the same configuration after every move
  long long moves_compared = 0;  ///< moves until the end or the first difference
  std::vector<float> margins_at_split;  ///< per differing episode: the swarm's margin (best − next logit) there
};

/// `centralised[i]`: the configurations of eval's episode i (start, then one per move).
/// Needs the swarm run with record_paths and global voting.
PathComparison compare_paths(const SwarmSummary& swarm, const std::vector<std::vector<std::vector<graph::Cell>>>& centralised);

/// {"episodes", "identical", "moves_compared", "splits", "max_margin_at_split", "margins_at_split"}.
nlohmann::json to_json(const PathComparison& comparison);

}  // namespace cubeswarm::swarm
