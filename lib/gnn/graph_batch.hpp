#pragma once
// A disjoint union of ensembles, one forward pass for all (as PyTorch Geometric's Batch).
#include <cstdint>
#include <vector>

#include <ATen/core/Tensor.h>

#include "graph/ensemble.hpp"
#include "graph/lattice.hpp"
#include "graph/stencil.hpp"

namespace cubeswarm::gnn {

/// Nodes are the cubes of all graphs, graph g's cubes at rows [graph_offsets[g], graph_offsets[g+1])
/// in their ensemble's order. All tensors are CPU int64.
struct GraphBatch {
  int kernel = 1;                      // stencil width k the neighbour index covers
  int dimension = 2;                   // of the lattice: k^dimension offsets per node
  at::Tensor neighbours;               // [num_nodes, k^dimension]: node at offset o of node i, or num_nodes (no cube)
  at::Tensor node_graph;               // [num_nodes]: graph of each node
  at::Tensor graph_sizes;              // [num_graphs]: nodes per graph
  std::vector<std::int64_t> graph_offsets;  // [num_graphs + 1]: first node of each graph, then num_nodes
  at::Tensor moved;                    // [num_nodes] uint8: 1 where the cube has moved in its episode; undefined without memory

  std::int64_t num_graphs() const { return std::int64_t(graph_offsets.size()) - 1; }
  std::int64_t num_nodes() const { return graph_offsets.back(); }
  std::int64_t graph_size(std::int64_t g) const { return graph_offsets[g + 1] - graph_offsets[g]; }
  /// True when all graphs have the same number of nodes (then per-graph ops are plain reshapes).
  bool uniform() const;
  const graph::Lattice& lattice() const { return dimension == 3 ? graph::Lattice::cubic() : graph::Lattice::square(); }
};

/// What the cubes of each ensemble remember, for networks with memory (ModelConfig::memory "moved"):
/// one pointer per ensemble to its N flags, 1 where the cube has moved since its episode began
/// (env::Environment::moved). Empty: no memory.
using CubeMemory = std::vector<const std::uint8_t*>;

/// Builds the batch of `ensembles` with a k-wide neighbour index on `lattice`, with their memory when
/// given (one entry per ensemble). Throws std::invalid_argument for an empty list, a bad kernel or a
/// memory of another length.
GraphBatch make_batch(const std::vector<const graph::Ensemble*>& ensembles, int kernel,
                      const graph::Lattice& lattice = graph::Lattice::square(), const CubeMemory& memory = {});
/// From the stencil of a disjoint union (graph::append_stencil with node offsets) and the node count of
/// each graph (summing to union_stencil.num_nodes; checked).
GraphBatch make_batch(const graph::Stencil& union_stencil, const std::vector<std::int64_t>& nodes_per_graph);

}  // namespace cubeswarm::gnn
