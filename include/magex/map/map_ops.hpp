// SPDX-License-Identifier: MIT
#pragma once

#include <optional>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::map {

/// Downsamples by an integer factor with min-pooling: a cell is an obstacle if any of its source
/// pixels is (so thin walls survive). Partial blocks at the right and bottom edges are kept and
/// pooled over the pixels they have. Resolution is multiplied by the factor. Throws ConfigError
/// when factor < 1.
GridMap downsample_min_pool(const GridMap& map, int factor);

/// The bounding box of the free cells, grown by `margin_cells` (clipped to the map).
struct Box {
  int x0 = 0;
  int y0 = 0;
  int width = 0;
  int height = 0;
};
/// Bounding box of free cells grown by a margin; empty (width 0) when the map has no free cell.
Box content_box(const GridMap& map, int margin_cells = 1);
/// Crops to a box (clipped to the map).
GridMap crop(const GridMap& map, const Box& box);

/// Free cells 8-connected under the simulator's motion rule (a diagonal step needs both side
/// cells free) to `seed`; everything else becomes obstacle. Precondition: seed is free.
GridMap keep_component(const GridMap& map, Cell seed);
/// Keeps the largest motion-connected free component (ties: the one with the smallest first
/// row-major cell). Returns the map unchanged when it has no free cell.
GridMap keep_largest_component(const GridMap& map);

/// Number of motion-connected free components.
int count_components(const GridMap& map);

/// Everything that turns a read image into the working map, in this order: crop to content
/// (optional), downsample, keep the component of the start (or the largest).
struct MapPrepareConfig {
  int downsample = 1;        ///< integer factor >= 1
  bool crop = false;         ///< crop to the content box (free cells plus a 1-cell margin)
  int crop_margin_cells = 1; ///< margin kept around the free cells when cropping, >= 0
  /// Throws ConfigError for a factor below 1 or a negative margin.
  void validate() const;
};
/// Applies MapPrepareConfig; keeps the largest component. Throws PlanningError("... no free cell")
/// when nothing free is left. `source` names the map in messages.
GridMap prepare_map(const GridMap& raw, const MapPrepareConfig& config, const std::string& source);

}  // namespace magex::map
