// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/SparseCore>
#include <vector>

namespace magex::graph {

/// One end of an undirected edge as seen from a node.
struct Neighbour {
  int node = 0;
  double weight = 0.0;
};

/// An undirected edge with source < target.
struct Edge {
  int source = 0;
  int target = 0;
  double weight = 0.0;
};

/// A small weighted undirected graph without self-loops or parallel edges; value type.
/// Nodes are 0..num_nodes()-1. Weights are non-negative similarities (larger means closer).
class Graph {
 public:
  /// A graph of `num_nodes` isolated nodes (precondition: num_nodes >= 0).
  explicit Graph(int num_nodes = 0);

  int num_nodes() const { return static_cast<int>(adjacency_.size()); }
  int num_edges() const { return num_edges_; }

  /// Adds the edge {u, v} or replaces its weight. Preconditions: u != v, both in range,
  /// weight >= 0 and finite. O(degree).
  void add_edge(int u, int v, double weight);
  bool has_edge(int u, int v) const;
  /// The weight of {u, v}, 0 when there is no edge.
  double weight(int u, int v) const;
  /// Neighbours of `u` in the order their edges were added.
  const std::vector<Neighbour>& neighbours(int u) const { return adjacency_[check_node(u)]; }
  /// Weighted degree: the sum of the weights of the edges at `u`.
  double degree(int u) const;

  /// Connected component id per node; components are numbered 0.. in order of their smallest
  /// node. Edges of weight 0 still connect.
  std::vector<int> components() const;
  int num_components() const;
  /// True when the graph has one component (also for 0 or 1 nodes).
  bool is_connected() const { return num_components() <= 1; }

  /// All edges with source < target, sorted by (source, target).
  std::vector<Edge> edges() const;
  /// The symmetric weight matrix W, num_nodes x num_nodes.
  Eigen::SparseMatrix<double> weight_matrix() const;

 private:
  std::size_t check_node(int u) const;
  std::vector<std::vector<Neighbour>> adjacency_;
  int num_edges_ = 0;
};

}  // namespace magex::graph
