// SPDX-License-Identifier: MIT
#include "magex/sim/sim_config.hpp"

namespace magex::sim {

// The rows leave the fields they do not name at their defaults; GCC before 13 warns of each.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const params::Table<SimConfig>& sim_params() {
  using params::Range;
  static const params::Table<SimConfig> table = [] {
    params::Table<SimConfig> t;
    t.number(
        {.option = "sensor-range",
         .field = "sensor_range_cells",
         .help = "lidar radius",
         .unit = "cells",
         .range = Range::at_least(0),
         .example = "7"},
        [](auto& c) -> auto& { return c.sensor_range_cells; });
    t.number(
        {.option = "coverage",
         .field = "coverage_target",
         .help = "the episode ends when this share of reachable free cells is detected",
         .range = Range::open_closed(0, 1),
         .example = "0.95"},
        [](auto& c) -> auto& { return c.coverage_target; });
    t.number(
        {.option = "max-steps",
         .field = "max_steps",
         .help = "the most cells all agents together may enter; 0 = 100 x reachable cells",
         .range = Range::at_least(0),
         .cli = false},
        [](auto& c) -> auto& { return c.max_steps; });
    t.number(
        {.option = "max-decisions",
         .field = "max_decisions",
         .help = "the most planner decisions; 0 = no cap",
         .range = Range::at_least(0),
         .cli = false},
        [](auto& c) -> auto& { return c.max_decisions; });
    return t;
  }();
  return table;
}
#pragma GCC diagnostic pop

void SimConfig::validate() const {
  sim_params().validate(*this);
}

}  // namespace magex::sim
