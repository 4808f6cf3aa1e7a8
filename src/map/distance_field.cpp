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

// Queue entry: the key is the distance, ties go to the smaller row-major index so the order in
// which cells are settled (and therefore every parent) is fixed.
struct HeapItem {
  double key;
  std::uint32_t index;
};
inline bool before(const HeapItem& a, const HeapItem& b) {
  return a.key < b.key || (a.key == b.key && a.index < b.index);
}

// Per-cell search state; valid only when `stamp` equals the scratch's generation, so a search
// costs what it visits and the arrays are never cleared between searches.
// 16 bytes: the distance is recomputed from the step counts instead of stored.
struct Node {
  std::int32_t straight;  // exact length = straight + diagonal * sqrt(2)
  std::int32_t diagonal;
  std::int32_t parent;
  std::uint32_t stamp;
  double dist() const {
    return static_cast<double>(straight) + static_cast<double>(diagonal) * kSqrt2;
  }
};

struct SearchScratch {
  std::vector<Node> nodes;
  // Bucket k holds cells with a tentative distance in [k, k + 1), for three consecutive k.
  std::vector<HeapItem> buckets[3];
  std::uint32_t generation = 0;

  void prepare(std::size_t n) {
    if (nodes.size() < n) {
      nodes.assign(n, Node{0, 0, -1, 0});
      generation = 0;
    }
    if (++generation == 0) {  // wrapped: clear the stamps once every 2^32 searches
      for (Node& node : nodes)
        node.stamp = 0;
      generation = 1;
    }
    for (auto& bucket : buckets)
      bucket.clear();
  }
};

SearchScratch& scratch() {
  thread_local SearchScratch s;
  return s;
}

// Dijkstra (1959) on the 8-connected grid from `source`, settling cells in (distance, row-major
// index) order, until a settled cell satisfies accept (returned) or everything reachable is
// settled (returns -1). Results stay in scratch().nodes for cells stamped with its generation.
//
// The priority queue is a ring of unit-width buckets (Dial 1969): every step costs at least 1, so
// a cell settled from bucket [k, k + 1) only reaches buckets k + 1 and k + 2, and all of bucket k
// is final once the earlier buckets are done. Sorting each bucket by (distance, index) keeps the
// exact settle order of a binary-heap Dijkstra, so parents are the same, at a fraction of the cost.
//
// Distances are kept exactly as a count of straight and diagonal steps, a + b sqrt(2); the double
// key is recomputed from the counts rather than accumulated, so equal path lengths give
// bit-identical distances whichever way they were reached (and distance(a, b) == distance(b, a)).
// Different lengths differ by at least 1 / (3 (|a| + |b|)) (a Pell-equation bound), far above
// double rounding for any map that fits in memory, so the double order is the exact order.
template <typename Accept>
std::int64_t search(const GridMap& map, Cell source, Accept&& accept) {
  SearchScratch& s = scratch();
  s.prepare(map.size());
  const int w = map.width();
  const int h = map.height();
  const std::uint32_t gen = s.generation;
  Node* nodes = s.nodes.data();
  const auto src = static_cast<std::uint32_t>(map.index(source));
  nodes[src] = Node{0, 0, -1, gen};
  s.buckets[0].push_back({0.0, src});
  std::size_t pending = 1;  // entries in all buckets
  for (std::int64_t level = 0; pending > 0; ++level) {
    std::vector<HeapItem>& bucket = s.buckets[level % 3];
    if (bucket.empty())
      continue;
    pending -= bucket.size();
    std::sort(bucket.begin(), bucket.end(), before);
    for (const HeapItem& top : bucket) {
      const std::uint32_t u = top.index;
      const Node nu = nodes[u];
      // A stale entry: the cell was improved after it was queued.
      if (top.key > nu.dist())
        continue;
      if (accept(static_cast<std::size_t>(u)))
        return u;
      const int x = static_cast<int>(u % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(u / static_cast<std::uint32_t>(w));
      bool open[4];
      for (int k = 0; k < 8; ++k) {
        const int nx = x + kMoves[k].dx;
        const int ny = y + kMoves[k].dy;
        const auto v = static_cast<std::uint32_t>(ny * w + nx);
        if (k < 4) {
          open[k] = nx >= 0 && ny >= 0 && nx < w && ny < h && map.is_free(v);
          if (!open[k])
            continue;
        } else if (!open[kMoves[k].side_a] || !open[kMoves[k].side_b] || !map.is_free(v)) {
          continue;  // both side cells on the map put the diagonal cell on the map too
        }
        const std::int32_t a = nu.straight + (k < 4 ? 1 : 0);
        const std::int32_t b = nu.diagonal + (k < 4 ? 0 : 1);
        const double d = static_cast<double>(a) + static_cast<double>(b) * kSqrt2;
        Node& nv = nodes[v];
        if (nv.stamp != gen || d < nv.dist()) {
          nv = Node{a, b, static_cast<std::int32_t>(u), gen};
          // d >= level + 1 always; the max only guards the bucket being read against rounding.
          const std::int64_t target = std::max(static_cast<std::int64_t>(d), level + 1);
          s.buckets[target % 3].push_back({d, v});
          ++pending;
        }
      }
    }
    bucket.clear();
  }
  return -1;
}

}  // namespace

DistanceField::DistanceField(const GridMap& map, Cell source)
    : source_(source), width_(map.width()) {
  MAGEX_CHECK(map.is_free(source));
  search(map, source, [](std::size_t) { return false; });
  const SearchScratch& s = scratch();
  const std::uint32_t gen = s.generation;
  distance_.resize(map.size());
  parent_.resize(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Node& node = s.nodes[i];
    const bool reached = node.stamp == gen;
    distance_[i] = reached ? node.dist() : kUnreachable;
    parent_[i] = reached ? node.parent : -1;
  }
}

std::vector<Cell> nearest_path(const GridMap& map, Cell source,
                               const std::function<bool(std::size_t)>& accept) {
  MAGEX_CHECK(map.is_free(source));
  const std::int64_t found = search(map, source, accept);
  std::vector<Cell> path;
  if (found < 0)
    return path;
  const SearchScratch& s = scratch();
  for (std::int64_t i = found; i >= 0; i = s.nodes[static_cast<std::size_t>(i)].parent) {
    path.push_back(map.cell(static_cast<std::size_t>(i)));
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Cell> shortest_path(const GridMap& map, Cell from, Cell to) {
  if (!map.is_free(to))
    return {};
  const std::size_t goal = map.index(to);
  return nearest_path(map, from, [goal](std::size_t i) { return i == goal; });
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

const DistanceField* DistanceCache::find(Cell source) {
  auto it = entries_.find(source);
  if (it == entries_.end())
    return nullptr;
  order_.splice(order_.begin(), order_, it->second.position);
  return it->second.field.get();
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
