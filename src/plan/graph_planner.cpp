// SPDX-License-Identifier: MIT
#include "magex/plan/graph_planner.hpp"

#include <algorithm>

#include "magex/core/error.hpp"

namespace magex::plan {

GraphPlanner::GraphPlanner(const GraphPlanner& other)
    : Planner(other),
      config_(other.config_),
      problem_(other.problem_),
      tracker_(other.tracker_),
      in_cleanup_(other.in_cleanup_) {}

Capabilities GraphPlanner::capabilities() const {
  Capabilities c;
  c.needs_region_graph = true;
  return c;
}

void GraphPlanner::reset(const Problem& problem) {
  if (problem.map == nullptr)
    throw PlanningError("planner '" + name() + "' was given no map");
  if (problem.graph == nullptr) {
    throw PlanningError("planner '" + name() + "' needs a region graph, none was given");
  }
  try {
    tracker_.reset(*problem.map, *problem.graph, config_.explored_rule, config_.explored_fraction);
  } catch (const PlanningError& e) {
    throw PlanningError("planner '" + name() + "': " + e.what());
  }
  problem_ = problem;
  cleanup_.reset();
  in_cleanup_.assign(static_cast<std::size_t>(std::max(problem.num_agents, 0)), 0);
}

int GraphPlanner::target_node(const sim::World& world, int agent) const {
  const sim::AgentState& a = world.agent(agent);
  if (!a.target || in_cleanup_[static_cast<std::size_t>(agent)])
    return -1;
  return tracker_.node_at_centre(*a.target);
}

void GraphPlanner::assign(int agent, int node, PlanResult& out) {
  in_cleanup_[static_cast<std::size_t>(agent)] = 0;
  out.assignments.push_back({agent, tracker_.centre(node)});
}

PlanResult GraphPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  if (in_cleanup_.size() != static_cast<std::size_t>(world.num_agents())) {
    in_cleanup_.assign(static_cast<std::size_t>(world.num_agents()), 0);
  }
  tracker_.update(world);
  PlanResult result;
  if (tracker_.all_explored()) {
    cleanup_.decide(world, idle_agents, result.assignments);
    for (const sim::Assignment& a : result.assignments) {
      in_cleanup_[static_cast<std::size_t>(a.agent)] = 1;
    }
    if (result.assignments.empty())
      result.status = PlanStatus::kNoFrontier;
    return result;
  }
  std::vector<char> taken(static_cast<std::size_t>(tracker_.num_nodes()), 0);
  for (int j = 0; j < world.num_agents(); ++j) {
    const int node = target_node(world, j);
    if (node >= 0)
      taken[static_cast<std::size_t>(node)] = 1;
  }
  std::vector<int> available;
  for (int k : tracker_.unexplored_nodes()) {
    if (!taken[static_cast<std::size_t>(k)])
      available.push_back(k);
  }
  assign_nodes(world, idle_agents, available, result);
  return result;
}

bool GraphPlanner::on_agent_step(const sim::World& world, int agent) {
  tracker_.update(world);
  const sim::AgentState& a = world.agent(agent);
  if (!a.target)
    return false;
  if (in_cleanup_[static_cast<std::size_t>(agent)])
    return cleanup_.should_replan(world, agent);
  const int node = tracker_.node_at_centre(*a.target);
  return node >= 0 && tracker_.is_explored(node);
}

}  // namespace magex::plan
