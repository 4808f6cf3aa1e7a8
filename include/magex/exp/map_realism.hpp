// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "magex/exp/segmentation_settings.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::exp {

/// Measures of a working map that say how it looks to an exploring team, for comparing
/// generated floor plans with the shared dataset (docs/map.md, "Realism"). Value type.
struct MapRealism {
  int width_cells = 0;
  int height_cells = 0;
  std::size_t free_cells = 0;
  /// Free cells over all cells of the map (the outline and the wall thickness set it).
  double free_share = 0.0;
  /// Segments (region-graph nodes) of the configured segmenter.
  int segments = 0;
  /// Segments per 1000 free cells: how finely the map is cut into places to visit.
  double segments_per_1000_free = 0.0;
  /// Mean over segments of the share of the segment the lidar sees from the segment's centre
  /// (seg::segment_visibility): below 1 when rooms are irregular or furniture blocks the view.
  double centre_visible_share = 0.0;
  /// Mean over sampled free cells of the share of the free cells within lidar range that are
  /// visible from the cell: how open the space is, whatever the segmentation. The isovist of
  /// M. L. Benedikt, "To take hold of space: isovists and isovist fields", Environment and
  /// Planning B 6(1), 1979, cut to the lidar's range and counted in cells.
  double isovist_share = 0.0;
  /// Mean over free cells of the chessboard distance to the nearest obstacle, cells: wide for
  /// halls, small for corridors, small rooms and furnished rooms.
  double clearance_cells = 0.0;
};

/// How MapRealism is computed.
struct RealismConfig {
  SegmentationSettings segmentation;  ///< segmenter and its parameters (default: art)
  int sensor_range_cells = 10;        ///< lidar range, cells; >= 1
  int isovist_samples = 400;          ///< free cells sampled for isovist_share; >= 1
  std::uint64_t seed = 0;             ///< seed of the sample
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// Measures a map. Deterministic for a config. Throws PlanningError when the map has no free
/// cell. Cost: one segmentation plus O(samples x range^2) for the isovist.
MapRealism measure_realism(const map::GridMap& map, const RealismConfig& config);

/// Share of free cells of `empty` that are not free in `furnished`: the free space furniture
/// takes. Precondition: equal sizes; `empty` has a free cell.
double furniture_loss(const map::GridMap& empty, const map::GridMap& furnished);

/// The 25th, 50th and 75th percentiles of a sample (linear interpolation between order
/// statistics); all 0 for an empty sample.
struct Quartiles {
  double p25 = 0.0;
  double median = 0.0;
  double p75 = 0.0;
};
/// Quartiles of the values.
Quartiles quartiles(std::vector<double> values);

}  // namespace magex::exp
