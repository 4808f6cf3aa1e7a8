// SPDX-License-Identifier: MIT
#include "magex/map/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "magex/core/check.hpp"

namespace magex::map {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

// Heap entry: the key is the distance, ties go to the smaller padded index so the order of
// expansion (and therefore every parent) is fixed.
struct HeapItem {
  double key;
  std::uint32_t index;
};
struct HeapAfter {
  bool operator()(const HeapItem& a, const HeapItem& b) const {
    return a.key > b.key || (a.key == b.key && a.index > b.index);
  }
};

// Fixed neighbour order: straight moves first (E, W, S, N), then diagonals. Each diagonal lists
// the two straight moves it passes beside.
struct Move {
  int dx;
  int dy;
  int side_a;  // index into the move table of the first side cell, -1 for straight moves
  int side_b;
};
constexpr Move kMoves[8] = {
    {1, 0, -1, -1}, {-1, 0, -1, -1}, {0, 1, -1, -1}, {0, -1, -1, -1},
    {1, 1, 0, 2},   {-1, 1, 1, 2},   {1, -1, 0, 3},  {-1, -1, 1, 3},
};

}  // namespace

// Dijkstra (1959) on the 8-connected grid. The map is copied into a grid padded with one ring of
// obstacles so the inner loop needs no bounds checks. Distances are kept exactly as a count of
// straight and diagonal steps, a + b sqrt(2); the double key is recomputed from the counts rather
// than accumulated, so equal path lengths give bit-identical distances whichever way they were
// reached (and distance(a, b) == distance(b, a)). Different lengths a + b sqrt(2) differ by more
// than 1 / (3 (|a| + |b|)), far above double rounding for any map that fits in memory, so the
// double order equals the exact order.
DistanceField::DistanceField(const GridMap& map, Cell source)
    : source_(source), width_(map.width()) {
  MAGEX_CHECK(map.is_free(source));
  const int w = map.width();
  const int h = map.height();
  const int pw = w + 2;
  const std::size_t padded_size = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2);
  std::vector<std::uint8_t> free(padded_size, 0);
  for (int y = 0; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    const std::size_t prow = static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(pw) + 1;
    for (int x = 0; x < w; ++x) {
      free[prow + static_cast<std::size_t>(x)] =
          map.is_free(row + static_cast<std::size_t>(x)) ? 1 : 0;
    }
  }
  std::ptrdiff_t offset[8];
  for (int k = 0; k < 8; ++k)
    offset[k] = kMoves[k].dy * pw + kMoves[k].dx;

  std::vector<double> dist(padded_size, kUnreachable);
  std::vector<std::int32_t> straight(padded_size, 0);
  std::vector<std::int32_t> diagonal(padded_size, 0);
  std::vector<std::int32_t> parent(padded_size, -1);
  std::vector<std::uint8_t> done(padded_size, 0);
  std::vector<HeapItem> heap;
  heap.reserve(map.size() / 4 + 16);

  const auto src = static_cast<std::uint32_t>((source.y + 1) * pw + source.x + 1);
  dist[src] = 0.0;
  heap.push_back({0.0, src});
  const HeapAfter after;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), after);
    const HeapItem top = heap.back();
    heap.pop_back();
    const std::uint32_t u = top.index;
    if (done[u])
      continue;
    done[u] = 1;
    bool open[4];
    for (int k = 0; k < 8; ++k) {
      const auto v = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(u) + offset[k]);
      const bool is_open = free[v] != 0;
      if (k < 4) {
        open[k] = is_open;
      } else if (!open[kMoves[k].side_a] || !open[kMoves[k].side_b]) {
        continue;
      }
      if (!is_open || done[v])
        continue;
      const std::int32_t a = straight[u] + (k < 4 ? 1 : 0);
      const std::int32_t b = diagonal[u] + (k < 4 ? 0 : 1);
      const double d = static_cast<double>(a) + static_cast<double>(b) * kSqrt2;
      if (d < dist[v]) {
        dist[v] = d;
        straight[v] = a;
        diagonal[v] = b;
        parent[v] = static_cast<std::int32_t>(u);
        heap.push_back({d, v});
        std::push_heap(heap.begin(), heap.end(), after);
      }
    }
  }

  distance_.assign(map.size(), kUnreachable);
  parent_.assign(map.size(), -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(pw) +
                            static_cast<std::size_t>(x + 1);
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      distance_[i] = dist[p];
      if (parent[p] >= 0) {
        const int py = parent[p] / pw - 1;
        const int px = parent[p] % pw - 1;
        parent_[i] = py * w + px;
      }
    }
  }
}

std::vector<Cell> DistanceField::path_from(Cell target) const {
  std::vector<Cell> path;
  if (target.x < 0 || target.y < 0 || target.x >= width_ || width_ == 0)
    return path;
  const std::size_t height = distance_.size() / static_cast<std::size_t>(width_);
  if (static_cast<std::size_t>(target.y) >= height || !reachable(target))
    return path;
  std::int32_t i = target.y * width_ + target.x;
  while (i >= 0) {
    path.push_back({i % width_, i / width_});
    i = parent_[static_cast<std::size_t>(i)];
  }
  return path;
}

std::vector<Cell> DistanceField::path_to(Cell target) const {
  std::vector<Cell> path = path_from(target);
  std::reverse(path.begin(), path.end());
  return path;
}

DistanceCache::DistanceCache(const GridMap& map, std::size_t capacity)
    : map_(&map), capacity_(capacity) {
  MAGEX_CHECK(capacity >= 1);
}

std::shared_ptr<const DistanceField> DistanceCache::shared_field(Cell source) {
  if (auto it = entries_.find(source); it != entries_.end()) {
    order_.splice(order_.begin(), order_, it->second.position);
    return it->second.field;
  }
  auto field = std::make_shared<const DistanceField>(*map_, source);
  ++computed_;
  while (entries_.size() >= capacity_) {
    entries_.erase(order_.back());
    order_.pop_back();
  }
  order_.push_front(source);
  entries_.emplace(source, Entry{field, order_.begin()});
  return field;
}

const DistanceField& DistanceCache::field(Cell source) {
  return *shared_field(source);
}

double DistanceCache::distance(Cell from, Cell to) {
  // Reuse whichever end already has a field; the exact step counts make both directions equal.
  if (auto it = entries_.find(to); it != entries_.end() && !entries_.contains(from)) {
    order_.splice(order_.begin(), order_, it->second.position);
    return it->second.field->distance(from);
  }
  return field(from).distance(to);
}

}  // namespace magex::map
