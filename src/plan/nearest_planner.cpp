// SPDX-License-Identifier: MIT
#include "magex/plan/nearest_planner.hpp"

namespace magex::plan {

PlanResult NearestPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  PlanResult result;
  controller_.decide(world, idle_agents, result.assignments);
  if (result.assignments.empty())
    result.status = PlanStatus::kNoFrontier;
  return result;
}

bool NearestPlanner::on_agent_step(const sim::World& world, int agent) {
  return controller_.should_replan(world, agent);
}

}  // namespace magex::plan
