// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/sim/world.hpp"

namespace magex::env {

/// Credits each newly detected cell to the agent that detected it (the "agent" reward's own
/// cells). Detection happens when an agent enters a cell, so the cells first detected at the
/// current time, within the sensor range of an agent that moved since the last observe(), are
/// that agent's (the lowest index on a tie). Cells detected from the start, before anyone moved,
/// are nobody's. A value type; one per episode.
class DetectionCredit {
 public:
  /// Starts an episode of `num_agents` agents at `start` on a map of `cells` cells.
  void reset(std::size_t cells, int num_agents, Cell start);
  /// Takes in what the agents detected since the last call. Call after every agent step and at
  /// every decision event.
  void observe(const sim::World& world);
  /// Per agent, the cells credited to it so far.
  std::span<const double> own_cells() const { return own_cells_; }

 private:
  std::vector<std::uint8_t> credited_;  ///< per cell: credited to an agent
  std::vector<Cell> positions_;         ///< per agent: position at the last observe()
  std::vector<double> own_cells_;
};

}  // namespace magex::env
