#include "gnn/graph_batch.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <ATen/ATen.h>

namespace cubeswarm::gnn {

bool GraphBatch::uniform() const {
  for (std::int64_t g = 1; g < num_graphs(); ++g)
    if (graph_size(g) != graph_size(0)) return false;
  return true;
}

GraphBatch make_batch(const std::vector<const graph::Ensemble*>& ensembles, int kernel, const graph::Lattice& lattice,
                      const CubeMemory& memory) {
  if (ensembles.empty()) throw std::invalid_argument("make_batch: no ensembles");
  if (!memory.empty() && memory.size() != ensembles.size())
    throw std::invalid_argument("make_batch: memory for " + std::to_string(memory.size()) + " ensembles, " +
                                std::to_string(ensembles.size()) + " given");
  graph::Stencil stencil;
  stencil.kernel = kernel;
  stencil.dimension = lattice.dimension();
  std::vector<std::int64_t> sizes;
  sizes.reserve(ensembles.size());
  std::size_t total = 0;
  for (const graph::Ensemble* e : ensembles) total += std::size_t(e->size());
  stencil.index.reserve(total * std::size_t(lattice.stencil_width(kernel)));
  for (const graph::Ensemble* e : ensembles) {
    graph::append_stencil(*e, kernel, stencil.num_nodes, stencil, lattice);
    sizes.push_back(e->size());
  }
  GraphBatch batch = make_batch(stencil, sizes);
  if (!memory.empty()) {
    batch.moved = at::empty({batch.num_nodes()}, at::kByte);
    std::uint8_t* moved = batch.moved.data_ptr<std::uint8_t>();
    for (std::size_t g = 0; g < ensembles.size(); ++g)
      moved = std::copy_n(memory[g], ensembles[g]->size(), moved);
  }
  return batch;
}

GraphBatch make_batch(const graph::Stencil& union_stencil, const std::vector<std::int64_t>& nodes_per_graph) {
  if (nodes_per_graph.empty()) throw std::invalid_argument("make_batch: no graphs");
  GraphBatch batch;
  batch.kernel = union_stencil.kernel;
  batch.dimension = union_stencil.dimension;
  batch.graph_offsets.assign(1, 0);
  for (std::size_t g = 0; g < nodes_per_graph.size(); ++g) {
    if (nodes_per_graph[g] <= 0)
      throw std::invalid_argument("make_batch: graph " + std::to_string(g) + " has no nodes");
    batch.graph_offsets.push_back(batch.graph_offsets.back() + nodes_per_graph[g]);
  }
  const std::int64_t n = batch.num_nodes();
  const std::int64_t width = union_stencil.width();
  if (n != union_stencil.num_nodes || std::int64_t(union_stencil.index.size()) != n * width)
    throw std::invalid_argument("make_batch: the graphs hold " + std::to_string(n) + " nodes but the stencil " +
                                std::to_string(union_stencil.num_nodes));

  batch.neighbours = at::empty({n, width}, at::kLong);
  std::int64_t* nb = batch.neighbours.data_ptr<std::int64_t>();
  for (std::int64_t i = 0; i < n * width; ++i) {
    const std::int32_t v = union_stencil.index[i];
    if (v >= n) throw std::invalid_argument("make_batch: stencil entry " + std::to_string(v) + " out of range");
    nb[i] = v < 0 ? n : v;
  }
  batch.node_graph = at::empty({n}, at::kLong);
  batch.graph_sizes = at::empty({batch.num_graphs()}, at::kLong);
  std::int64_t* ng = batch.node_graph.data_ptr<std::int64_t>();
  for (std::int64_t g = 0; g < batch.num_graphs(); ++g) {
    batch.graph_sizes.data_ptr<std::int64_t>()[g] = batch.graph_size(g);
    for (std::int64_t i = batch.graph_offsets[g]; i < batch.graph_offsets[g + 1]; ++i) ng[i] = g;
  }
  return batch;
}

}  // namespace cubeswarm::gnn
