// SPDX-License-Identifier: MIT
#include "magex/sim/sim_config.hpp"

#include <cmath>
#include <string>

#include "magex/core/error.hpp"

namespace magex::sim {

void SimConfig::validate() const {
  if (sensor_range_cells < 0) {
    throw ConfigError("sensor_range_cells", std::to_string(sensor_range_cells), "must be >= 0");
  }
  if (!(coverage_target > 0.0 && coverage_target <= 1.0)) {
    throw ConfigError("coverage_target", format_number(coverage_target), "must be in (0, 1]");
  }
  if (max_steps < 0) {
    throw ConfigError("max_steps", std::to_string(max_steps), "must be >= 0 (0: no explicit cap)");
  }
  if (max_decisions < 0) {
    throw ConfigError("max_decisions", std::to_string(max_decisions), "must be >= 0 (0: no cap)");
  }
}

}  // namespace magex::sim
