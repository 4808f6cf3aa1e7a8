// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/image.hpp"

namespace magex::map {

/// How an image becomes an occupancy grid.
struct MapReadConfig {
  /// Gray level at or above which a pixel is free (the shared dataset's rule: >= 250 is free).
  /// Used for PNG and PGM files; ROS YAML files use their own thresholds. Range 1..255.
  int free_threshold = 250;
  /// Throws ConfigError when out of range.
  void validate() const;
};

/// Reads a map: `.yaml`/`.yml` as a ROS map_server description (image, resolution, origin,
/// negate, occupied_thresh, free_thresh, mode trinary/scale/raw; unknown cells become obstacles),
/// anything else as a PNG or PGM image thresholded by `config.free_threshold`. Throws InputError
/// naming the file for every bad input.
GridMap read_map(const std::filesystem::path& path, const MapReadConfig& config = {});

/// Thresholds a gray image: gray >= free_threshold is free.
GridMap threshold_image(const GrayImage& image, int free_threshold);

/// The map as a gray image: 255 free, 0 obstacle (the map.pgm convention of FORMATS.md).
GrayImage to_gray_image(const GridMap& map);

/// Writes the map as PNG or PGM, chosen by the extension (.png, .pgm); 255 free, 0 obstacle.
void write_map(const std::filesystem::path& path, const GridMap& map);

}  // namespace magex::map
