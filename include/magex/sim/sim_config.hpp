// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "magex/core/params.hpp"

namespace magex::sim {

/// Simulation settings shared by every planner (FORMATS.md's contract).
struct SimConfig {
  int sensor_range_cells = 10;  ///< lidar radius r in cells, >= 0
  double coverage_target = 1.0; ///< the episode ends when detected / reachable >= this, (0, 1]
  /// Step cap: the most cells all agents together may enter; 0 means 100 x reachable free cells.
  std::int64_t max_steps = 0;
  /// Decision cap: the most planner decisions (target choices); 0 means no cap.
  std::int64_t max_decisions = 0;
  bool record_trace = true;     ///< keep every entered cell (needed for trace.csv and pictures)
  /// Throws ConfigError naming the field when out of range (sim_params()).
  void validate() const;
};

/// The simulator's option table: --sensor-range, --coverage, and the caps that only the library
/// sets (docs/cli.md).
const params::Table<SimConfig>& sim_params();

}  // namespace magex::sim
