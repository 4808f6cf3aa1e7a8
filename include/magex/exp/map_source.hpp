// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "magex/core/params.hpp"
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
  /// Throws ConfigError naming the field: map_params() rows out of range, then the read,
  /// prepare and (without a path) floor plan settings.
  void validate() const;
};

/// A seed as typed, any 64-bit unsigned value (which an integer table row's int64 cannot hold):
/// throws ConfigError(field, text, "expected a seed, a whole number in [0, 2^64)") otherwise.
std::uint64_t parse_seed(const std::string& field, const std::string& text);

/// The option table of a map source (magex/core/params.hpp, docs/cli.md): --map (the file, not
/// an identity row: its users record it), --downsample, --crop, --free-threshold, --map-seed and
/// --map-size (WIDTHxHEIGHT, recorded as "floorplan_size"). Commands that take several files
/// declare --map themselves, as a list of paths.
const params::Table<MapSource>& map_params();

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
