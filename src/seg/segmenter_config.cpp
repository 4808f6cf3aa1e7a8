// SPDX-License-Identifier: MIT
#include "magex/seg/segmenter_config.hpp"

#include <cmath>
#include <string>

#include "magex/core/error.hpp"

namespace magex::seg {

void SegmenterConfig::validate() const {
  if (!(sampling_density > 0.0 && sampling_density <= 1.0)) {
    throw ConfigError("sampling_density", format_number(sampling_density), "must be in (0, 1]");
  }
  if (!(lower_vigilance > 0.0 && lower_vigilance < 1.0)) {
    throw ConfigError("lower_vigilance", format_number(lower_vigilance), "must be in (0, 1)");
  }
  if (!(upper_vigilance > 0.0 && upper_vigilance < 1.0)) {
    throw ConfigError("upper_vigilance", format_number(upper_vigilance), "must be in (0, 1)");
  }
  if (!(vigilance_scale_cells > 0.0) || !std::isfinite(vigilance_scale_cells)) {
    throw ConfigError("vigilance_scale_cells", format_number(vigilance_scale_cells), "must be > 0");
  }
  door.validate();
  if (!(resplit_min_visible_fraction >= 0.0 && resplit_min_visible_fraction <= 1.0)) {
    throw ConfigError("resplit_min_visible_fraction", format_number(resplit_min_visible_fraction),
                      "must be in [0, 1]");
  }
  if (sensor_range_cells < 1) {
    throw ConfigError("sensor_range_cells", std::to_string(sensor_range_cells), "must be >= 1");
  }
  if (room_min_area_cells < 1) {
    throw ConfigError("room_min_area_cells", std::to_string(room_min_area_cells), "must be >= 1");
  }
  if (room_max_area_cells < room_min_area_cells) {
    throw ConfigError("room_max_area_cells", std::to_string(room_max_area_cells),
                      "must be >= room_min_area_cells (" + std::to_string(room_min_area_cells) +
                          ")");
  }
  if (!(distance_step_cells > 0.0) || !std::isfinite(distance_step_cells)) {
    throw ConfigError("distance_step_cells", format_number(distance_step_cells), "must be > 0");
  }
}

}  // namespace magex::seg
