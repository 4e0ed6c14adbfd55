#pragma once
// A swarm model: which actions each cube has and when they are legal. The environment, the batched
// environments, the solver and PPO see a swarm only through this class, so one code base trains
// several kinds of modular robot (docs/swarms.md):
//   pivot2d  the pivoting cubes of SPEC §2 (2 actions per cube: 0 = counter-clockwise, 1 = clockwise)
//   slide2d  sliding squares (8 actions per cube, one per destination: 0..3 slide E, N, W, S;
//            4..7 convex transition to NE, NW, SW, SE)
//   pivot3d  ESA's 3D programmable cubes (6 actions per cube, as ESA's code numbers them: plane a / 2 =
//            x-y, y-z, x-z, sense a % 2 = 0 counter-clockwise, 1 clockwise; docs/pivot3d-rules.md)
// All are tables of manoeuvres on the 5×5 surrounding word of env/moves.hpp, read in the action's plane
// (the x-y plane in 2D): an action is legal when one of its manoeuvres fits the cube's surrounding and
// the rest of the ensemble stays connected without the cube (the connectivity condition of SPEC §2,
// global or local).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "env/moves.hpp"
#include "graph/cell.hpp"
#include "graph/ensemble.hpp"
#include "graph/lattice.hpp"

namespace cubeswarm::env {

/// The plane an action's manoeuvres are read in: surrounding offset (du, dv) is the cell du·u + dv·v away
/// (bits as env::surrounding_bit), and a displacement (du, dv) moves the cube by du·u + dv·v.
struct ActionPlane {
  graph::Cell u{1, 0, 0}, v{0, 1, 0};
  graph::Cell to_lattice(graph::Cell in_plane) const { return in_plane.x * u + in_plane.y * v; }
  friend bool operator==(const ActionPlane& a, const ActionPlane& b) { return a.u == b.u && a.v == b.v; }
};

class SwarmModel {
 public:
  /// `manoeuvres[k]`: the manoeuvres of action k in their order of trial (the first that fits decides the
  /// move); `planes[k]`: the plane they are read in (empty: the x-y plane for every action);
  /// `symmetry[s][k]`: the action that does what k does in the image under the lattice's symmetry s.
  SwarmModel(std::string name, const graph::Lattice& lattice, std::vector<std::string> action_names,
             std::vector<std::vector<Manoeuvre>> manoeuvres, std::vector<ActionPlane> planes,
             std::vector<std::vector<int>> symmetry);

  const std::string& name() const { return name_; }
  const graph::Lattice& lattice() const { return *lattice_; }
  int actions_per_cube() const { return int(manoeuvres_.size()); }
  const std::string& action_name(int k) const { return action_names_[k]; }
  const std::vector<Manoeuvre>& manoeuvres(int k) const { return manoeuvres_[k]; }
  const ActionPlane& plane(int k) const { return planes_[plane_of_action_[k]]; }
  /// The distinct planes, and which one action k uses (LegalMoves reads one word per plane).
  const std::vector<ActionPlane>& planes() const { return planes_; }
  int plane_index(int k) const { return plane_of_action_[k]; }
  /// The action of the mirrored/rotated ensemble that corresponds to action k (lattice().apply).
  int symmetric_action(int s, int k) const { return symmetry_[s][k]; }

  /// Action a in [0, A·N): cube a / A, the cube's action k = a % A (A = actions_per_cube()).
  int action_of(int cube, int k) const { return actions_per_cube() * cube + k; }
  int cube_of(int action) const { return action / actions_per_cube(); }
  int direction_of(int action) const { return action % actions_per_cube(); }
  int num_actions(int num_cubes) const { return actions_per_cube() * num_cubes; }

  /// The first manoeuvre of action k that fits the surrounding `word`, or nullptr.
  const Manoeuvre* first_fitting(std::uint32_t word, int k) const;
  bool any_fits(std::uint32_t word, int k) const { return first_fitting(word, k) != nullptr; }

  /// The move that `action` makes under `connectivity`, or nullopt when it is illegal. O(1) as a rule
  /// (see env::legal_move). Throws std::invalid_argument for an out-of-range action.
  std::optional<Move> legal_move(const graph::Ensemble& ensemble, int action, Connectivity connectivity) const;
  /// The move of an action known to be legal: manoeuvre only. Throws std::invalid_argument if none fits.
  Move move_of_legal_action(const graph::Ensemble& ensemble, int action) const;
  /// The legal move (global check) of `cube` straight back to `back_to`, or nullopt.
  std::optional<Move> move_back(const graph::Ensemble& ensemble, int cube, graph::Cell back_to) const;
  /// Every legal move, sorted by cube then action.
  std::vector<Move> legal_moves(const graph::Ensemble& ensemble, Connectivity connectivity) const;

 private:
  void check_action(const graph::Ensemble& ensemble, int action) const;
  /// The manoeuvre that `action` makes, or nullptr (geometry only).
  const Manoeuvre* fitting_manoeuvre(const graph::Ensemble& ensemble, int action) const;

  std::string name_;
  const graph::Lattice* lattice_;
  std::vector<std::string> action_names_;
  std::vector<std::vector<Manoeuvre>> manoeuvres_;
  std::vector<ActionPlane> planes_;
  std::vector<int> plane_of_action_;
  std::vector<std::vector<int>> symmetry_;
};

const SwarmModel& pivot2d();  // defined with SPEC §2's table in moves.cpp
const SwarmModel& slide2d();  // slide2d.cpp
const SwarmModel& pivot3d();  // pivot3d.cpp
/// The names `--swarm` takes, in order: pivot2d, slide2d, pivot3d.
const std::vector<std::string>& swarm_names();
/// The model of that name; throws std::invalid_argument listing the names.
const SwarmModel& swarm_model(const std::string& name);

}  // namespace cubeswarm::env
