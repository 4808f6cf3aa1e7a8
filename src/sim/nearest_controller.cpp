// SPDX-License-Identifier: MIT
#include "magex/sim/nearest_controller.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "magex/map/distance_field.hpp"

namespace magex::sim {

void NearestUndetectedController::decide(const World& world, std::span<const int> idle_agents,
                                         std::vector<Assignment>& out) {
  const map::GridMap& map = world.map();
  std::vector<std::uint8_t> claimed(map.size(), 0);
  for (const AgentState& a : world.agents()) {
    if (a.target)
      claimed[map.index(*a.target)] = 1;
  }
  std::vector<int> order(idle_agents.begin(), idle_agents.end());
  std::sort(order.begin(), order.end());
  for (int i : order) {
    // A search that stops at the first undetected, unclaimed cell settles cells in (distance,
    // row-major index) order, so it finds the nearest one with ties to the first in row-major
    // order, usually after a small part of the map.
    const std::vector<Cell> path =
        map::nearest_path(map, world.agent(i).position,
                          [&](std::size_t k) { return !world.is_detected(k) && claimed[k] == 0; });
    if (path.empty())
      continue;  // nothing left for this agent: it stops
    const Cell target = path.back();
    claimed[map.index(target)] = 1;
    out.push_back({i, target});
  }
}

bool NearestUndetectedController::should_replan(const World& world, int agent) {
  const AgentState& a = world.agent(agent);
  return a.target.has_value() && world.is_detected(world.map().index(*a.target));
}

}  // namespace magex::sim
