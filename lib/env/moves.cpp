#include "env/moves.hpp"

#include "env/swarm_model.hpp"

#include <algorithm>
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

}  // namespace

const std::vector<Manoeuvre>& manoeuvres(int direction) { return pivot2d().manoeuvres(direction); }

std::uint32_t surrounding_word(const graph::Ensemble& ensemble, int cube) {
  return surrounding_word_at(ensemble, ensemble.position(cube), cube);
}

std::uint32_t surrounding_word_at(const graph::Ensemble& ensemble, graph::Cell at, int absent) {
  return surrounding_word_at(ensemble, at, absent, ActionPlane{});
}

namespace {

// The 24 cells in bit order; `cell_at(du, dv)` places them.
template <class CellAt>
std::uint32_t surrounding_word_of(const graph::Ensemble& ensemble, int absent, CellAt cell_at) {
  std::uint32_t word = 0;
  int bit = 0;
  for (int dv = 2; dv >= -2; --dv)
    for (int du = -2; du <= 2; ++du) {
      if (du == 0 && dv == 0) continue;
      const int there = ensemble.cube_at(cell_at(du, dv));
      word |= std::uint32_t(there != graph::kNoCube && there != absent) << bit;
      ++bit;
    }
  return word;
}

}  // namespace

std::uint32_t surrounding_word_at(const graph::Ensemble& ensemble, graph::Cell at, int absent, const ActionPlane& plane) {
  // The x-y plane with constant offsets (the mask's hot loop for every 2D model), other planes along
  // their axes.
  if (plane == ActionPlane{})
    return surrounding_word_of(ensemble, absent, [at](int du, int dv) { return graph::Cell{at.x + du, at.y + dv, at.z}; });
  return surrounding_word_of(ensemble, absent, [&](int du, int dv) { return at + plane.to_lattice({du, dv}); });
}

const Manoeuvre* first_fitting_manoeuvre(std::uint32_t word, int direction) {
  return pivot2d().first_fitting(word, direction);
}

const SwarmModel& pivot2d() {
  // Rotations keep a pivot's sense, mirrors swap it (graph/cell.hpp).
  static const SwarmModel model(
      "pivot2d", graph::Lattice::square(), {"ccw", "cw"},
      {std::vector<Manoeuvre>(kManoeuvres[0].begin(), kManoeuvres[0].end()),
       std::vector<Manoeuvre>(kManoeuvres[1].begin(), kManoeuvres[1].end())},
      {}, {{0, 1}, {0, 1}, {0, 1}, {0, 1}, {1, 0}, {1, 0}, {1, 0}, {1, 0}});
  return model;
}

void LegalMoves::compute(const graph::Ensemble& ensemble, Connectivity connectivity, std::uint8_t* mask) {
  if (connectivity.is_global()) graph::cut_vertices(ensemble, cut_, scratch_);
  for (int i = 0; i < ensemble.size(); ++i) compute_cube(ensemble, i, connectivity, mask);
}

void LegalMoves::compute_cube(const graph::Ensemble& ensemble, int cube, Connectivity connectivity, std::uint8_t* mask) {
  const int per_cube = model_->actions_per_cube();
  std::uint8_t* cube_mask = mask + std::size_t(per_cube) * cube;
  std::fill(cube_mask, cube_mask + per_cube, std::uint8_t(0));
  if (connectivity.is_global() && cut_[cube]) return;
  const graph::Cell at = ensemble.position(cube);
  words_.resize(model_->planes().size());
  for (std::size_t p = 0; p < words_.size(); ++p) words_[p] = surrounding_word_at(ensemble, at, cube, model_->planes()[p]);
  bool any = false;
  for (int k = 0; k < per_cube; ++k) any |= cube_mask[k] = model_->any_fits(words_[model_->plane_index(k)], k);
  if (any && !connectivity.is_global() && !graph::locally_removable(ensemble, cube, connectivity.radius))
    std::fill(cube_mask, cube_mask + per_cube, std::uint8_t(0));
}

void LegalMoves::update_local(const graph::Ensemble& ensemble, Connectivity connectivity, std::uint8_t* mask,
                              graph::Cell from, graph::Cell to) {
  if (connectivity.is_global()) throw std::logic_error("update_local needs a local connectivity check");
  // The surrounding words reach 2 cells in every plane of the model, the local window r; along z only
  // when the ensemble spans depth or this move changed z (else every cube sits in the move's plane).
  const int reach = std::max(connectivity.radius, 2);
  const graph::Cell low{std::min(from.x, to.x) - reach, std::min(from.y, to.y) - reach, std::min(from.z, to.z) - reach};
  const graph::Cell high{std::max(from.x, to.x) + reach, std::max(from.y, to.y) + reach, std::max(from.z, to.z) + reach};
  const bool depth = ensemble.spans_depth() || from.z != to.z;
  for (int z = depth ? low.z : from.z; z <= (depth ? high.z : from.z); ++z)
    for (int y = low.y; y <= high.y; ++y)
      for (int x = low.x; x <= high.x; ++x)
        if (const int cube = ensemble.cube_at({x, y, z}); cube != graph::kNoCube)
          compute_cube(ensemble, cube, connectivity, mask);
}

std::vector<std::uint8_t> LegalMoves::compute(const graph::Ensemble& ensemble, Connectivity connectivity) {
  std::vector<std::uint8_t> mask(std::size_t(model_->num_actions(ensemble.size())));
  compute(ensemble, connectivity, mask.data());
  return mask;
}

std::optional<Move> legal_move(const graph::Ensemble& ensemble, int action, Connectivity connectivity) {
  return pivot2d().legal_move(ensemble, action, connectivity);
}

Move move_of_legal_action(const graph::Ensemble& ensemble, int action) {
  return pivot2d().move_of_legal_action(ensemble, action);
}

std::optional<Move> move_back(const graph::Ensemble& ensemble, int cube, graph::Cell back_to) {
  return pivot2d().move_back(ensemble, cube, back_to);
}

std::vector<Move> legal_moves(const graph::Ensemble& ensemble, Connectivity connectivity) {
  return pivot2d().legal_moves(ensemble, connectivity);
}

}  // namespace cubeswarm::env
