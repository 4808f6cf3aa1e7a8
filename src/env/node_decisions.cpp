// SPDX-License-Identifier: MIT
#include "magex/env/node_decisions.hpp"

#include <algorithm>

#include "magex/sim/nearest_controller.hpp"

namespace magex::env {

void NodeDecisions::reset(const map::GridMap& map, const seg::RegionGraph& graph, int num_agents) {
  tracker_.reset(map, graph, planner_.explored_rule, planner_.explored_fraction);
  in_cleanup_.assign(static_cast<std::size_t>(std::max(num_agents, 0)), 0);
  marked_.assign(static_cast<std::size_t>(std::max(num_agents, 0)), -1);
}

int NodeDecisions::target_node(const sim::World& world, int agent) const {
  const sim::AgentState& a = world.agent(agent);
  if (!a.target || in_cleanup_[static_cast<std::size_t>(agent)])
    return -1;
  return tracker_.node_at_centre(*a.target);
}

bool NodeDecisions::on_agent_step(const sim::World& world, int agent) {
  tracker_.update(world);
  const sim::AgentState& a = world.agent(agent);
  if (!a.target)
    return false;
  if (in_cleanup_[static_cast<std::size_t>(agent)]) {
    sim::NearestUndetectedController cleanup;  // stateless
    return cleanup.should_replan(world, agent);
  }
  const int node = tracker_.node_at_centre(*a.target);
  return node >= 0 && tracker_.is_explored(node);
}

bool NodeDecisions::begin_event(const sim::World& world, std::span<const int> idle,
                                std::vector<sim::Assignment>& out, plan::PlanStatus& status) {
  const auto agents = static_cast<std::size_t>(world.num_agents());
  if (in_cleanup_.size() != agents)
    in_cleanup_.assign(agents, 0);
  tracker_.update(world);
  status = plan::PlanStatus::kOk;
  if (tracker_.all_explored()) {
    const std::size_t before = out.size();
    sim::NearestUndetectedController cleanup;
    cleanup.decide(world, idle, out);
    for (std::size_t k = before; k < out.size(); ++k)
      in_cleanup_[static_cast<std::size_t>(out[k].agent)] = 1;
    if (out.size() == before)
      status = plan::PlanStatus::kNoFrontier;
    return false;
  }
  const int n = tracker_.num_nodes();
  std::vector<int> targets(agents, -1);
  std::vector<char> taken(static_cast<std::size_t>(n), 0);
  for (std::size_t j = 0; j < agents; ++j) {
    targets[j] = target_node(world, static_cast<int>(j));
    if (targets[j] >= 0)
      taken[static_cast<std::size_t>(targets[j])] = 1;
  }
  const std::vector<int> unexplored = tracker_.unexplored_nodes();
  std::vector<int> available;
  for (int k : unexplored) {
    if (!taken[static_cast<std::size_t>(k)])
      available.push_back(k);
  }
  marked_.assign(agents, -1);
  if (rule_ != DecisionRule::kTeam)
    marked_ = targets;
  turns_.begin(rule_, idle, available, unexplored, targets, n);
  return true;
}

void NodeDecisions::take(std::span<const int> choices, std::vector<sim::Assignment>& out,
                         bool shared) {
  assigned_.clear();
  turns_.take(choices, assigned_, shared);
  for (const auto& [agent, node] : assigned_) {
    in_cleanup_[static_cast<std::size_t>(agent)] = 0;
    out.push_back({agent, tracker_.centre(node)});
  }
}

}  // namespace magex::env
