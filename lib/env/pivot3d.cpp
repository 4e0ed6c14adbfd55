// ESA's 3D programmable cubes (SpOC 3, esa/SpOC3 "Challenge 3 Programmable Cubes"; the rules as that code
// applies them are written down in docs/pivot3d-rules.md). A cube pivots about an edge it shares with a
// neighbour, in one of three planes: action a turns it in plane a / 2 (0 = x-y, 1 = y-z, 2 = x-z, in
// ESA's order) with sense a % 2 (0 = counter-clockwise, 1 = clockwise as seen with the plane's first
// axis to the right and its second axis up). In its plane the move is exactly a 2D pivot: ESA's 16
// patterns per plane are SPEC §2's table, read on the 5×5 surrounding in that plane only (cubes off the
// plane neither block nor support it). Condition 1 is the same connectivity check over all six faces.
#include <array>
#include <vector>

#include "env/swarm_model.hpp"

namespace cubeswarm::env {
namespace {

// ESA's planes as (u, v): x-y, y-z, x-z.
const std::array<ActionPlane, 3> kPlanes = {{{{1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, 1}}, {{1, 0, 0}, {0, 0, 1}}}};

int dot(graph::Cell a, graph::Cell b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// The action doing in the image under symmetry s what action k does: the plane holding the images of k's
// axes, and the same sense iff the in-plane part of the map keeps orientation (its 2×2 determinant is 1).
std::vector<std::vector<int>> plane_symmetries(const graph::Lattice& lattice) {
  std::vector<std::vector<int>> maps(lattice.num_symmetries());
  for (int s = 0; s < lattice.num_symmetries(); ++s)
    for (int k = 0; k < 6; ++k) {
      const graph::Cell u = lattice.apply(s, kPlanes[k / 2].u), v = lattice.apply(s, kPlanes[k / 2].v);
      for (int p = 0; p < 3; ++p) {
        const ActionPlane& q = kPlanes[p];
        const int det = dot(u, q.u) * dot(v, q.v) - dot(u, q.v) * dot(v, q.u);
        if (det != 0) maps[s].push_back(2 * p + (det > 0 ? k % 2 : 1 - k % 2));
      }
    }
  return maps;
}

}  // namespace

const SwarmModel& pivot3d() {
  static const SwarmModel model = [] {
    std::vector<std::vector<Manoeuvre>> manoeuvres;
    std::vector<ActionPlane> planes;
    for (int a = 0; a < 6; ++a) {
      manoeuvres.push_back(pivot2d().manoeuvres(a % 2));
      for (Manoeuvre& m : manoeuvres.back()) m.direction = a;
      planes.push_back(kPlanes[a / 2]);
    }
    return SwarmModel("pivot3d", graph::Lattice::cubic(), {"xy-ccw", "xy-cw", "yz-ccw", "yz-cw", "xz-ccw", "xz-cw"},
                      std::move(manoeuvres), std::move(planes), plane_symmetries(graph::Lattice::cubic()));
  }();
  return model;
}

}  // namespace cubeswarm::env
