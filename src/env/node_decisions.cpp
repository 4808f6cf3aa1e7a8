// SPDX-License-Identifier: MIT
#include "magex/env/node_decisions.hpp"

#include <algorithm>
#include <array>

#include "magex/core/check.hpp"
#include "magex/sim/nearest_controller.hpp"

namespace magex::env {

void NodeDecisions::reset(const map::GridMap& map, const seg::RegionGraph& graph, int num_agents) {
  planner_.check_semantics();
  tracker_.reset(map, graph, planner_.explored_rule, planner_.explored_fraction);
  in_cleanup_.assign(static_cast<std::size_t>(std::max(num_agents, 0)), 0);
  marked_.assign(static_cast<std::size_t>(std::max(num_agents, 0)), -1);
  agent_node_.assign(static_cast<std::size_t>(std::max(num_agents, 0)), -1);
  undetected_.reset(graph);
  if (view_targets())
    view_.reset(graph);
}

int NodeDecisions::target_node(const sim::World& world, int agent) const {
  const sim::AgentState& a = world.agent(agent);
  if (in_cleanup_[static_cast<std::size_t>(agent)])
    return -1;
  if (frontier_targets())
    return agent_node_[static_cast<std::size_t>(agent)];
  if (!a.target)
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
  if (frontier_targets()) {
    // Asked again when its node counts explored or its target cell is seen (GraphPlanner's).
    const int node = agent_node_[static_cast<std::size_t>(agent)];
    if (node < 0)
      return false;
    if (view_targets()) {
      view_.update(world);
      return tracker_.is_explored(node) || view_.gain(world.map().index(*a.target)) == 0;
    }
    return tracker_.is_explored(node) || world.is_detected(world.map().index(*a.target));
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
  // The valid nodes: the unexplored ones, under kFrontier only those that still hold undetected
  // reachable cells (GraphPlanner::targetable_nodes()).
  std::vector<int> unexplored = tracker_.unexplored_nodes();
  std::vector<int> deciding(idle.begin(), idle.end());
  if (frontier_targets()) {
    if (agent_node_.size() != agents)
      agent_node_.assign(agents, -1);
    undetected_.update(world);
    if (view_targets())
      view_.update(world);
    std::erase_if(unexplored, [this](int k) { return undetected_.count(k) == 0; });
    // An idle agent has no node from here on; kExplored keeps the one it had when it can.
    std::vector<int> previous(agents, -1);
    for (std::size_t j = 0; j < agents; ++j) {
      if (!world.agent(static_cast<int>(j)).target) {
        previous[j] = agent_node_[j];
        agent_node_[j] = -1;
      }
    }
    if (unexplored.empty())
      std::fill(agent_node_.begin(), agent_node_.end(), -1);
    if (!unexplored.empty() && planner_.graph_redecide == plan::GraphRedecide::kExplored) {
      deciding.clear();
      for (int i : idle) {
        const int keep = previous[static_cast<std::size_t>(i)];
        if (keep >= 0 && !in_cleanup_[static_cast<std::size_t>(i)] &&
            std::binary_search(unexplored.begin(), unexplored.end(), keep)) {
          assign_frontier(world, i, keep, out);  // its node's next nearest cell, no turn
        } else {
          deciding.push_back(i);
        }
      }
    }
  }
  if (unexplored.empty()) {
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
  std::vector<int> available;
  for (int k : unexplored) {
    if (!taken[static_cast<std::size_t>(k)])
      available.push_back(k);
  }
  marked_.assign(agents, -1);
  if (rule_ != DecisionRule::kTeam)
    marked_ = targets;
  turns_.begin(rule_, deciding, available, unexplored, targets, n);
  return true;
}

void NodeDecisions::take(const sim::World& world, std::span<const int> choices,
                         std::vector<sim::Assignment>& out, bool shared) {
  assigned_.clear();
  turns_.take(choices, assigned_, shared);
  for (const auto& [agent, node] : assigned_) {
    in_cleanup_[static_cast<std::size_t>(agent)] = 0;
    if (frontier_targets())
      assign_frontier(world, agent, node, out);
    else
      out.push_back({agent, tracker_.centre(node)});
  }
}

void NodeDecisions::assign_frontier(const sim::World& world, int agent, int node,
                                    std::vector<sim::Assignment>& out) {
  // The node's undetected cell nearest to the cell the agent plans from, on the field the world's
  // cache keeps for the simulator's path (GraphPlanner::assign).
  const Cell from = world.agent(agent).planning_cell();
  const std::array<int, 1> one{node};
  if (view_targets())
    view_.best(world.distances().field(from), one, nearest_);
  else
    undetected_.nearest(world.distances().field(from), one, nearest_);
  const plan::UndetectedCells::Nearest& n = nearest_[static_cast<std::size_t>(node)];
  MAGEX_CHECK(n.cell != plan::UndetectedCells::kNone);
  in_cleanup_[static_cast<std::size_t>(agent)] = 0;
  agent_node_[static_cast<std::size_t>(agent)] = node;
  // A later choice for an agent kept on its node (kExplored, team rule) replaces the kept one.
  std::erase_if(out, [agent](const sim::Assignment& a) { return a.agent == agent; });
  out.push_back({agent, world.map().cell(n.cell)});
}

}  // namespace magex::env
