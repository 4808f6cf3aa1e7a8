// SPDX-License-Identifier: MIT
#include "magex/plan/hungarian_planner.hpp"

#include <algorithm>

#include "magex/map/distance_field.hpp"
#include "magex/plan/hungarian.hpp"

namespace magex::plan {

void HungarianPlanner::assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                                    const std::vector<int>& available, PlanResult& out) {
  if (config().hungarian_reassign_all) {
    reassign_all(world, out);
    return;
  }
  if (available.empty() || idle_agents.empty())
    return;
  std::vector<int> agents(idle_agents.begin(), idle_agents.end());
  std::sort(agents.begin(), agents.end());
  const int rows = static_cast<int>(agents.size());
  const int cols = static_cast<int>(available.size());
  std::vector<double> cost(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int j = 0; j < cols; ++j) {
    // Targetable nodes have reachable centres, and every agent is in the start's component. The
    // centres' fields stay in the map's store, and distances are exactly symmetric.
    const map::DistanceField& field =
        world.distances().field(tracker().centre(available[static_cast<std::size_t>(j)]));
    for (int i = 0; i < rows; ++i) {
      cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(j)] =
          field.distance(world.agent(agents[static_cast<std::size_t>(i)]).position);
    }
  }
  const AssignmentSolution solution = solve_assignment(cost, rows, cols);
  for (int i = 0; i < rows; ++i) {
    const int j = solution.row_to_col[static_cast<std::size_t>(i)];
    if (j >= 0)
      assign(agents[static_cast<std::size_t>(i)], available[static_cast<std::size_t>(j)], out);
  }
}

void HungarianPlanner::reassign_all(const sim::World& world, PlanResult& out) {
  const std::vector<int> nodes = tracker().unexplored_nodes();
  const int rows = world.num_agents();
  const int cols = static_cast<int>(nodes.size());
  if (cols == 0)
    return;
  std::vector<double> cost(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int j = 0; j < cols; ++j) {
    // Fields from the node centres are reused across events (the cache keeps them), whereas
    // fields from moving agents would be new at every event; distances are symmetric.
    const map::DistanceField& field =
        world.distances().field(tracker().centre(nodes[static_cast<std::size_t>(j)]));
    for (int i = 0; i < rows; ++i) {
      const sim::AgentState& a = world.agent(i);
      // A moving agent finishes its step first: cost from the cell it enters next.
      const Cell from = a.planning_cell();
      cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(j)] = field.distance(from);
    }
  }
  const AssignmentSolution solution = solve_assignment(cost, rows, cols);
  for (int i = 0; i < rows; ++i) {
    const int j = solution.row_to_col[static_cast<std::size_t>(i)];
    if (j < 0)
      continue;
    const int node = nodes[static_cast<std::size_t>(j)];
    if (target_node(world, i) == node)
      continue;  // already heading there
    assign(i, node, out);
  }
}

}  // namespace magex::plan
