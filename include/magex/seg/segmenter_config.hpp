// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "magex/seg/door_detector.hpp"

namespace magex::seg {

/// Every parameter of the segmenters, with units in the names. Shared by the "art" and
/// "distance" segmenters (each reads its own fields and the common ones). See
/// docs/segmentation.md for the reading of the paper's unitless sigma, lambda and gamma.
struct SegmenterConfig {
  // --- Algorithm 1 (MAG-DQN, Luo et al. 2019), the "art" segmenter ---
  /// sigma: share of the free cells sampled as dots, n = round(sigma x free cells) >= 1; (0, 1].
  double sampling_density = 0.05;
  /// lambda: lower-layer (Cri1) vigilance. A dot matches a centroid at Euclidean distance d when
  /// its match value 1 - d / vigilance_scale_cells is >= the vigilance, i.e. d <= (1 - 0.8) x 10
  /// = 2 cells by default; (0, 1).
  double lower_vigilance = 0.8;
  /// gamma: upper-layer (Cri2) vigilance, the same match value for lower centroids against upper
  /// centroids: d <= (1 - 0.15) x 10 = 8.5 cells by default; (0, 1). Sets the segment size.
  double upper_vigilance = 0.15;
  /// The distance at which the match value reaches 0, cells: the lidar range, so that an upper
  /// cluster (radius 8.5 cells plus its lower clusters' 2) fits the 10-cell sensor; > 0.
  double vigilance_scale_cells = 10.0;
  /// Lower layer also needs a clear line (no obstacle or door) from the dot to the centroid.
  /// false is the paper's purely Euclidean Cri1, which lets a lower cluster straddle a thin wall.
  bool lower_needs_line_of_sight = true;
  /// Seed of the dot sampling and presentation order.
  std::uint64_t seed = 0;

  // --- shared ---
  /// Door detection (used by "art" in Cri2 and by the assignment).
  DoorConfig door;
  /// Grow segments by path distance with door cells closed first, then fill the rest (door cells,
  /// seedless areas) from the grown segments; false: one pass over all free cells.
  bool assign_respects_doors = true;
  /// After assignment, split a segment while less than this share of it is visible from its
  /// centre with the lidar, [0, 1]; 0 turns re-splitting off (the paper has none).
  double resplit_min_visible_fraction = 0.0;
  /// Lidar range used by re-splitting, cells (the paper's r = 10); >= 1.
  int sensor_range_cells = 10;
  /// Centre of a segment: false = its ART/seed centroid snapped into the segment (the paper);
  /// true = the mean of its cells snapped into it.
  bool centre_at_segment_mean = false;

  // --- Bormann et al. 2016 distance-transform segmentation, the "distance" segmenter ---
  /// Least area of a room seed, cells (0.36 m^2 at 0.3 m cells, Bormann's 0.35 m^2); >= 1.
  int room_min_area_cells = 4;
  /// Largest area of a counted room seed, cells (about 163 m^2 at 0.3 m cells); >= min.
  int room_max_area_cells = 1800;
  /// Step between the distance thresholds tried, cells; > 0.
  double distance_step_cells = 0.25;

  /// Throws ConfigError naming the field, its value and the expectation.
  void validate() const;
};

}  // namespace magex::seg
