#include "gnn/offset_orbits.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "graph/stencil.hpp"

namespace cubeswarm::gnn {
namespace {

void check_kernel(int kernel) {
  if (kernel <= 0 || kernel % 2 == 0)
    throw std::invalid_argument("kernel must be a positive odd number, got " + std::to_string(kernel));
}

std::vector<int> mirror_offsets(int kernel) {
  std::vector<int> mirror(kernel * kernel);
  for (int o = 0; o < kernel * kernel; ++o) {
    const graph::Cell d = graph::stencil_offset(kernel, o);
    mirror[o] = graph::stencil_index(kernel, {-d.x, d.y});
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

OffsetOrbits offset_orbits(int kernel) {
  check_kernel(kernel);
  OffsetOrbits orbits;
  orbits.kernel = kernel;
  orbits.orbit_of_offset.assign(kernel * kernel, -1);
  for (int o = 0; o < kernel * kernel; ++o) {
    if (orbits.orbit_of_offset[o] >= 0) continue;
    const int t = orbits.num_orbits();
    orbits.members.emplace_back();
    graph::Cell d = graph::stencil_offset(kernel, o);
    for (int r = 0; r < 4; ++r, d = graph::Cell{-d.y, d.x}) {
      const int member = graph::stencil_index(kernel, d);
      if (orbits.orbit_of_offset[member] < 0) {
        orbits.orbit_of_offset[member] = t;
        orbits.members[t].push_back(member);
      }
    }
    std::sort(orbits.members[t].begin(), orbits.members[t].end());
  }
  orbits.mirror_offset = mirror_offsets(kernel);
  fill_mirror_orbits(orbits);
  return orbits;
}

OffsetOrbits singleton_groups(int kernel) {
  check_kernel(kernel);
  OffsetOrbits groups;
  groups.kernel = kernel;
  for (int o = 0; o < kernel * kernel; ++o) {
    groups.orbit_of_offset.push_back(o);
    groups.members.push_back({o});
  }
  groups.mirror_offset = mirror_offsets(kernel);
  fill_mirror_orbits(groups);
  return groups;
}

}  // namespace cubeswarm::gnn
