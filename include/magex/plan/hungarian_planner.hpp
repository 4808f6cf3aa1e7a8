// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "magex/plan/graph_planner.hpp"

namespace magex::plan {

/// The Hungarian baseline of Luo et al. 2019 (IEEE ICA, Section III-C): whenever agents are idle,
/// an optimal assignment (Kuhn 1955, see solve_assignment) of the idle agents to the unexplored
/// nodes no busy agent targets, minimising the total path distance from the agents to the node
/// centres.
///
/// More idle agents than available nodes: the assignment picks the agents that minimise the
/// total (one per node) and the others wait; they are asked again at every later decision event
/// and join the clean-up once every node is explored. Sending the extra agents to nodes that
/// already have an agent on the way cannot make those nodes explored sooner than their assigned
/// agent does under the centre rule, and only adds distance to the paper's metric (mean distance
/// per agent); waiting keeps them where they are instead.
///
/// In continuous time agents rarely become idle together, and at time 0 they all stand on the
/// start (every row of the cost matrix equal), so this rule mostly coincides with graph-frontier.
/// With PlannerConfig::hungarian_reassign_all every decision event re-solves the assignment of
/// all agents to all unexplored nodes (path distance from each agent's cell, or the cell it is
/// stepping into); a busy agent whose node changes is retargeted, the others keep going.
/// Under GraphTarget::kFrontier with GraphRedecide::kExplored agents keep their regions until
/// they count explored, so an event assigns only the agents without one (the idle-only rule).
class HungarianPlanner final : public GraphPlanner {
 public:
  using GraphPlanner::GraphPlanner;
  std::string name() const override { return "hungarian"; }
  std::unique_ptr<Planner> clone() const override {
    return std::unique_ptr<Planner>(new HungarianPlanner(*this));
  }

 protected:
  void assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                    const std::vector<int>& available, PlanResult& out) override;

 private:
  void reassign_all(const sim::World& world, PlanResult& out);
};

}  // namespace magex::plan
