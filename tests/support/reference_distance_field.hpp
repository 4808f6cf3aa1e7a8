// SPDX-License-Identifier: MIT
// The distance field as the library computed it before its per-map precomputation: a Dijkstra
// that settles cells in (distance, row-major index) order on a binary heap and keeps explicit
// parents. Written independently of the library's search, so that tests can check the library's
// distances bit for bit and its paths cell for cell against the rule they are defined by.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::testing {

struct ReferenceField {
  std::vector<double> distance;      // per cell; +infinity when unreachable
  std::vector<std::int64_t> parent;  // per cell; -1 at the source and when unreachable
  int width = 0;

  /// The path from the source to `target`, both included; empty when unreachable.
  std::vector<Cell> path_to(Cell target) const {
    std::vector<Cell> path;
    const std::int64_t t = static_cast<std::int64_t>(target.y) * width + target.x;
    if (!(distance[static_cast<std::size_t>(t)] < std::numeric_limits<double>::infinity()))
      return path;
    for (std::int64_t i = t; i >= 0; i = parent[static_cast<std::size_t>(i)])
      path.push_back({static_cast<int>(i % width), static_cast<int>(i / width)});
    std::reverse(path.begin(), path.end());
    return path;
  }
};

/// Dijkstra from `source` with the motion rule of FORMATS.md; a cell's distance is recomputed
/// from its straight and diagonal step counts as straight + diagonal * sqrt(2); ties in the queue
/// go to the smaller row-major index, and a parent is replaced only by a strictly shorter path.
inline ReferenceField reference_field(const map::GridMap& m, Cell source) {
  constexpr double kSqrt2 = 1.41421356237309504880;
  const int w = m.width();
  const std::size_t n = m.size();
  ReferenceField f;
  f.width = w;
  f.distance.assign(n, std::numeric_limits<double>::infinity());
  f.parent.assign(n, -1);
  std::vector<std::int32_t> straight(n, 0);
  std::vector<std::int32_t> diagonal(n, 0);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, std::int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  const std::int64_t s = static_cast<std::int64_t>(source.y) * w + source.x;
  f.distance[static_cast<std::size_t>(s)] = 0.0;
  queue.push({0.0, s});
  constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    const auto uu = static_cast<std::size_t>(u);
    if (done[uu] || d > f.distance[uu])
      continue;
    done[uu] = 1;
    const int x = static_cast<int>(u % w);
    const int y = static_cast<int>(u / w);
    for (int k = 0; k < 8; ++k) {
      const Cell v{x + kDx[k], y + kDy[k]};
      if (!m.is_free(v))
        continue;
      if (k >= 4 && (!m.is_free(Cell{x + kDx[k], y}) || !m.is_free(Cell{x, y + kDy[k]})))
        continue;
      const std::size_t vi = m.index(v);
      const std::int32_t a = straight[uu] + (k < 4 ? 1 : 0);
      const std::int32_t b = diagonal[uu] + (k < 4 ? 0 : 1);
      const double dv = static_cast<double>(a) + static_cast<double>(b) * kSqrt2;
      if (dv < f.distance[vi]) {
        f.distance[vi] = dv;
        straight[vi] = a;
        diagonal[vi] = b;
        f.parent[vi] = u;
        queue.push({dv, static_cast<std::int64_t>(vi)});
      }
    }
  }
  return f;
}

}  // namespace magex::testing
