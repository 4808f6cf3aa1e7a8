// SPDX-License-Identifier: MIT
#include "magex/env/detection_credit.hpp"

#include <algorithm>

namespace magex::env {

void DetectionCredit::reset(std::size_t cells, int num_agents, Cell start) {
  credited_.assign(cells, 0);
  positions_.assign(static_cast<std::size_t>(num_agents), start);
  own_cells_.assign(static_cast<std::size_t>(num_agents), 0.0);
}

void DetectionCredit::observe(const sim::World& world) {
  const double now = world.time();
  const int r = world.lidar().range_cells();
  const map::GridMap& m = world.map();
  for (int j = 0; j < world.num_agents(); ++j) {
    const Cell p = world.agent(j).position;
    if (p == positions_[static_cast<std::size_t>(j)])
      continue;
    positions_[static_cast<std::size_t>(j)] = p;
    for (int y = std::max(0, p.y - r); y <= std::min(m.height() - 1, p.y + r); ++y) {
      for (int x = std::max(0, p.x - r); x <= std::min(m.width() - 1, p.x + r); ++x) {
        const std::size_t idx = m.index(Cell{x, y});
        if (credited_[idx] || world.first_detected()[idx] != now)
          continue;
        credited_[idx] = 1;
        own_cells_[static_cast<std::size_t>(j)] += 1.0;
      }
    }
  }
}

}  // namespace magex::env
