// SPDX-License-Identifier: MIT
#pragma once

#include <bit>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/motion_grid.hpp"
#include "magex/sim/lidar.hpp"

namespace magex::sim {

/// Everything a known map fixes for every episode on it, computed once and shared read-only by
/// every trial and thread of a sweep, every training episode on the map, and every copy of a
/// Simulation (rollouts):
/// - each free cell's visible set under FORMATS.md's Bresenham rule, as a bit per lidar ray
///   (sensing becomes a walk over set bits);
/// - the motion components (which cells an episode from a given start counts);
/// - the map's motion grid and a DistanceStore of distance fields (region centres and other
///   frequently asked sources, kept up to the store's byte budget).
///
/// Owns a copy of the map. Immutable after construction except for the store, which is
/// thread-safe; so the whole object is thread-safe to share.
class MapContext {
 public:
  /// Builds the context of `map` for a lidar of `sensor_range_cells`. O(free cells x rays).
  /// Precondition: sensor_range_cells >= 0.
  MapContext(const map::GridMap& map, int sensor_range_cells,
             std::size_t distance_budget_bytes = map::DistanceStore::kDefaultBudgetBytes);
  MapContext(const MapContext&) = delete;
  MapContext& operator=(const MapContext&) = delete;

  /// The context of a map with these cells and this range, from a process-wide cache of the few
  /// most recently used contexts (a map is recognised by its size and cells, so any copy of the
  /// same map shares one context); built on first use. Thread-safe.
  static std::shared_ptr<const MapContext> shared(const map::GridMap& map, int sensor_range_cells);

  const map::GridMap& map() const { return map_; }
  const Lidar& lidar() const { return lidar_; }
  int sensor_range_cells() const { return lidar_.range_cells(); }
  /// The motion component of a cell (components are numbered from 0 in row-major order of their
  /// first cell), -1 for obstacles. Two free cells are connected by legal moves exactly when
  /// they share a component.
  std::int32_t component(std::size_t index) const { return component_[index]; }
  /// Free cells in a component.
  std::size_t component_size(std::int32_t component) const {
    return component_size_[static_cast<std::size_t>(component)];
  }
  int num_components() const { return static_cast<int>(component_size_.size()); }
  const map::MotionGrid& motion() const { return distances_->motion(); }
  /// The map's shared distance fields.
  const std::shared_ptr<const map::DistanceStore>& distances() const { return distances_; }

  /// Calls visit(index) for every cell visible from free cell `index` that lies in its motion
  /// component (the cell itself included), in the lidar's ray order. The same set as
  /// Lidar::for_each_visible restricted to the cell's component.
  template <typename Visit>
  void for_each_visible(std::size_t index, Visit&& visit) const {
    const std::uint64_t* words = &visible_[index * words_per_cell_];
    const auto base = static_cast<std::ptrdiff_t>(index);
    for (std::size_t w = 0; w < words_per_cell_; ++w) {
      std::uint64_t bits = words[w];
      while (bits != 0) {
        const auto r = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
        bits &= bits - 1;
        visit(static_cast<std::size_t>(base + ray_delta_[r]));
      }
    }
  }
  /// Number of cells visible from free cell `index` within its component.
  std::size_t visible_count(std::size_t index) const;
  /// Bytes held (visibility, components, motion grid and stored fields).
  std::size_t memory_bytes() const;

 private:
  map::GridMap map_;
  Lidar lidar_;
  std::size_t words_per_cell_ = 0;
  std::vector<std::uint64_t> visible_;     // words_per_cell_ per map cell
  std::vector<std::ptrdiff_t> ray_delta_;  // per ray: index offset of its target
  std::vector<std::int32_t> component_;
  std::vector<std::size_t> component_size_;
  std::shared_ptr<const map::DistanceStore> distances_;
};

}  // namespace magex::sim
