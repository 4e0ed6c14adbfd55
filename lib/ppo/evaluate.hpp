#pragma once
// The evaluation protocol of SPEC §7: episodes from seeded initial configurations, test-time masks
// from the local connectivity check at the model's receptive-field radius, every executed move also
// checked globally, success rate, moves per cube and the ratio to the exact optimum.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/random.hpp"
#include "env/target.hpp"
#include "env/vec_env.hpp"
#include "graph/cell.hpp"

namespace cubeswarm::gnn {
class PolicyNetImpl;
class PolicyEnsemble;
}

namespace cubeswarm::ppo {

/// greedy: arg-max (the paper's default); sample: draw from the masked distribution; unstuck: arg-max,
/// except sampling whenever the ensemble is in a configuration it already had in this episode.
enum class ActionMode { kGreedy, kSample, kUnstuck };
ActionMode parse_action_mode(const std::string& text);  // throws std::invalid_argument
std::string to_string(ActionMode mode);

/// Which of several best legal actions an arg-max takes. Cubes with the same surroundings get the same
/// logits, bit for bit, so ties are common in large ensembles: two tips of two arms of a line are one
/// view. first: the lowest action index (torch's arg-max; every result before this option); the same
/// cube then wins every tie with its twins, and at 50 cubes that cube walks round the whole ensemble back
/// to its place (docs/SCALING.md). random: uniformly among the actions whose score is within
/// kTieTolerance of the best, from the episode's own stream (greedy with ties broken randomly, as
/// Sutton & Barto define it). stale: the action of the cube that moved least recently (one that never
/// moved first), then the lowest index; a cube that just arrived at a tip then yields to an unmoved tip
/// of the same view, and each cube needs to know only when it last moved. Its choices depend on the
/// cubes' order of last moves, so with end_loops a loop is a return to a configuration with that order.
/// Every move taken is still an arg-max move.
enum class TieBreak { kFirst, kRandom, kStale };
TieBreak parse_tie_break(const std::string& text);  // throws std::invalid_argument
std::string to_string(TieBreak ties);
/// Scores closer than this count as tied: the same computation in batches of different composition
/// rounds differently (float), by far less.
inline constexpr float kTieTolerance = 1e-5f;
/// The arg-max of `scores` over the legal actions of `mask` (n of each, at least one legal): the first
/// maximum; with TieBreak::kRandom one of the legal scores within kTieTolerance of it, uniformly from
/// `rng`; with TieBreak::kStale the one of those whose cube (action / actions_per_cube) has the smallest
/// `last_moved` (the move at which it last moved, -1 = never; required then), the first of equals.
int greedy_action(const float* scores, const std::uint8_t* mask, std::size_t n, TieBreak ties, env::Rng& rng,
                  const int* last_moved = nullptr, int actions_per_cube = 1);

/// Which moves back a greedy policy is kept from (off: none; every move taken is still the arg-max of
/// the moves left, and when nothing is left the episode is stuck). walk: the cube that made the last
/// moves does not move into a cell it held during them (env::CubeWalk), which would close a one-cube
/// loop; a cube needs only its own moves for that, so the swarm runs it too. configuration: no move to a
/// configuration the episode had, with the state the policy's choices depend on (the tie rule's order of
/// last moves, the memory): no loop can close (a tabu list in search terms); it needs the episode's
/// visited set, so it is eval's only. Both change which move is taken, unlike a tie rule.
enum class NoRevisit { kOff, kWalk, kConfiguration };
NoRevisit parse_no_revisit(const std::string& text);  // throws std::invalid_argument
std::string to_string(NoRevisit rule);

struct EvalConfig {
  int episodes = 500;
  std::uint64_t seed = 1'000'000;  ///< episode i starts from stream derive_seed(seed, i); distinct from training seeds
  ActionMode mode = ActionMode::kGreedy;
  int radius = -1;       ///< local connectivity radius of the masks; -1 = global check
  int max_steps = 0;     ///< 0 = the target's S_max
  TieBreak ties = TieBreak::kFirst;  ///< greedy (and unstuck's arg-max): which of tied best actions
  env::StartDistribution start = env::StartDistribution::random_growth();
  std::vector<graph::Cell> start_cells;  ///< when not empty: every episode starts here (morphing)
  bool optimal = true;   ///< compute the exact optimum of each start (N <= 11 only)
  bool record_paths = false;
  /// Without the optimum (N > 11): the admissible lower bound of every start (env/lower_bound.hpp), and
  /// the planner's moves (env/planner.hpp) for the first `planner_episodes` starts (seconds each at N ~ 100).
  int planner_episodes = 50;
  /// Greedy only: end an episode as failed when it returns to a configuration it had (cube for cube):
  /// arg-max on the same input repeats the same cycle until S_max. Off by default, because batch
  /// composition can round a near-tie differently; for large N, where S_max grows as N·D.
  bool end_loops = false;
  NoRevisit no_revisit = NoRevisit::kOff;  ///< greedy only: which moves back the arg-max may not make
  /// Greedy only: step the episodes one after another with gnn::LocalInference, recomputing after a
  /// move only the cubes it can change (cost per step independent of N; for N in the thousands). The
  /// same decisions as the batched forward up to float rounding of near-ties (dense float kernels).
  bool incremental = false;
  /// Keep every episode's start configuration (EpisodeResult::start), e.g. to replay it or plan from it.
  bool record_starts = false;
};

struct EpisodeResult {
  bool success = false;
  int moves = 0;                 ///< moves executed until success (or until the episode ended)
  int optimal = -1;              ///< exact minimum from the start; -1 when not computed
  int globally_illegal = 0;      ///< executed moves the global check would have refused
  int optimal_moves = 0;         ///< executed moves that were optimal (one closer to the target); with the optimum
  bool stuck = false;            ///< ended early: no locally legal action (with no_revisit: none it leaves)
  bool looped = false;           ///< ended early: greedy returned to a configuration (end_loops)
  int loop_length = 0;           ///< moves since it first had that configuration (end_loops; unstuck: the last revisit's)
  int loop_cubes = 0;            ///< distinct cubes that moved in that loop (1: one cube walked round and back)
  /// Ended (loop or no locally legal action) where the test-time mask let no cube move but the loop's,
  /// while the global check would have let another move: a local check's lock (its window cannot see
  /// round the ensemble's long cycles), not the policy's choice alone. Never with the global check.
  bool locked = false;
  bool frozen = false;           ///< the start has no legal move at all (global check): not run
  int lower_bound = -1;          ///< admissible bound from the start; -1 when not computed
  int planner = -1;              ///< the planner's moves from the start; -1 when not computed or it failed
  bool planner_failed = false;
  std::vector<std::vector<graph::Cell>> path;  ///< configurations visited (record_paths)
  std::vector<graph::Cell> start;              ///< the start configuration (record_starts)
};

struct EvalSummary {
  EvalConfig config;
  int num_cubes = 0;
  int episodes = 0;
  double success_rate = 0;
  double moves_per_cube = 0;           ///< mean of moves / N over successes
  double optimal_moves_per_cube = 0;   ///< the optimum of the same (successful) starts, per cube
  double optimal_ratio = 0;            ///< mean of moves / optimal over successes (NaN without optimum)
  long long globally_illegal_moves = 0;
  double optimal_move_share = 0;       ///< executed moves (all episodes) that were optimal (NaN without optimum)
  int stuck_episodes = 0;
  int looped_episodes = 0;
  int longest_loop = 0;                ///< the longest loop_length of the looped episodes
  int single_cube_loops = 0;           ///< looped episodes whose loop was one cube's walk (loop_cubes 1)
  int locked_episodes = 0;             ///< looped or stuck episodes that the local check had locked (EpisodeResult::locked)
  /// Starts without any legal move (possible above 11 cubes: pivot reconfiguration graphs are not
  /// connected in general). They are counted here and left out of success_rate's denominator.
  int frozen_starts = 0;
  double lower_bound_ratio = 0;        ///< mean of moves / lower bound over successes (NaN without bounds)
  double planner_ratio = 0;            ///< mean of moves / planner's moves over successes it planned (NaN: none)
  /// The planner's and the policy's moves per cube over the starts of planner_ratio (successes it
  /// planned), so that the two compare on the same starts (NaN: none).
  double planner_moves_per_cube = 0;
  double moves_per_cube_planner_starts = 0;
  double lower_bound_per_cube = 0;     ///< mean lower bound per cube over all starts (NaN without bounds)
  int planner_starts = 0;              ///< starts given to the planner
  int planner_failures = 0;            ///< of those, the ones it found no plan for
  std::vector<EpisodeResult> results;
};

/// Runs all episodes as one batch (one forward per step for every episode still running), or one by one
/// with config.incremental. The policy is one network, or an ensemble acting on its members' mean logits
/// (gnn/policy_ensemble.hpp).
EvalSummary evaluate(const gnn::PolicyEnsemble& policy, const env::Target& target, const EvalConfig& config);
EvalSummary evaluate(gnn::PolicyNetImpl& net, const env::Target& target, const EvalConfig& config);

/// The JSON object `cubeswarm eval` prints: success_rate, moves_per_cube, optimal_ratio,
/// optimal_moves_per_cube, optimal_move_share, globally_illegal_moves, stuck_episodes, episodes, mode,
/// radius, seed (ties when not first, no_revisit when on); without the optimum also lower_bound_ratio, planner_ratio, planner_moves_per_cube,
/// moves_per_cube_planner_starts, planner_starts, planner_failures, lower_bound_per_cube; frozen_starts,
/// and looped_episodes with longest_loop and single_cube_loops, when not zero; locked_episodes when
/// some episode looped or was stuck.
nlohmann::json to_json(const EvalSummary& summary);

}  // namespace cubeswarm::ppo
