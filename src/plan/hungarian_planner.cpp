// SPDX-License-Identifier: MIT
#include "magex/plan/hungarian_planner.hpp"

#include <algorithm>

#include "magex/map/distance_field.hpp"
#include "magex/plan/hungarian.hpp"

namespace magex::plan {

void HungarianPlanner::assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                                    const std::vector<int>& available, PlanResult& out) {
  // Under frontier targets with the kExplored rule every agent keeps its region until it counts
  // explored, so only the agents without one are assigned.
  const bool keep_regions =
      frontier_targets() && config().graph_redecide == GraphRedecide::kExplored;
  if (config().hungarian_reassign_all && !keep_regions) {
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
    // Targetable nodes have reachable centres (or undetected cells), and every agent is in the
    // start's component.
    const int node = available[static_cast<std::size_t>(j)];
    for (int i = 0; i < rows; ++i) {
      cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(j)] =
          node_distance(world, world.agent(agents[static_cast<std::size_t>(i)]).position, node);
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
  const std::vector<int>& nodes = targetable_nodes();
  const int rows = world.num_agents();
  const int cols = static_cast<int>(nodes.size());
  if (cols == 0)
    return;
  std::vector<double> cost(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int j = 0; j < cols; ++j) {
    // Under centre targets, fields from the node centres are reused across events (the cache
    // keeps them); under frontier targets one field per agent serves every node.
    const int node = nodes[static_cast<std::size_t>(j)];
    for (int i = 0; i < rows; ++i) {
      // A moving agent finishes its step first: cost from the cell it enters next.
      const Cell from = world.agent(i).planning_cell();
      cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(j)] = node_distance(world, from, node);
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
