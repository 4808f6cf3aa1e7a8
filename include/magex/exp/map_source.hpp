// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"

namespace magex::exp {

/// Where a working map comes from: a file (PNG, PGM, ROS YAML) or, without a path, the embedded
/// default, a generated office floor plan.
struct MapSource {
  std::optional<std::filesystem::path> path;  ///< empty: generate a floor plan
  map::MapReadConfig read;                    ///< thresholding of image files
  map::MapPrepareConfig prepare;              ///< crop, downsample, component
  std::uint64_t floorplan_seed = 1;           ///< seed of the generated map
  map::FloorplanConfig floorplan;             ///< size and shape of the generated map
  void validate() const;
};

/// A working map and the name it is reported under (file stem, or `generated-<seed>-WxH`).
struct LoadedMap {
  std::string name;
  map::GridMap map;
};

/// Reads or generates the map and prepares it (crop, downsample, then keep the free component of
/// `start` when given, else the largest). Throws InputError for unreadable files, PlanningError
/// for maps without free space or a start off the map or inside a wall, naming the map.
LoadedMap load_map(const MapSource& source, std::optional<Cell> start = std::nullopt);

}  // namespace magex::exp
