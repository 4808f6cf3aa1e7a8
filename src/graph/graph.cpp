// SPDX-License-Identifier: MIT
#include "magex/graph/graph.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "magex/core/check.hpp"

namespace magex::graph {

Graph::Graph(int num_nodes) {
  MAGEX_CHECK(num_nodes >= 0);
  adjacency_.resize(static_cast<std::size_t>(num_nodes));
}

std::size_t Graph::check_node(int u) const {
  MAGEX_CHECK(u >= 0 && u < num_nodes());
  return static_cast<std::size_t>(u);
}

void Graph::add_edge(int u, int v, double weight) {
  MAGEX_CHECK(u != v);
  MAGEX_CHECK(weight >= 0.0 && std::isfinite(weight));
  auto set = [&](int a, int b) {
    auto& list = adjacency_[check_node(a)];
    for (Neighbour& n : list) {
      if (n.node == b) {
        n.weight = weight;
        return false;
      }
    }
    list.push_back({b, weight});
    return true;
  };
  const bool added = set(u, v);
  set(v, u);
  if (added) ++num_edges_;
}

bool Graph::has_edge(int u, int v) const {
  const auto& list = adjacency_[check_node(u)];
  check_node(v);
  return std::any_of(list.begin(), list.end(), [v](const Neighbour& n) { return n.node == v; });
}

double Graph::weight(int u, int v) const {
  check_node(v);
  for (const Neighbour& n : adjacency_[check_node(u)]) {
    if (n.node == v) return n.weight;
  }
  return 0.0;
}

double Graph::degree(int u) const {
  double sum = 0.0;
  for (const Neighbour& n : adjacency_[check_node(u)]) sum += n.weight;
  return sum;
}

std::vector<int> Graph::components() const {
  std::vector<int> component(adjacency_.size(), -1);
  std::vector<int> stack;
  int next = 0;
  for (int start = 0; start < num_nodes(); ++start) {
    if (component[static_cast<std::size_t>(start)] >= 0) continue;
    component[static_cast<std::size_t>(start)] = next;
    stack.push_back(start);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (const Neighbour& n : adjacency_[static_cast<std::size_t>(u)]) {
        int& c = component[static_cast<std::size_t>(n.node)];
        if (c < 0) {
          c = next;
          stack.push_back(n.node);
        }
      }
    }
    ++next;
  }
  return component;
}

int Graph::num_components() const {
  const std::vector<int> component = components();
  return component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
}

std::vector<Edge> Graph::edges() const {
  std::vector<Edge> out;
  out.reserve(static_cast<std::size_t>(num_edges_));
  for (int u = 0; u < num_nodes(); ++u) {
    for (const Neighbour& n : adjacency_[static_cast<std::size_t>(u)]) {
      if (u < n.node) out.push_back({u, n.node, n.weight});
    }
  }
  std::sort(out.begin(), out.end(), [](const Edge& a, const Edge& b) {
    return a.source != b.source ? a.source < b.source : a.target < b.target;
  });
  return out;
}

Eigen::SparseMatrix<double> Graph::weight_matrix() const {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(2 * num_edges_));
  for (int u = 0; u < num_nodes(); ++u) {
    for (const Neighbour& n : adjacency_[static_cast<std::size_t>(u)]) {
      triplets.emplace_back(u, n.node, n.weight);
    }
  }
  Eigen::SparseMatrix<double> w(num_nodes(), num_nodes());
  w.setFromTriplets(triplets.begin(), triplets.end());
  return w;
}

}  // namespace magex::graph
