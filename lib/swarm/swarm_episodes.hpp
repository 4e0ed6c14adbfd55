#pragma once
// Episodes of the decentralised swarm from the same seeded starts as `cubeswarm eval` (SPEC §7): the
// starts of episode i come from stream derive_seed(seed, i), frozen starts are counted apart, and every
// executed move is checked globally. Success, moves per cube (successes), makespan, rounds, messages
// and bytes, collisions and globally illegal moves.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/moves.hpp"
#include "env/target.hpp"
#include "graph/cell.hpp"
#include "swarm/controller_weights.hpp"
#include "swarm/sync_swarm.hpp"

namespace cubeswarm::swarm {

struct SwarmRunConfig {
  SwarmConfig swarm;
  int episodes = 500;
  std::uint64_t seed = 1'000'000;  ///< as EvalConfig::seed
  int max_steps = 0;               ///< decisions per episode; 0 = the target's S_max
  bool record_paths = false;       ///< configurations after every round with a move
  /// End an episode as failed when it returns to a configuration it had: the synchronous swarm decides
  /// as a function of the configuration alone, so it would repeat the cycle until the step limit.
  bool end_loops = true;
};

struct SwarmEpisode {
  bool success = false, frozen = false, stuck = false, looped = false;
  int moves = 0;               ///< sequential moves (all cubes)
  int makespan = 0;            ///< rounds in which at least one cube moved
  int decisions = 0;
  long long rounds = 0;        ///< message rounds and move rounds
  long long messages = 0, bytes = 0, relays = 0;
  int collisions = 0, globally_illegal = 0, missed_neighbours = 0;
  int max_relay_hops = 0;
  std::vector<float> margins;  ///< per decision: best vote − next best legal logit (global voting)
  std::vector<std::vector<graph::Cell>> path;
};

struct SwarmSummary {
  SwarmRunConfig config;
  int num_cubes = 0, vote_distance = 0;
  double success_rate = 0, moves_per_cube = 0, makespan_per_cube = 0, rounds_per_cube = 0;
  double makespan_ratio = 0;  ///< mean makespan / moves over successes
  double moves_per_round = 0; ///< all episodes: moves / rounds with a move (parallelism, success or not)
  double messages_per_cube_per_decision = 0, bytes_per_cube_per_decision = 0, relay_share = 0;
  long long collisions = 0, globally_illegal_moves = 0, missed_neighbours = 0, decisions = 0;
  int frozen_starts = 0, stuck_episodes = 0, looped_episodes = 0, max_relay_hops = 0;
  long long multiply_adds_per_cube_per_decision = 0;
  std::vector<SwarmEpisode> results;
};

/// The start of eval's episode `episode`: random growth from stream derive_seed(seed, episode).
std::vector<graph::Cell> eval_start(const env::Target& target, std::uint64_t seed, int episode);
/// True when no legal move exists at all (global check): eval counts such starts apart.
bool frozen(const graph::Ensemble& ensemble);
/// Cells a move occupies while it happens: start, end and the cells its manoeuvre needs empty.
std::vector<graph::Cell> move_footprint(const graph::Ensemble& ensemble, const env::Move& move);
bool footprints_meet(const std::vector<graph::Cell>& a, const std::vector<graph::Cell>& b);

SwarmSummary run_swarm(const ControllerWeights& weights, const env::Target& target, const SwarmRunConfig& config);

/// `cubeswarm swarm`'s object: success_rate, moves_per_cube, makespan_per_cube, rounds_per_cube,
/// messages_per_cube_per_decision, bytes_per_cube_per_decision, collisions, globally_illegal_moves,
/// episodes, and the settings.
nlohmann::json to_json(const SwarmSummary& summary);

}  // namespace cubeswarm::swarm
