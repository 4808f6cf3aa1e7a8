// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "magex/map/grid_map.hpp"

namespace magex::map {

/// Parameters of the office-like floor-plan generator. Sizes are in cells (about 0.3 m each).
struct FloorplanConfig {
  int width_cells = 120;          ///< 40..400
  int height_cells = 100;         ///< 40..400
  int corridor_width_cells = 4;   ///< 2..10
  int min_room_side_cells = 8;    ///< 4.., at most half the smaller side
  int max_room_side_cells = 28;   ///< >= min_room_side_cells
  int door_width_cells = 3;       ///< 2..6 (0.6 to 1.8 m)
  double clutter_density = 0.01;  ///< share of room cells covered by small obstacles, [0, 0.2]
  /// Throws ConfigError naming the field when out of range.
  void validate() const;
};

/// Generates an office-like floor plan: an outer wall, a corridor spine with branches, rooms of
/// varied size off the corridors (split recursively), doors of the configured width joining each
/// room to a corridor or a neighbouring room, and some clutter. Every free cell is connected to
/// every other under the motion rule. The same config and seed give the same map.
GridMap generate_floorplan(const FloorplanConfig& config, std::uint64_t seed);

/// A config with width and height drawn from [min_side, max_side] cells by the seed, the other
/// fields at their defaults; used to vary training maps.
FloorplanConfig random_floorplan_config(std::uint64_t seed, int min_side = 50, int max_side = 200);

}  // namespace magex::map
