// SPDX-License-Identifier: MIT
#include "magex/seg/region_graph_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <tuple>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "seg/detail/assign.hpp"
#include "seg/detail/grid_search.hpp"

namespace magex::seg {

void GraphConfig::validate() const {
  auto text = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  if (!(distance_threshold >= 0.0) || std::isnan(distance_threshold)) {
    throw ConfigError("distance_threshold", text(distance_threshold), "must be >= 0");
  }
  if (!(min_rejoin_weight >= 0.0 && min_rejoin_weight <= 1.0)) {
    throw ConfigError("min_rejoin_weight", text(min_rejoin_weight), "must be in [0, 1]");
  }
}

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    return true;
  }
};

}  // namespace

RegionGraph build_region_graph(const map::GridMap& map, const Segmentation& segmentation,
                               const GraphConfig& config) {
  config.validate();
  MAGEX_CHECK_EQ(segmentation.width, map.width());
  MAGEX_CHECK_EQ(segmentation.height, map.height());
  RegionGraph g;
  g.width = map.width();
  g.height = map.height();
  g.labels = segmentation.labels;
  const int k = segmentation.num_segments();
  const std::vector<int> sizes = segmentation.sizes();
  for (int i = 0; i < k; ++i) {
    g.nodes.push_back({i, segmentation.centres[static_cast<std::size_t>(i)],
                       sizes[static_cast<std::size_t>(i)]});
  }
  const std::size_t ku = static_cast<std::size_t>(k);
  g.centre_distance.assign(ku * ku, std::numeric_limits<double>::infinity());
  const std::vector<std::uint8_t> free = detail::free_mask(map);
  detail::GridSearch search(map.width(), map.height());
  for (int i = 0; i < k; ++i) {
    const detail::Source source{map.index(g.nodes[static_cast<std::size_t>(i)].centre), 0};
    search.run(free, std::span<const detail::Source>(&source, 1));
    for (int j = 0; j < k; ++j) {
      g.centre_distance[static_cast<std::size_t>(i) * ku + static_cast<std::size_t>(j)] =
          search.distance()[map.index(g.nodes[static_cast<std::size_t>(j)].centre)];
    }
  }
  // Exact symmetry: searches from either end may differ in the last bits.
  for (std::size_t i = 0; i < ku; ++i) {
    g.centre_distance[i * ku + i] = 0.0;
    for (std::size_t j = i + 1; j < ku; ++j) {
      const double d = std::min(g.centre_distance[i * ku + j], g.centre_distance[j * ku + i]);
      g.centre_distance[i * ku + j] = g.centre_distance[j * ku + i] = d;
    }
  }
  std::vector<std::tuple<double, int, int>> pairs;
  double d_min = std::numeric_limits<double>::infinity();
  double d_max = 0.0;
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      const double d = g.distance(i, j);
      if (!std::isfinite(d)) continue;
      pairs.emplace_back(d, i, j);
      d_min = std::min(d_min, d);
      d_max = std::max(d_max, d);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  const double span = d_max - d_min;
  auto weight = [&](double d) { return span > 0.0 ? (d_max - d) / span : 1.0; };
  auto normalised = [&](double d) { return span > 0.0 ? (d - d_min) / span : 0.0; };
  UnionFind components(k);
  std::vector<RegionEdge> edges;
  std::vector<bool> used(pairs.size(), false);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto& [d, i, j] = pairs[p];
    if (normalised(d) > config.distance_threshold + 1e-12) continue;
    edges.push_back({i, j, d, weight(d)});
    components.unite(i, j);
    used[p] = true;
  }
  // Rejoin what the cut split, shortest pairs first (Kruskal).
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    if (used[p]) continue;
    const auto& [d, i, j] = pairs[p];
    if (components.unite(i, j)) {
      edges.push_back({i, j, d, std::max(weight(d), config.min_rejoin_weight)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const RegionEdge& a, const RegionEdge& b) {
    return a.source != b.source ? a.source < b.source : a.target < b.target;
  });
  g.edges = std::move(edges);
  g.params["distance_threshold"] = config.distance_threshold;
  g.params["min_rejoin_weight"] = config.min_rejoin_weight;
  g.params["d_min_cells"] = pairs.empty() ? 0.0 : d_min;
  g.params["d_max_cells"] = pairs.empty() ? 0.0 : d_max;
  return g;
}

graph::Graph to_graph(const RegionGraph& region_graph) {
  graph::Graph g(region_graph.num_nodes());
  for (const RegionEdge& e : region_graph.edges) g.add_edge(e.source, e.target, e.weight);
  return g;
}

Segmentation to_segmentation(const RegionGraph& region_graph) {
  Segmentation s;
  s.width = region_graph.width;
  s.height = region_graph.height;
  s.labels = region_graph.labels;
  for (const RegionNode& n : region_graph.nodes) s.centres.push_back(n.centre);
  return s;
}

}  // namespace magex::seg
