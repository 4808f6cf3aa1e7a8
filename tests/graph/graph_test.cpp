// SPDX-License-Identifier: MIT
#include "magex/graph/graph.hpp"

#include <gtest/gtest.h>

namespace magex::graph {
namespace {

TEST(Graph, AddEdgeIsSymmetricAndReplacesWeight) {
  Graph g(3);
  g.add_edge(0, 2, 0.5);
  EXPECT_TRUE(g.has_edge(2, 0));
  EXPECT_DOUBLE_EQ(g.weight(2, 0), 0.5);
  g.add_edge(2, 0, 0.25);
  EXPECT_EQ(g.num_edges(), 1);
  EXPECT_DOUBLE_EQ(g.weight(0, 2), 0.25);
  EXPECT_DOUBLE_EQ(g.weight(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(g.degree(0), 0.25);
}

TEST(Graph, ComponentsAreNumberedBySmallestNode) {
  Graph g(5);
  g.add_edge(3, 4, 1.0);
  g.add_edge(0, 2, 1.0);
  EXPECT_EQ(g.components(), (std::vector<int>{0, 1, 0, 2, 2}));
  EXPECT_EQ(g.num_components(), 3);
  EXPECT_FALSE(g.is_connected());
  g.add_edge(1, 3, 0.0);  // a zero-weight edge still connects
  g.add_edge(2, 1, 1.0);
  EXPECT_TRUE(g.is_connected());
}

TEST(Graph, EmptyAndSingleNodeGraphsAreConnected) {
  EXPECT_TRUE(Graph(0).is_connected());
  EXPECT_EQ(Graph(0).num_components(), 0);
  EXPECT_TRUE(Graph(1).is_connected());
}

TEST(Graph, EdgesAndWeightMatrixAgree) {
  Graph g(3);
  g.add_edge(2, 1, 0.75);
  g.add_edge(1, 0, 0.5);
  const auto edges = g.edges();
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].source, 0);
  EXPECT_EQ(edges[0].target, 1);
  EXPECT_EQ(edges[1].source, 1);
  EXPECT_EQ(edges[1].target, 2);
  const Eigen::MatrixXd w(g.weight_matrix());
  EXPECT_DOUBLE_EQ(w(1, 2), 0.75);
  EXPECT_DOUBLE_EQ(w(2, 1), 0.75);
  EXPECT_DOUBLE_EQ(w(0, 2), 0.0);
}

TEST(GraphDeathTest, SelfLoopIsAProgrammerError) {
  Graph g(2);
  EXPECT_DEATH(g.add_edge(1, 1, 1.0), "u != v");
}

}  // namespace
}  // namespace magex::graph
