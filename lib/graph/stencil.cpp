#include "graph/stencil.hpp"

#include <stdexcept>
#include <string>

namespace cubeswarm::graph {

void append_stencil(const Ensemble& ensemble, int kernel, int node_offset, Stencil& out, const Lattice& lattice) {
  if (kernel <= 0 || kernel % 2 == 0)
    throw std::invalid_argument("stencil kernel must be a positive odd number, got " + std::to_string(kernel));
  if (out.num_nodes > 0 && out.kernel != kernel)
    throw std::invalid_argument("cannot append a " + std::to_string(kernel) + "x" + std::to_string(kernel) +
                                " stencil to a " + std::to_string(out.kernel) + "x" + std::to_string(out.kernel) +
                                " one");
  if (out.num_nodes > 0 && out.dimension != lattice.dimension())
    throw std::invalid_argument("cannot append a " + lattice.name() + " lattice's stencil to a " +
                                std::to_string(out.dimension) + "D one");
  out.kernel = kernel;
  out.dimension = lattice.dimension();
  const int w = lattice.stencil_width(kernel);
  std::vector<Cell> offsets(w);
  for (int o = 0; o < w; ++o) offsets[o] = lattice.stencil_offset(kernel, o);
  const std::size_t base = out.index.size();
  out.index.resize(base + std::size_t(ensemble.size()) * w);
  std::int32_t* dst = out.index.data() + base;
  for (int i = 0; i < ensemble.size(); ++i) {
    const Cell p = ensemble.position(i);
    for (int o = 0; o < w; ++o) {
      const int c = ensemble.cube_at(p + offsets[o]);
      *dst++ = c == kNoCube ? kNoCube : c + node_offset;
    }
  }
  out.num_nodes += ensemble.size();
}

Stencil build_stencil(const Ensemble& ensemble, int kernel, const Lattice& lattice) {
  Stencil s;
  s.kernel = kernel;
  s.dimension = lattice.dimension();
  append_stencil(ensemble, kernel, 0, s, lattice);
  return s;
}

}  // namespace cubeswarm::graph
