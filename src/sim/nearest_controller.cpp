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
  claimed_.assign(map.size(), 0);
  for (const AgentState& a : world.agents()) {
    if (a.target)
      claimed_[map.index(*a.target)] = 1;
  }
  order_.assign(idle_agents.begin(), idle_agents.end());
  std::sort(order_.begin(), order_.end());
  map::DistanceCache& distances = world.distances();
  for (int i : order_) {
    // A search that stops at the first undetected, unclaimed cell settles cells in (distance,
    // row-major index) order, so it finds the nearest one with ties to the first in row-major
    // order, usually after a small part of the map.
    std::vector<Cell> path =
        map::nearest_path(distances.motion(), world.agent(i).position,
                          [&](std::size_t k) { return !world.is_detected(k) && claimed_[k] == 0; });
    if (path.empty())
      continue;  // nothing left for this agent: it stops
    const Cell target = path.back();
    claimed_[map.index(target)] = 1;
    out.push_back({i, target});
    distances.remember_path(std::move(path));  // the simulator walks this very path
  }
}

bool NearestUndetectedController::should_replan(const World& world, int agent) {
  const AgentState& a = world.agent(agent);
  return a.target.has_value() && world.is_detected(world.map().index(*a.target));
}

}  // namespace magex::sim
