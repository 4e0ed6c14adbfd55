#include "env/moves.hpp"

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace cubeswarm::env {
namespace {

constexpr std::uint32_t bits(std::initializer_list<int> cells) {
  std::uint32_t word = 0;
  for (int c : cells) word |= std::uint32_t(1) << c;
  return word;
}

// SPEC §2, transcribed row by row in the order of trial.
const std::array<std::array<Manoeuvre, 8>, 2> kManoeuvres = {{
    {{
        {0, kCounterClockwise, bits({7, 8}), bits({12, 16, 17}), {+1, 0}},
        {1, kCounterClockwise, bits({6, 11}), bits({7, 8, 12}), {0, +1}},
        {2, kCounterClockwise, bits({15, 16}), bits({6, 7, 11}), {-1, 0}},
        {3, kCounterClockwise, bits({12, 17}), bits({11, 15, 16}), {0, -1}},
        {8, kCounterClockwise, bits({16}), bits({14, 15, 10, 11, 6, 7}), {-1, -1}},
        {9, kCounterClockwise, bits({7}), bits({8, 9, 12, 13, 16, 17}), {+1, +1}},
        {10, kCounterClockwise, bits({11}), bits({12, 6, 7, 8, 1, 2}), {-1, +1}},
        {11, kCounterClockwise, bits({12}), bits({11, 15, 16, 17, 21, 22}), {+1, -1}},
    }},
    {{
        {4, kClockwise, bits({6, 7}), bits({11, 15, 16}), {-1, 0}},
        {5, kClockwise, bits({11, 15}), bits({12, 16, 17}), {0, -1}},
        {6, kClockwise, bits({16, 17}), bits({7, 8, 12}), {+1, 0}},
        {7, kClockwise, bits({8, 12}), bits({6, 7, 11}), {0, +1}},
        {12, kClockwise, bits({12}), bits({11, 6, 7, 8, 2, 3}), {+1, +1}},
        {13, kClockwise, bits({11}), bits({12, 15, 16, 17, 20, 21}), {-1, -1}},
        {14, kClockwise, bits({16}), bits({17, 18, 12, 13, 7, 8}), {+1, -1}},
        {15, kClockwise, bits({7}), bits({5, 6, 10, 11, 15, 16}), {-1, +1}},
    }},
}};

constexpr bool fits(const Manoeuvre& m, std::uint32_t word) {
  return (word & m.occupied) == m.occupied && (word & m.empty) == 0;
}

// True iff some manoeuvre of `direction` fits: the test of first_fitting_manoeuvre without early exit,
// which the compiler turns into straight-line bit operations.
inline bool any_fits(std::uint32_t word, int direction) {
  bool any = false;
  for (const Manoeuvre& m : kManoeuvres[direction]) any |= fits(m, word);
  return any;
}

void check_action(const graph::Ensemble& ensemble, int action) {
  if (action < 0 || action >= 2 * ensemble.size())
    throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                std::to_string(2 * ensemble.size()) + ")");
}

}  // namespace

const std::array<Manoeuvre, 8>& manoeuvres(int direction) { return kManoeuvres[direction]; }

std::uint32_t surrounding_word(const graph::Ensemble& ensemble, int cube) {
  return surrounding_word_at(ensemble, ensemble.position(cube), cube);
}

std::uint32_t surrounding_word_at(const graph::Ensemble& ensemble, graph::Cell at, int absent) {
  std::uint32_t word = 0;
  int bit = 0;
  for (int dy = 2; dy >= -2; --dy)
    for (int dx = -2; dx <= 2; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const int there = ensemble.cube_at({at.x + dx, at.y + dy});
      word |= std::uint32_t(there != graph::kNoCube && there != absent) << bit;
      ++bit;
    }
  return word;
}

const Manoeuvre* first_fitting_manoeuvre(std::uint32_t word, int direction) {
  for (const Manoeuvre& m : kManoeuvres[direction])
    if (fits(m, word)) return &m;
  return nullptr;
}

void LegalMoves::compute(const graph::Ensemble& ensemble, Connectivity connectivity, std::uint8_t* mask) {
  const int n = ensemble.size();
  if (connectivity.is_global()) graph::cut_vertices(ensemble, cut_, scratch_);
  for (int i = 0; i < n; ++i) {
    mask[2 * i] = mask[2 * i + 1] = 0;
    if (connectivity.is_global() && cut_[i]) continue;
    const std::uint32_t word = surrounding_word(ensemble, i);
    const bool ccw = any_fits(word, kCounterClockwise), cw = any_fits(word, kClockwise);
    if (!(ccw || cw)) continue;
    if (!connectivity.is_global() && !graph::locally_removable(ensemble, i, connectivity.radius)) continue;
    mask[2 * i] = ccw;
    mask[2 * i + 1] = cw;
  }
}

std::vector<std::uint8_t> LegalMoves::compute(const graph::Ensemble& ensemble, Connectivity connectivity) {
  std::vector<std::uint8_t> mask(2 * std::size_t(ensemble.size()));
  compute(ensemble, connectivity, mask.data());
  return mask;
}

std::optional<Move> legal_move(const graph::Ensemble& ensemble, int action, Connectivity connectivity) {
  check_action(ensemble, action);
  const int cube = cube_of(action), direction = direction_of(action);
  const Manoeuvre* m = first_fitting_manoeuvre(surrounding_word(ensemble, cube), direction);
  if (!m) return std::nullopt;
  // Global: a cube whose face neighbours meet within radius 2 is removable (the local check is never
  // looser than the global one, SPEC §2), so only the rest need the O(N) search.
  const bool connected = connectivity.is_global()
                             ? graph::locally_removable(ensemble, cube, 2) || graph::removable(ensemble, cube)
                             : graph::locally_removable(ensemble, cube, connectivity.radius);
  if (!connected) return std::nullopt;
  const graph::Cell from = ensemble.position(cube);
  return Move{cube, direction, from, from + m->displacement};
}

Move move_of_legal_action(const graph::Ensemble& ensemble, int action) {
  check_action(ensemble, action);
  const int cube = cube_of(action), direction = direction_of(action);
  const Manoeuvre* m = first_fitting_manoeuvre(surrounding_word(ensemble, cube), direction);
  if (!m) throw std::invalid_argument("action " + std::to_string(action) + " is not legal: no manoeuvre fits");
  const graph::Cell from = ensemble.position(cube);
  return Move{cube, direction, from, from + m->displacement};
}

std::optional<Move> move_back(const graph::Ensemble& ensemble, int cube, graph::Cell back_to) {
  for (int d = 0; d < 2; ++d)
    if (std::optional<Move> m = legal_move(ensemble, action_of(cube, d), Connectivity::global()); m && m->to == back_to) return m;
  return std::nullopt;
}

std::vector<Move> legal_moves(const graph::Ensemble& ensemble, Connectivity connectivity) {
  LegalMoves computer;
  const std::vector<std::uint8_t> mask = computer.compute(ensemble, connectivity);
  std::vector<Move> moves;
  for (int a = 0; a < int(mask.size()); ++a)
    if (mask[a]) moves.push_back(move_of_legal_action(ensemble, a));
  return moves;
}

}  // namespace cubeswarm::env
