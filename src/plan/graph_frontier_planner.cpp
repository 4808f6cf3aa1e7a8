// SPDX-License-Identifier: MIT
#include "magex/plan/graph_frontier_planner.hpp"

#include <algorithm>

#include "magex/map/distance_field.hpp"

namespace magex::plan {

void GraphFrontierPlanner::assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                                        const std::vector<int>& available, PlanResult& out) {
  std::vector<char> taken(static_cast<std::size_t>(tracker().num_nodes()), 0);
  std::vector<int> order(idle_agents.begin(), idle_agents.end());
  std::sort(order.begin(), order.end());
  for (int agent : order) {
    const Cell from = world.agent(agent).position;
    int best = -1;
    double best_d = map::kUnreachable;
    for (int k : available) {  // ascending ids; strict < keeps the lowest id on ties
      if (taken[static_cast<std::size_t>(k)])
        continue;
      const double d = node_distance(world, from, k);
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    if (best < 0)
      continue;  // every unexplored node is taken: this agent waits
    taken[static_cast<std::size_t>(best)] = 1;
    assign(agent, best, out);
  }
}

}  // namespace magex::plan
