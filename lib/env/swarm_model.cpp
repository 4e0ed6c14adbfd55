#include "env/swarm_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "graph/connectivity.hpp"

namespace cubeswarm::env {

SwarmModel::SwarmModel(std::string name, const graph::Lattice& lattice, std::vector<std::string> action_names,
                       std::vector<std::vector<Manoeuvre>> manoeuvres, std::vector<ActionPlane> planes,
                       std::vector<std::vector<int>> symmetry)
    : name_(std::move(name)),
      lattice_(&lattice),
      action_names_(std::move(action_names)),
      manoeuvres_(std::move(manoeuvres)),
      symmetry_(std::move(symmetry)) {
  if (manoeuvres_.empty() || action_names_.size() != manoeuvres_.size())
    throw std::logic_error("swarm model " + name_ + ": one name per action needed");
  if (planes.empty()) planes.assign(manoeuvres_.size(), ActionPlane{});
  if (planes.size() != manoeuvres_.size()) throw std::logic_error("swarm model " + name_ + ": one plane per action needed");
  for (const ActionPlane& p : planes) {
    auto it = std::find(planes_.begin(), planes_.end(), p);
    plane_of_action_.push_back(int(it - planes_.begin()));
    if (it == planes_.end()) planes_.push_back(p);
  }
  if (int(symmetry_.size()) != lattice.num_symmetries())
    throw std::logic_error("swarm model " + name_ + ": one action map per lattice symmetry needed");
  for (const std::vector<int>& map : symmetry_)
    if (map.size() != manoeuvres_.size()) throw std::logic_error("swarm model " + name_ + ": bad symmetry table");
}

const Manoeuvre* SwarmModel::first_fitting(std::uint32_t word, int k) const {
  for (const Manoeuvre& m : manoeuvres_[k])
    if ((word & m.occupied) == m.occupied && (word & m.empty) == 0) return &m;
  return nullptr;
}

void SwarmModel::check_action(const graph::Ensemble& ensemble, int action) const {
  if (action < 0 || action >= num_actions(ensemble.size()))
    throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                std::to_string(num_actions(ensemble.size())) + ")");
}

const Manoeuvre* SwarmModel::fitting_manoeuvre(const graph::Ensemble& ensemble, int action) const {
  check_action(ensemble, action);
  const int cube = cube_of(action), k = direction_of(action);
  return first_fitting(surrounding_word_at(ensemble, ensemble.position(cube), cube, plane(k)), k);
}

std::optional<Move> SwarmModel::legal_move(const graph::Ensemble& ensemble, int action, Connectivity connectivity) const {
  const Manoeuvre* m = fitting_manoeuvre(ensemble, action);
  if (!m) return std::nullopt;
  const int cube = cube_of(action);
  // Global: a cube whose face neighbours meet within radius 2 is removable (the local check is never
  // looser than the global one, SPEC §2), so only the rest need the O(N) search.
  const bool connected = connectivity.is_global()
                             ? graph::locally_removable(ensemble, cube, 2) || graph::removable(ensemble, cube)
                             : graph::locally_removable(ensemble, cube, connectivity.radius);
  if (!connected) return std::nullopt;
  const graph::Cell from = ensemble.position(cube);
  return Move{cube, direction_of(action), from, from + plane(direction_of(action)).to_lattice(m->displacement)};
}

Move SwarmModel::move_of_legal_action(const graph::Ensemble& ensemble, int action) const {
  const Manoeuvre* m = fitting_manoeuvre(ensemble, action);
  if (!m) throw std::invalid_argument("action " + std::to_string(action) + " is not legal: no manoeuvre fits");
  const int cube = cube_of(action);
  const graph::Cell from = ensemble.position(cube);
  return Move{cube, direction_of(action), from, from + plane(direction_of(action)).to_lattice(m->displacement)};
}

std::optional<Move> SwarmModel::move_back(const graph::Ensemble& ensemble, int cube, graph::Cell back_to) const {
  for (int k = 0; k < actions_per_cube(); ++k)
    if (std::optional<Move> m = legal_move(ensemble, action_of(cube, k), Connectivity::global()); m && m->to == back_to)
      return m;
  return std::nullopt;
}

std::vector<Move> SwarmModel::legal_moves(const graph::Ensemble& ensemble, Connectivity connectivity) const {
  LegalMoves computer(*this);
  const std::vector<std::uint8_t> mask = computer.compute(ensemble, connectivity);
  std::vector<Move> moves;
  for (int a = 0; a < int(mask.size()); ++a)
    if (mask[a]) moves.push_back(move_of_legal_action(ensemble, a));
  return moves;
}

const std::vector<std::string>& swarm_names() {
  static const std::vector<std::string> names = {"pivot2d", "slide2d", "pivot3d"};
  return names;
}

const SwarmModel& swarm_model(const std::string& name) {
  if (name == "pivot2d") return pivot2d();
  if (name == "slide2d") return slide2d();
  if (name == "pivot3d") return pivot3d();
  std::string known;
  for (const std::string& n : swarm_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown swarm '" + name + "' (known: " + known + ")");
}

}  // namespace cubeswarm::env
