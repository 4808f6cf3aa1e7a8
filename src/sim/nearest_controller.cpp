// SPDX-License-Identifier: MIT
#include "magex/sim/nearest_controller.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "magex/map/distance_field.hpp"

namespace magex::sim {
void NearestUndetectedController::reset() {}

void NearestUndetectedController::decide(const World& world, std::span<const int> idle_agents,
                                         std::vector<Assignment>& out) {
  const map::GridMap& map = world.map();
  const map::MotionGrid& grid = world.context().motion();
  if (claimed_.size() != map.size())
    claimed_.assign(map.size(), 0);
  if (padded_claimed_.size() != grid.padded_size())
    padded_claimed_.assign(grid.padded_size(), 0);
  claimed_list_.clear();
  const auto claim = [&](std::size_t k) {
    if (claimed_[k] == 0) {
      claimed_[k] = 1;
      padded_claimed_[grid.padded(k)] = 1;
      claimed_list_.push_back(static_cast<std::uint32_t>(k));
    }
  };
  for (const AgentState& a : world.agents()) {
    if (a.target)
      claim(map.index(*a.target));
  }
  // Candidates: undetected reachable cells no agent heads for. When none is left, every search
  // would come back empty, so none is made.
  std::size_t candidates = world.free_count() - world.detected_count();
  for (const std::uint32_t k : claimed_list_) {
    if (world.is_reachable(k) && !world.is_detected(static_cast<std::size_t>(k)))
      --candidates;
  }
  order_.assign(idle_agents.begin(), idle_agents.end());
  std::sort(order_.begin(), order_.end());
  map::DistanceCache& distances = world.distances();
  for (int i : order_) {
    const Cell from = world.agent(i).position;
    // (An agent off the start's component, which only a test puts there, searches its own.)
    const bool counted = world.is_reachable(map.index(from));
    if (candidates == 0 && counted)
      continue;  // nothing left for this agent: it stops
    // A search that stops at the first undetected, unclaimed cell settles cells in (distance,
    // row-major index) order, so it finds the nearest one with ties to the first in row-major
    // order, usually after a small part of the map.
    std::vector<Cell> path =
        map::nearest_unmarked_path(grid, from, world.padded_detected(), padded_claimed_);
    if (path.empty())
      continue;  // nothing left for this agent: it stops
    const Cell target = path.back();
    claim(map.index(target));
    if (world.is_reachable(map.index(target)))
      --candidates;
    out.push_back({i, target});
    distances.remember_path(std::move(path));  // the simulator walks this very path
  }
  for (const std::uint32_t k : claimed_list_) {
    claimed_[k] = 0;
    padded_claimed_[grid.padded(k)] = 0;
  }
}

bool NearestUndetectedController::should_replan(const World& world, int agent) {
  const AgentState& a = world.agent(agent);
  return a.target.has_value() && world.is_detected(world.map().index(*a.target));
}

}  // namespace magex::sim
