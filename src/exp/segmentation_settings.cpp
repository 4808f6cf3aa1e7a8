// SPDX-License-Identifier: MIT
#include "magex/exp/segmentation_settings.hpp"

#include "magex/seg/segmenter.hpp"

namespace magex::exp {

void SegmentationSettings::validate() const {
  (void)seg::make_segmenter(segmenter, segmenter_config);  // validates, and checks the name
  graph.validate();
}

nlohmann::json SegmentationSettings::to_json() const {
  const auto& c = segmenter_config;
  return {
      {"segmenter", segmenter},
      {"sampling_density", c.sampling_density},
      {"lower_vigilance", c.lower_vigilance},
      {"upper_vigilance", c.upper_vigilance},
      {"vigilance_scale_cells", c.vigilance_scale_cells},
      {"lower_needs_line_of_sight", c.lower_needs_line_of_sight},
      {"seed", c.seed},
      {"assign_respects_doors", c.assign_respects_doors},
      {"resplit_min_visible_fraction", c.resplit_min_visible_fraction},
      {"sensor_range_cells", c.sensor_range_cells},
      {"centre_at_segment_mean", c.centre_at_segment_mean},
      {"room_min_area_cells", c.room_min_area_cells},
      {"room_max_area_cells", c.room_max_area_cells},
      {"distance_step_cells", c.distance_step_cells},
      {"graph_distance_threshold", graph.distance_threshold},
      {"graph_min_rejoin_weight", graph.min_rejoin_weight},
  };
}

}  // namespace magex::exp
