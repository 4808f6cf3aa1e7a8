// SPDX-License-Identifier: MIT
#pragma once

#include "magex/seg/segmenter.hpp"

namespace magex::seg {

/// The distance-transform room segmentation surveyed by Bormann, Jordan, Li, Hampp and Haegele
/// 2016 ("Room segmentation: survey, implementation, and analysis", ICRA): the free space is
/// thresholded on its distance to the nearest obstacle at increasing levels; the level giving the
/// most connected components (8-connected) with an area in [room_min_area_cells,
/// room_max_area_cells] is kept (the lowest such level on ties), and those components grow by
/// path distance (a wavefront) into the rest of the free space.
/// Deviations: components larger than room_max_area_cells at the chosen level are kept as seeds
/// too (so a big hall is not swallowed by its neighbours), and free components without a seed get
/// a segment each. Centres are each segment's mean snapped into it. Deterministic.
class DistanceSegmenter final : public Segmenter {
 public:
  /// Validates the config (ConfigError).
  explicit DistanceSegmenter(const SegmenterConfig& config);
  std::string name() const override { return "distance"; }
  SegmenterCapabilities capabilities() const override { return {false, false}; }
  Segmentation segment(const map::GridMap& map) const override;

 private:
  SegmenterConfig config_;
};

}  // namespace magex::seg
