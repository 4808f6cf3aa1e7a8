// SPDX-License-Identifier: MIT
#include "magex/viz/segment_colours.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

#include "magex/core/check.hpp"

namespace magex::viz {

std::vector<std::pair<int, int>> touching_segments(const seg::RegionGraph& graph) {
  MAGEX_CHECK_EQ(graph.labels.size(),
                 static_cast<std::size_t>(graph.width) * static_cast<std::size_t>(graph.height));
  std::vector<std::pair<int, int>> pairs;
  // Forward neighbours only (right, below-left, below, below-right): each touching pair of cells
  // is seen once.
  constexpr std::array<Cell, 4> kForward = {Cell{1, 0}, Cell{-1, 1}, Cell{0, 1}, Cell{1, 1}};
  for (int y = 0; y < graph.height; ++y) {
    for (int x = 0; x < graph.width; ++x) {
      const int a = graph.label({x, y});
      if (a < 0) continue;
      for (const Cell d : kForward) {
        const Cell n{x + d.x, y + d.y};
        if (n.x < 0 || n.x >= graph.width || n.y >= graph.height) continue;
        const int b = graph.label(n);
        if (b >= 0 && b != a) pairs.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

std::vector<int> assign_segment_colours(const seg::RegionGraph& graph) {
  const int n = graph.num_nodes();
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n));
  auto link = [&](int a, int b) {
    if (a == b || a < 0 || b < 0 || a >= n || b >= n) return;
    neighbours[static_cast<std::size_t>(a)].push_back(b);
    neighbours[static_cast<std::size_t>(b)].push_back(a);
  };
  for (const auto& [a, b] : touching_segments(graph)) link(a, b);
  for (const seg::RegionEdge& e : graph.edges) link(e.source, e.target);
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return neighbours[static_cast<std::size_t>(a)].size() >
           neighbours[static_cast<std::size_t>(b)].size();
  });

  std::vector<int> colour(static_cast<std::size_t>(n), -1);
  std::array<int, kNumSegmentColours> used{};
  for (const int node : order) {
    std::array<int, kNumSegmentColours> by_neighbours{};
    for (const int m : neighbours[static_cast<std::size_t>(node)]) {
      const int c = colour[static_cast<std::size_t>(m)];
      if (c >= 0) ++by_neighbours[static_cast<std::size_t>(c)];
    }
    // Fewest neighbours with the colour first (zero when one is free), then least used overall,
    // then the lowest index, so the result is deterministic.
    int best = 0;
    for (int c = 1; c < kNumSegmentColours; ++c) {
      const auto ci = static_cast<std::size_t>(c);
      const auto bi = static_cast<std::size_t>(best);
      if (by_neighbours[ci] < by_neighbours[bi] ||
          (by_neighbours[ci] == by_neighbours[bi] && used[ci] < used[bi])) {
        best = c;
      }
    }
    colour[static_cast<std::size_t>(node)] = best;
    ++used[static_cast<std::size_t>(best)];
  }
  return colour;
}

}  // namespace magex::viz
