// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::map {

/// Path distance used for cells that cannot be reached.
inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

/// Shortest 8-connected path lengths from one source cell to every cell (Dijkstra with exact
/// octile costs: 1 straight, sqrt(2) diagonal; a diagonal step needs both side cells free).
/// Value type; the path to any cell is recovered by following parents.
class DistanceField {
 public:
  /// Computes the field. Precondition: source is a free cell of `map`. O(n log n).
  DistanceField(const GridMap& map, Cell source);

  Cell source() const { return source_; }
  int width() const { return width_; }
  /// Distance to a cell; kUnreachable for obstacles and cells off the source's component.
  double distance(Cell c) const {
    return distance_[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
                     static_cast<std::size_t>(c.x)];
  }
  double distance(std::size_t index) const { return distance_[index]; }
  bool reachable(Cell c) const { return distance(c) < kUnreachable; }
  /// The shortest path from the source to `target`, both included, in walking order; empty when
  /// the target is unreachable. Deterministic: ties are broken by a fixed neighbour order.
  std::vector<Cell> path_to(Cell target) const;
  /// The same path walked the other way: from `target` to the source.
  std::vector<Cell> path_from(Cell target) const;
  const std::vector<double>& distances() const { return distance_; }

 private:
  Cell source_;
  int width_ = 0;
  std::vector<double> distance_;
  std::vector<std::int32_t> parent_;  // row-major index of the previous cell, -1 at the source
};

/// Searches outwards from `source` in exactly DistanceField's order (Dijkstra, ties by row-major
/// index) and stops at the first cell for which `accept(index)` is true, which is therefore the
/// nearest accepted cell (ties: the first in row-major order). Returns the path from source to it,
/// both included, equal to DistanceField(map, source).path_to(it); empty when no reachable cell is
/// accepted. Precondition: source is free. Cost grows with the area searched, not the map, so it
/// beats a whole field when the answer is near. Uses a per-thread scratch buffer, so `accept`
/// must not itself compute a DistanceField or call nearest_path.
std::vector<Cell> nearest_path(const GridMap& map, Cell source,
                               const std::function<bool(std::size_t)>& accept);

/// The shortest path from `from` to `to` (both included), equal to
/// DistanceField(map, from).path_to(to), found by a search that stops at `to`; empty when `to`
/// is unreachable. Precondition: from is free.
std::vector<Cell> shortest_path(const GridMap& map, Cell from, Cell to);

/// A bounded cache of distance fields keyed by source cell (least recently used evicted), so
/// planners can query path distances cheaply. Not thread-safe: one per World or trial.
class DistanceCache {
 public:
  /// The cache keeps at most `capacity` fields of `map` (which must outlive it).
  explicit DistanceCache(const GridMap& map, std::size_t capacity = 256);
  /// The field from `source`, computed on first use. The reference is valid until the next call.
  const DistanceField& field(Cell source);
  /// Shared ownership of a field, valid for as long as the caller holds it.
  std::shared_ptr<const DistanceField> shared_field(Cell source);
  /// The field from `source` if it is cached (and marks it recently used), else nullptr; never
  /// computes. The pointer is valid until the next call that may compute a field.
  const DistanceField* find(Cell source);
  /// Path distance between two free cells (symmetric); kUnreachable when not connected.
  double distance(Cell from, Cell to);
  const GridMap& map() const { return *map_; }
  std::size_t computed() const { return computed_; }

 private:
  const GridMap* map_;
  std::size_t capacity_;
  std::size_t computed_ = 0;
  std::list<Cell> order_;  // most recent first
  struct Entry {
    std::shared_ptr<const DistanceField> field;
    std::list<Cell>::iterator position;
  };
  std::unordered_map<Cell, Entry> entries_;
};

}  // namespace magex::map
