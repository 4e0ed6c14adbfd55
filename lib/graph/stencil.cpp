#include "graph/stencil.hpp"

#include <stdexcept>
#include <string>

namespace cubeswarm::graph {

Cell stencil_offset(int kernel, int o) {
  const int h = kernel / 2;
  return {o % kernel - h, h - o / kernel};
}

int stencil_index(int kernel, Cell offset) {
  const int h = kernel / 2;
  return (h - offset.y) * kernel + (offset.x + h);
}

void append_stencil(const Ensemble& ensemble, int kernel, int node_offset, Stencil& out) {
  if (kernel <= 0 || kernel % 2 == 0)
    throw std::invalid_argument("stencil kernel must be a positive odd number, got " + std::to_string(kernel));
  if (out.num_nodes > 0 && out.kernel != kernel)
    throw std::invalid_argument("cannot append a " + std::to_string(kernel) + "x" + std::to_string(kernel) +
                                " stencil to a " + std::to_string(out.kernel) + "x" + std::to_string(out.kernel) +
                                " one");
  out.kernel = kernel;
  const int w = kernel * kernel;
  std::vector<Cell> offsets(w);
  for (int o = 0; o < w; ++o) offsets[o] = stencil_offset(kernel, o);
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

Stencil build_stencil(const Ensemble& ensemble, int kernel) {
  Stencil s;
  s.kernel = kernel;
  append_stencil(ensemble, kernel, 0, s);
  return s;
}

}  // namespace cubeswarm::graph
