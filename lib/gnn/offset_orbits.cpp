#include "gnn/offset_orbits.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>


namespace cubeswarm::gnn {
namespace {

void check_kernel(int kernel) {
  if (kernel <= 0 || kernel % 2 == 0)
    throw std::invalid_argument("kernel must be a positive odd number, got " + std::to_string(kernel));
}

std::vector<int> mirror_offsets(int kernel, const graph::Lattice& lattice) {
  std::vector<int> mirror(lattice.stencil_width(kernel));
  for (int o = 0; o < int(mirror.size()); ++o) {
    const graph::Cell d = lattice.stencil_offset(kernel, o);
    mirror[o] = lattice.stencil_index(kernel, {-d.x, d.y, d.z});
  }
  return mirror;
}

void fill_mirror_orbits(OffsetOrbits& orbits) {
  orbits.mirror_orbit.resize(orbits.members.size());
  for (std::size_t t = 0; t < orbits.members.size(); ++t)
    orbits.mirror_orbit[t] = orbits.orbit_of_offset[orbits.mirror_offset[orbits.members[t].front()]];
}

}  // namespace

bool OffsetOrbits::mirror_symmetric() const {
  for (int t = 0; t < num_orbits(); ++t)
    if (mirror_orbit[t] != t) return false;
  return true;
}

OffsetOrbits offset_orbits(int kernel, const graph::Lattice& lattice) {
  check_kernel(kernel);
  OffsetOrbits orbits;
  orbits.kernel = kernel;
  orbits.orbit_of_offset.assign(lattice.stencil_width(kernel), -1);
  for (int o = 0; o < int(orbits.orbit_of_offset.size()); ++o) {
    if (orbits.orbit_of_offset[o] >= 0) continue;
    const int t = orbits.num_orbits();
    orbits.members.emplace_back();
    const graph::Cell d = lattice.stencil_offset(kernel, o);
    for (int r = 0; r < lattice.num_rotations(); ++r) {
      const int member = lattice.stencil_index(kernel, lattice.apply(r, d));
      if (orbits.orbit_of_offset[member] < 0) {
        orbits.orbit_of_offset[member] = t;
        orbits.members[t].push_back(member);
      }
    }
    std::sort(orbits.members[t].begin(), orbits.members[t].end());
  }
  orbits.mirror_offset = mirror_offsets(kernel, lattice);
  fill_mirror_orbits(orbits);
  return orbits;
}

OffsetOrbits singleton_groups(int kernel, const graph::Lattice& lattice) {
  check_kernel(kernel);
  OffsetOrbits groups;
  groups.kernel = kernel;
  for (int o = 0; o < lattice.stencil_width(kernel); ++o) {
    groups.orbit_of_offset.push_back(o);
    groups.members.push_back({o});
  }
  groups.mirror_offset = mirror_offsets(kernel, lattice);
  fill_mirror_orbits(groups);
  return groups;
}

}  // namespace cubeswarm::gnn
