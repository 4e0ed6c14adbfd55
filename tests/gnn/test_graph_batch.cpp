#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gnn/graph_batch.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

TEST(GraphBatch, DisjointUnionOfEnsembles) {
  const graph::Ensemble a(testing::line_cells(3)), b(testing::ring_cells(3, 3));
  const GraphBatch batch = make_batch({&a, &b}, 3);
  EXPECT_EQ(batch.num_graphs(), 2);
  EXPECT_EQ(batch.num_nodes(), 11);
  EXPECT_EQ(batch.graph_offsets, (std::vector<std::int64_t>{0, 3, 11}));
  EXPECT_FALSE(batch.uniform());
  EXPECT_EQ(batch.node_graph[2].item<std::int64_t>(), 0);
  EXPECT_EQ(batch.node_graph[3].item<std::int64_t>(), 1);
  EXPECT_EQ(batch.graph_sizes[1].item<std::int64_t>(), 8);
  const auto nb = batch.neighbours;
  ASSERT_EQ(nb.sizes(), (torch::IntArrayRef{11, 9}));
  // Line cube 1 at (1, 0): west (offset 3) is cube 0, east (offset 5) is cube 2, north (offset 1) none.
  EXPECT_EQ(nb[1][3].item<std::int64_t>(), 0);
  EXPECT_EQ(nb[1][5].item<std::int64_t>(), 2);
  EXPECT_EQ(nb[1][1].item<std::int64_t>(), 11);
  for (std::int64_t i = 0; i < 11; ++i) EXPECT_EQ(nb[i][4].item<std::int64_t>(), i);  // centre is the cube itself
  // No edge crosses graphs.
  for (std::int64_t i = 3; i < 11; ++i)
    for (int o = 0; o < 9; ++o) EXPECT_TRUE(nb[i][o].item<std::int64_t>() >= 3) << i << " " << o;
}

TEST(GraphBatch, FromUnionStencilEqualsFromEnsembles) {
  const auto ensembles = testing::test_ensembles(10, 30, 4);
  const auto views = testing::pointers(ensembles);
  graph::Stencil stencil;
  stencil.kernel = 5;
  std::vector<std::int64_t> sizes;
  for (const auto* e : views) {
    graph::append_stencil(*e, 5, stencil.num_nodes, stencil);
    sizes.push_back(e->size());
  }
  const GraphBatch a = make_batch(views, 5), b = make_batch(stencil, sizes);
  EXPECT_TRUE(torch::equal(a.neighbours, b.neighbours));
  EXPECT_TRUE(torch::equal(a.node_graph, b.node_graph));
  EXPECT_EQ(a.graph_offsets, b.graph_offsets);
  sizes.back() += 1;
  EXPECT_THROW(make_batch(stencil, sizes), std::invalid_argument);
  EXPECT_THROW(make_batch(std::vector<const graph::Ensemble*>{}, 3), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::gnn
