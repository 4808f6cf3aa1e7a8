// SPDX-License-Identifier: MIT
#include "magex/seg/region_graph_builder.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <tuple>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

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


constexpr double kSqrt2 = 1.4142135623730951;

// The free cells of a map as a compact graph: neighbour lists with the motion rule applied once,
// so the many centre-to-centre searches touch only free cells and never test bounds. Slots 0-3
// are straight steps, 4-7 diagonal; -1 marks no neighbour.
struct CompactGrid {
  std::vector<std::int32_t> id;  // per map cell: compact id or -1
  std::vector<std::int32_t> neighbours;  // 8 per compact cell

  explicit CompactGrid(const map::GridMap& map) : id(map.size(), -1) {
    std::int32_t next = 0;
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (map.is_free(i)) id[i] = next++;
    }
    neighbours.assign(static_cast<std::size_t>(next) * 8, -1);
    const int w = map.width();
    const int h = map.height();
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (id[i] < 0) continue;
      const Cell c = map.cell(i);
      auto at = [&](int dx, int dy) -> std::int32_t {
        const Cell n{c.x + dx, c.y + dy};
        if (n.x < 0 || n.y < 0 || n.x >= w || n.y >= h) return -1;
        return id[map.index(n)];
      };
      std::int32_t* out = &neighbours[static_cast<std::size_t>(id[i]) * 8];
      out[0] = at(-1, 0);
      out[1] = at(1, 0);
      out[2] = at(0, -1);
      out[3] = at(0, 1);
      out[4] = out[0] >= 0 && out[2] >= 0 ? at(-1, -1) : -1;
      out[5] = out[1] >= 0 && out[2] >= 0 ? at(1, -1) : -1;
      out[6] = out[0] >= 0 && out[3] >= 0 ? at(-1, 1) : -1;
      out[7] = out[1] >= 0 && out[3] >= 0 ? at(1, 1) : -1;
    }
  }
  std::size_t size() const { return neighbours.size() / 8; }
};

// Single-source search on a CompactGrid with width-1 buckets (exact, as detail::GridSearch),
// stopping once every cell flagged in `is_target` is settled (`targets` of them).
class CompactSearch {
 public:
  explicit CompactSearch(const CompactGrid& grid)
      : grid_(grid), distance_(grid.size()), settled_(grid.size(), 0), buckets_(4) {}

  const std::vector<double>& run(std::int32_t source, const std::vector<std::uint8_t>& is_target,
                                 int targets) {
    std::fill(distance_.begin(), distance_.end(), std::numeric_limits<double>::infinity());
    ++epoch_;
    for (auto& b : buckets_) b.clear();
    distance_[static_cast<std::size_t>(source)] = 0.0;
    buckets_[0].push_back(source);
    std::size_t pending = 1;
    int remaining = targets;
    for (std::size_t k = 0; pending > 0 && remaining > 0; ++k) {
      std::vector<std::int32_t>& bucket = buckets_[k % 4];
      for (std::size_t q = 0; q < bucket.size() && remaining > 0; ++q) {
        const auto u = static_cast<std::size_t>(bucket[q]);
        --pending;
        if (settled_[u] == epoch_ || static_cast<std::size_t>(distance_[u]) != k) continue;
        settled_[u] = epoch_;
        if (is_target[u] != 0) --remaining;
        const double du = distance_[u];
        const std::int32_t* nb = &grid_.neighbours[u * 8];
        for (int s = 0; s < 8; ++s) {
          if (nb[s] < 0) continue;
          const auto v = static_cast<std::size_t>(nb[s]);
          const double d = du + (s < 4 ? 1.0 : kSqrt2);
          if (d < distance_[v]) {
            distance_[v] = d;
            buckets_[static_cast<std::size_t>(d) % 4].push_back(nb[s]);
            ++pending;
          }
        }
      }
      bucket.clear();
    }
    return distance_;
  }

 private:
  const CompactGrid& grid_;
  std::vector<double> distance_;
  std::vector<std::uint32_t> settled_;
  std::uint32_t epoch_ = 0;
  std::vector<std::vector<std::int32_t>> buckets_;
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
  // One search per centre; the search from i stops once every centre j > i is settled, and the
  // matrix is filled symmetrically (path distance is symmetric under the motion rule).
  const CompactGrid grid(map);
  CompactSearch search(grid);
  std::vector<std::int32_t> centre_id(ku);
  for (std::size_t i = 0; i < ku; ++i) centre_id[i] = grid.id[map.index(g.nodes[i].centre)];
  std::vector<std::uint8_t> is_target(grid.size(), 0);
  for (std::size_t i = 0; i < ku; ++i) is_target[static_cast<std::size_t>(centre_id[i])] = 1;
  for (std::size_t i = 0; i < ku; ++i) {
    g.centre_distance[i * ku + i] = 0.0;
    is_target[static_cast<std::size_t>(centre_id[i])] = 0;  // only later centres are targets
    if (i + 1 == ku) break;
    const std::vector<double>& d =
        search.run(centre_id[i], is_target, static_cast<int>(ku - i - 1));
    for (std::size_t j = i + 1; j < ku; ++j) {
      g.centre_distance[i * ku + j] = g.centre_distance[j * ku + i] =
          d[static_cast<std::size_t>(centre_id[j])];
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
