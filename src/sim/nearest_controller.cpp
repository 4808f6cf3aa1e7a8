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
    const map::DistanceField& field = world.distances().field(world.agent(i).position);
    const std::vector<double>& dist = field.distances();
    std::size_t best = map.size();
    double best_d = map::kUnreachable;
    // Strictly smaller wins, so ties go to the first cell in row-major order.
    for (std::size_t k = 0; k < dist.size(); ++k) {
      if (dist[k] < best_d && !world.is_detected(k) && claimed[k] == 0) {
        best_d = dist[k];
        best = k;
      }
    }
    if (best == map.size())
      continue;  // nothing left for this agent: it stops
    claimed[best] = 1;
    out.push_back({i, map.cell(best)});
  }
}

bool NearestUndetectedController::should_replan(const World& world, int agent) {
  const AgentState& a = world.agent(agent);
  return a.target.has_value() && world.is_detected(world.map().index(*a.target));
}

}  // namespace magex::sim
