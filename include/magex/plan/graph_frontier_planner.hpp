// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "magex/plan/graph_planner.hpp"

namespace magex::plan {

/// The graph frontier baseline of Luo, Subagdja, Wang and Tan 2019, "Multi-agent collaborative
/// exploration through graph-based deep reinforcement learning", IEEE ICA, Section III-C: each
/// idle agent in turn (index order) takes the nearest (path distance) unexplored node that no
/// other agent has as its target; explored nodes may be passed through. An idle agent for which
/// no such node is left waits until it is asked again. Ties go to the lower node id. Clean-up
/// and replanning as in GraphPlanner.
class GraphFrontierPlanner final : public GraphPlanner {
 public:
  using GraphPlanner::GraphPlanner;
  std::string name() const override { return "graph-frontier"; }
  std::unique_ptr<Planner> clone() const override {
    return std::unique_ptr<Planner>(new GraphFrontierPlanner(*this));
  }

 protected:
  void assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                    const std::vector<int>& available, PlanResult& out) override;
};

}  // namespace magex::plan
