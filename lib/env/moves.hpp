#pragma once
// The move rules of SPEC §2: the 16 manoeuvres of the table (first fit wins), the connectivity
// condition (global: cut vertices; local: search within a Chebyshev window of radius r), the
// legal-action mask over all A·N actions of a swarm model (env/swarm_model.hpp; pivot2d: A = 2), and
// applying a move. The free functions below are pivot2d's; other models answer the same questions
// through their SwarmModel.
//
// The 5×5 surrounding of a cube is a 24-bit word: bit k set iff surrounding cell k of SPEC §2 (row by
// row from dy = +2, left to right, skipping the cube itself) is occupied. Each manoeuvre is then two bit
// masks, and the mask costs O(1) per cube after one O(N) cut-vertex pass.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "graph/connectivity.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {

enum Direction : int { kCounterClockwise = 0, kClockwise = 1 };

/// Action a in [0, 2N): cube a / 2, direction a % 2 (SPEC §1).
constexpr int action_of(int cube, int direction) { return 2 * cube + direction; }
constexpr int cube_of(int action) { return action / 2; }
constexpr int direction_of(int action) { return action % 2; }

/// Bit index (0..23) of the surrounding cell at `offset` (|dx|, |dy| <= 2, not (0, 0)).
constexpr int surrounding_bit(graph::Cell offset) {
  const int k = (2 - offset.y) * 5 + (offset.x + 2);
  return k > 12 ? k - 1 : k;
}
/// Inverse of surrounding_bit.
constexpr graph::Cell surrounding_offset(int bit) {
  const int k = bit >= 12 ? bit + 1 : bit;
  return {k % 5 - 2, 2 - k / 5};
}

struct Manoeuvre {
  int row;                    // pivot2d: the row number '#' of the SPEC §2 table; else its number
  int direction;              // the cube's action it belongs to (pivot2d: a Direction)
  std::uint32_t occupied;     // surrounding bits that must be occupied
  std::uint32_t empty;        // surrounding bits that must be empty
  graph::Cell displacement;   // where the cube goes, relative to where it is
};

/// The manoeuvres of one direction in their order of trial (SPEC §2).
const std::vector<Manoeuvre>& manoeuvres(int direction);

struct ActionPlane;

/// The 24-bit occupancy word of the 5×5 surrounding of `cube` in the x-y plane.
std::uint32_t surrounding_word(const graph::Ensemble& ensemble, int cube);
/// The word of the surrounding of cell `at` with cube `absent` taken out (where that cube would see the
/// others from `at`: a walk of one cube over the fixed rest), in the x-y plane or in `plane`.
std::uint32_t surrounding_word_at(const graph::Ensemble& ensemble, graph::Cell at, int absent);
std::uint32_t surrounding_word_at(const graph::Ensemble& ensemble, graph::Cell at, int absent, const ActionPlane& plane);

/// The first manoeuvre of `direction` that fits `word`, or nullptr.
const Manoeuvre* first_fitting_manoeuvre(std::uint32_t word, int direction);

/// Which connectivity check condition 1 uses: global (cut vertices of the whole face graph) or the
/// local search within Chebyshev radius `radius` (SPEC §2, test time).
struct Connectivity {
  int radius = -1;  // < 0: global
  static constexpr Connectivity global() { return {-1}; }
  static constexpr Connectivity local(int r) { return {r}; }
  bool is_global() const { return radius < 0; }
};

class SwarmModel;
const SwarmModel& pivot2d();

/// A move of `cube` from `from` to `to` (positions before and after).
struct Move {
  int cube = 0;
  int direction = 0;  // the cube's action (pivot2d: 0 ccw, 1 cw; see the swarm model)
  graph::Cell from, to;
};

/// Computes legal-action masks of one swarm model, reusing its scratch buffers between calls.
class LegalMoves {
 public:
  explicit LegalMoves(const SwarmModel& model = pivot2d()) : model_(&model) {}

  /// mask[a] = 1 iff action a is legal, for all a in [0, A·N); `mask` must hold A·N bytes.
  /// Global: O(N). Local radius r: O(N) plus O(r²) per cube whose manoeuvre fits.
  void compute(const graph::Ensemble& ensemble, Connectivity connectivity, std::uint8_t* mask);
  std::vector<std::uint8_t> compute(const graph::Ensemble& ensemble, Connectivity connectivity);
  /// Brings a local mask of the ensemble before a move from `from` to `to` up to date after it
  /// (`ensemble` is the one after). A cube's entries depend only on the cells within Chebyshev distance
  /// max(r, 2) of it (its 5×5 surrounding words and the window of the local search), so only the cubes
  /// that near `from` or `to` are recomputed: O(max(r, 2)^d · r²) instead of O(N · r²).
  void update_local(const graph::Ensemble& ensemble, Connectivity connectivity, std::uint8_t* mask,
                    graph::Cell from, graph::Cell to);
  const SwarmModel& model() const { return *model_; }

 private:
  void compute_cube(const graph::Ensemble& ensemble, int cube, Connectivity connectivity, std::uint8_t* mask);
  const SwarmModel* model_;
  std::vector<std::uint8_t> cut_;
  std::vector<std::uint32_t> words_;  // one surrounding word per plane of the model
  graph::CutVertexScratch scratch_;
};

/// The move that action `action` makes under `connectivity`, or nullopt when it is illegal.
/// A single check: O(r²) for the local condition; the global one is O(1) when the cube's neighbours
/// meet within radius 2 (then they meet globally), else an O(N) search.
std::optional<Move> legal_move(const graph::Ensemble& ensemble, int action, Connectivity connectivity);

/// The move of a legal action (the caller knows it is legal, e.g. from a mask): manoeuvre only, O(1).
/// Throws std::invalid_argument if no manoeuvre fits.
Move move_of_legal_action(const graph::Ensemble& ensemble, int action);

/// The legal move (global check) of `cube` straight back to `back_to`, or nullopt: what undoes the move
/// that brought it from there (every legal move has one, test Moves.EveryLegalMoveIsReversible).
std::optional<Move> move_back(const graph::Ensemble& ensemble, int cube, graph::Cell back_to);

/// Every legal move, sorted by cube then direction.
std::vector<Move> legal_moves(const graph::Ensemble& ensemble, Connectivity connectivity);

/// Applies a move (as returned above) to the ensemble.
inline void apply(graph::Ensemble& ensemble, const Move& move) { ensemble.move(move.cube, move.to); }

}  // namespace cubeswarm::env
