// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "magex/map/grid_map.hpp"

namespace magex::map {

/// The layout family of a generated building (docs/map.md, "Generated floor plans").
enum class BuildingStyle : int {
  /// Corridors spaced for two rooms deep on each side, rooms lined along them; halls (with
  /// `hall_share`) are open-plan offices: wide openings, short cubicle partitions, desk rows.
  kOffice = 0,
  /// Fewer corridors, blocks up to three rooms deep; halls are lab halls: pillars, long
  /// partitions from the walls, shelves in rows and benches along the walls.
  kLab = 1,
  /// Office corridors; each block draws the office or the lab kind of hall and furniture.
  kMixed = 2,
};

/// The style's name in messages and tables: "office", "lab", "mixed".
const char* building_style_name(BuildingStyle style);

/// Parameters of the floor-plan generator. Sizes are in cells (about 0.3 m each). The defaults
/// of every field after `clutter_density` switch its feature off, so a config that sets only
/// the first seven fields gives the same map for a seed as before those fields existed.
struct FloorplanConfig {
  int width_cells = 120;          ///< 40..400
  int height_cells = 100;         ///< 40..400
  int corridor_width_cells = 4;   ///< 2..10
  int min_room_side_cells = 8;    ///< 4.., at most half the smaller side
  int max_room_side_cells = 28;   ///< >= min_room_side_cells
  int door_width_cells = 3;       ///< 2..6 (0.6 to 1.8 m)
  double clutter_density = 0.01;  ///< share of room cells covered by small obstacles, [0, 0.2]
  BuildingStyle style = BuildingStyle::kOffice;  ///< layout family
  /// Share of the blocks between corridors that become one open hall (open-plan office or lab
  /// hall, by style) instead of a set of rooms, [0, 1].
  double hall_share = 0.0;
  /// Pillars in halls on a grid of this spacing, cells; 0 for none, else 6..40. Pillars are
  /// 1 x 1 cells, 2 x 2 from a spacing of 10.
  int pillar_spacing_cells = 0;
  /// Share of the rooms made non-rectangular: merged with a neighbour through their shared wall
  /// (L, T and Z shapes) or with a corner cut off (a shaft or store), [0, 1].
  double irregular_room_share = 0.0;
  /// Share of the plan's area left outside the building: whole blocks between corridors are
  /// cut, in a random order, while the cut area stays within this share, so the outline gets
  /// notches and courtyards (L-, U- and ring-shaped buildings) and corridors that lead nowhere
  /// are walled off; [0, 0.6].
  double outline_cut_share = 0.0;
  /// Walls, partitions and pillars 1 cell thick, or 2 (as the dataset's plans are at 0.3 m
  /// cells): every wall grows by one cell to the right and down, doors keep their width,
  /// corridors and rooms lose a cell across. 1 or 2; 2 needs corridor_width_cells >= 3.
  int wall_thickness_cells = 1;
  /// Furnishes the plan after it is built, the way the dataset's `*_furnitures.png` furnish its
  /// scans: cabinets and desks against walls, tables with chairs (legs as single cells, with
  /// gaps) in rooms, desk rows in open-plan offices, shelves in rows in lab halls. It only turns
  /// free cells of rooms and halls into obstacles (never corridors or the cells near a door) and
  /// draws from its own random stream, so the furnished map is the unfurnished one of the same
  /// config and seed with furniture added.
  bool furnished = false;
  /// Target share of the free cells of rooms and halls that furniture covers, [0.01, 0.3]; used
  /// only when `furnished`.
  double furniture_share = 0.1;
  /// Throws ConfigError naming the field when out of range.
  void validate() const;
};

/// Generates a floor plan: an outer wall, a corridor spine with branches, blocks between the
/// corridors filled with rooms of varied size (split recursively) or left as open halls, doors of
/// the configured width joining each room to a corridor or a neighbouring room, then the optional
/// irregular rooms, outline cuts, pillars, partitions, clutter and furniture. Every free cell is
/// connected to every other under the motion rule. The same config and seed give the same map.
GridMap generate_floorplan(const FloorplanConfig& config, std::uint64_t seed);

/// A config with width and height drawn from [min_side, max_side] cells by the seed, the other
/// fields at their defaults; used to vary training maps. Kept as it is for the maps that
/// committed results were trained on; random_training_floorplan draws the full variety.
FloorplanConfig random_floorplan_config(std::uint64_t seed, int min_side = 50, int max_side = 200);

/// A config for training drawn from the seed over every field, so that generated buildings vary
/// the way the shared dataset's do at --downsample 6 (docs/map.md gives the distribution and
/// the realism table). Sides are in [min_side, max_side] (40..400), mostly 80..200 cells, aspect
/// ratio at most 3.5; styles office 45 %, lab 30 %, mixed 25 %; half of the configs furnished.
/// Generate the map with the same seed: `generate_floorplan(random_training_floorplan(s), s)`;
/// set `furnished` to false or true for the two variants of one building. Throws ConfigError
/// for sides out of range or min_side > max_side.
FloorplanConfig random_training_floorplan(std::uint64_t seed, int min_side = 60,
                                          int max_side = 360);

}  // namespace magex::map
