// SPDX-License-Identifier: MIT
#include "magex/seg/region_graph_builder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <sstream>
#include <tuple>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/map/motion_grid.hpp"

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

// Single-source searches on the map's motion grid (legal moves precomputed, a padded grid so no
// bounds are tested), stopping once every cell flagged in `is_target` is settled.
//
// A cell's distance is the sum of its path's step lengths accumulated in walking order, and the
// search keeps the least such sum (the least over paths of a left-to-right sum of doubles; since
// adding a step can only raise a sum, that minimum is unique and any label-setting search finds
// it: the graph's distances do not depend on the order in which equal cells are settled). Steps
// cost 1 or sqrt(2), so the queue is two FIFO queues, one per step length, each in nondecreasing
// order because cells leave in nondecreasing distance (the two-queue form of Dial's 1969 bucket
// queue); no sorting. A cell enters each queue at most once (rounding is monotone, so a later,
// farther neighbour improves a cell only by a straight step after a diagonal one, and nothing
// improves it after that), so the queues are plain arrays of cell indices sized to the grid, the
// head keys are read from the cells, and a stale diagonal entry (its cell improved since by a
// straight step) is told by a per-cell flag written with every distance; read from its cell, a
// stale head shows the improved, smaller distance, so it may leave early and is skipped, never
// holding back a live entry. The distance array is +infinity between searches: each search
// resets the cells it touched, so a relaxation is one load and one comparison.
class CompactSearch {
 public:
  explicit CompactSearch(const map::MotionGrid& grid)
      : grid_(grid),
        dist_(grid.padded_size(), std::numeric_limits<double>::infinity()),
        via_straight_(grid.padded_size(), 0),
        straight_(grid.padded_size()),
        diagonal_(grid.padded_size()) {}

  // Runs the search from padded cell `source` and writes the distance of every padded cell in
  // `cells` to out[k] (+infinity when not reached).
  void run(std::uint32_t source, const std::vector<std::uint8_t>& is_target, int targets,
           std::span<const std::uint32_t> cells, double* out) {
    double* const dist = dist_.data();
    std::uint8_t* const via_straight = via_straight_.data();
    std::uint32_t* const straight = straight_.data();
    std::uint32_t* const diagonal = diagonal_.data();
    const std::uint8_t* moves = grid_.moves_data();
    std::int32_t off[8];
    for (int k = 0; k < 8; ++k)
      off[k] = grid_.offset(k);
    dist[source] = 0.0;
    std::size_t hs = 0;
    std::size_t ts = 0;
    std::size_t hd = 0;
    std::size_t td = 0;
    straight[ts++] = source;
    int remaining = targets;
    while (remaining > 0) {
      std::uint32_t u;
      if (hs < ts) {
        if (hd < td && dist[diagonal[hd]] < dist[straight[hs]]) {
          u = diagonal[hd++];
          if (via_straight[u] != 0)
            continue;
        } else {
          u = straight[hs++];
        }
      } else if (hd < td) {
        u = diagonal[hd++];
        if (via_straight[u] != 0)
          continue;
      } else {
        break;
      }
      if (is_target[u] != 0)
        --remaining;
      const double du = dist[u];
      const unsigned mv = moves[u];
      const double ds = du + 1.0;
      const double dd = du + kSqrt2;
      const auto relax_straight = [&](std::uint32_t v) {
        if (ds < dist[v]) {
          dist[v] = ds;
          via_straight[v] = 1;
          straight[ts++] = v;
        }
      };
      const auto relax_diagonal = [&](std::uint32_t v) {
        if (dd < dist[v]) {
          dist[v] = dd;
          via_straight[v] = 0;
          diagonal[td++] = v;
        }
      };
      if (mv == 0xFFu) {  // every move legal, as inside rooms: no tests
        for (int k = 0; k < 4; ++k)
          relax_straight(u + static_cast<std::uint32_t>(off[k]));
        for (int k = 4; k < 8; ++k)
          relax_diagonal(u + static_cast<std::uint32_t>(off[k]));
        continue;
      }
      for (unsigned bits = mv & 0x0Fu; bits != 0; bits &= bits - 1)
        relax_straight(u + static_cast<std::uint32_t>(off[std::countr_zero(bits)]));
      for (unsigned bits = mv >> 4; bits != 0; bits &= bits - 1)
        relax_diagonal(u + static_cast<std::uint32_t>(off[4 + std::countr_zero(bits)]));
    }
    for (std::size_t k = 0; k < cells.size(); ++k)
      out[k] = dist[cells[k]];
    // Every touched cell was queued at least once: reset them all for the next search.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    dist[source] = kInf;
    for (std::size_t i = 0; i < ts; ++i)
      dist[straight[i]] = kInf;
    for (std::size_t i = 0; i < td; ++i)
      dist[diagonal[i]] = kInf;
  }

 private:
  const map::MotionGrid& grid_;
  std::vector<double> dist_;
  std::vector<std::uint8_t> via_straight_;  // per touched cell: last set by a straight step
  std::vector<std::uint32_t> straight_;
  std::vector<std::uint32_t> diagonal_;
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
  const map::MotionGrid grid(map);
  CompactSearch search(grid);
  std::vector<std::uint32_t> centre_cell(ku);
  for (std::size_t i = 0; i < ku; ++i)
    centre_cell[i] = grid.padded(g.nodes[i].centre);
  std::vector<std::uint8_t> is_target(grid.padded_size(), 0);
  for (std::size_t i = 0; i < ku; ++i)
    is_target[centre_cell[i]] = 1;
  std::vector<double> row(ku);
  for (std::size_t i = 0; i < ku; ++i) {
    g.centre_distance[i * ku + i] = 0.0;
    is_target[centre_cell[i]] = 0;  // only later centres are targets
    if (i + 1 == ku) break;
    const std::span<const std::uint32_t> later(centre_cell.data() + i + 1, ku - i - 1);
    search.run(centre_cell[i], is_target, static_cast<int>(ku - i - 1), later, row.data());
    for (std::size_t j = i + 1; j < ku; ++j) {
      g.centre_distance[i * ku + j] = g.centre_distance[j * ku + i] = row[j - i - 1];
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
