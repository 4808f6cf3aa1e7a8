// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::seg {

/// Parameters of door detection. Lengths are in cells (about 0.3 m each on the paper's maps).
struct DoorConfig {
  bool enabled = true;  ///< false: no doors are marked
  /// Widest doorway, free cells across (4 cells = 1.2 m at 0.3 m per cell), >= 1.
  int max_door_width_cells = 4;
  /// How much wider than the doorway the space must become on both sides of it (clearance
  /// rise), > 0 cells; filters the small pinches of a noisy corridor wall.
  double min_widening_cells = 1.0;
  /// How far along the passage, on each side, the widening is looked for, >= 1 cells.
  int widening_search_cells = 6;
  /// Skeleton steps around a critical point within which its clearance must be minimal, >= 1.
  int neighbourhood_cells = 4;
  /// Least angle at a skeleton cell between the directions to its two nearest obstacles, degrees
  /// in (0, 180]. 120 keeps passages between roughly opposite walls and drops the skeleton
  /// branches into room corners (90 degrees).
  double min_site_angle_deg = 120.0;
  /// Throws ConfigError naming the field when out of range.
  void validate() const;
};

/// One detected doorway: the critical point and the critical line through it.
struct Door {
  Cell critical;       ///< the skeleton cell of locally least clearance
  Cell side_a;         ///< nearest obstacle cell on one side
  Cell side_b;         ///< nearest obstacle cell on the other side
  double width_cells;  ///< free width across the doorway, |side_a - side_b| - 1
};

/// Door cells on a map: the free cells of every critical line.
struct DoorMap {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> mask;  ///< per row-major cell: 1 for a door cell, else 0
  std::vector<Door> doors;

  bool is_door(Cell c) const {
    return mask[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(c.x)] != 0;
  }
  std::size_t count() const;
};

/// Detects doorways as critical points of the generalised Voronoi diagram (Thrun 1998,
/// "Learning metric-topological maps for indoor mobile robot navigation", Artificial
/// Intelligence 99(1); the Voronoi segmentation surveyed by Bormann, Jordan, Li, Hampp and
/// Haegele 2016, "Room segmentation: survey, implementation, and analysis", ICRA).
///
/// 1. Exact Euclidean distance transform with nearest obstacle cells (off-map counts as wall).
/// 2. Skeleton: free cells c with an 8-neighbour whose nearest obstacle is a different cell,
///    at most one cell farther from c than c's own nearest obstacle (c lies on the bisector),
///    seen from c at an angle >= min_site_angle_deg from c's own.
/// 3. Critical points: skeleton cells whose clearance is minimal among the skeleton cells within
///    neighbourhood_cells steps along the skeleton (Thrun's local minimum), whose two obstacle
///    cells are at most max_door_width_cells + 1 apart, and where the clearance rises by
///    min_widening_cells on both sides along the passage (the pinch separates wider spaces).
/// 4. The door is the 4-connected line joining the two obstacle cells (Thrun's critical line);
///    its free cells are marked.
/// Deviations: the grid skeleton replaces the exact Voronoi diagram, and the widening test
/// replaces Bormann's later room merging as the filter against corridor noise. O(cells).
DoorMap detect_doors(const map::GridMap& map, const DoorConfig& config = {});

}  // namespace magex::seg
