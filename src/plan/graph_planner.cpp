// SPDX-License-Identifier: MIT
#include "magex/plan/graph_planner.hpp"

#include <algorithm>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::plan {

GraphPlanner::GraphPlanner(const GraphPlanner& other)
    : Planner(other),
      config_(other.config_),
      problem_(other.problem_),
      tracker_(other.tracker_),
      in_cleanup_(other.in_cleanup_),
      targetable_(other.targetable_),
      agent_node_(other.agent_node_),
      undetected_(other.undetected_),
      view_(other.view_) {}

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
  config_.check_semantics();
  try {
    tracker_.reset(*problem.map, *problem.graph, config_.explored_rule, config_.explored_fraction);
  } catch (const PlanningError& e) {
    throw PlanningError("planner '" + name() + "': " + e.what());
  }
  problem_ = problem;
  cleanup_.reset();
  in_cleanup_.assign(static_cast<std::size_t>(std::max(problem.num_agents, 0)), 0);
  agent_node_.assign(static_cast<std::size_t>(std::max(problem.num_agents, 0)), -1);
  undetected_.reset(*problem.graph);
  if (view_targets())
    view_.reset(*problem.graph);
  targetable_.clear();
  nearest_used_ = 0;
}

int GraphPlanner::target_node(const sim::World& world, int agent) const {
  if (in_cleanup_[static_cast<std::size_t>(agent)])
    return -1;
  if (frontier_targets())
    return agent_node_[static_cast<std::size_t>(agent)];
  const sim::AgentState& a = world.agent(agent);
  if (!a.target)
    return -1;
  return tracker_.node_at_centre(*a.target);
}

void GraphPlanner::assign(int agent, int node, PlanResult& out) {
  in_cleanup_[static_cast<std::size_t>(agent)] = 0;
  if (!frontier_targets()) {
    out.assignments.push_back({agent, tracker_.centre(node)});
    return;
  }
  MAGEX_CHECK(world_ != nullptr);
  const Cell from = world_->agent(agent).planning_cell();
  const UndetectedCells::Nearest& n = nearest_from(*world_, from)[static_cast<std::size_t>(node)];
  MAGEX_CHECK(n.cell != UndetectedCells::kNone);
  agent_node_[static_cast<std::size_t>(agent)] = node;
  out.assignments.push_back({agent, world_->map().cell(n.cell)});
}

const std::vector<UndetectedCells::Nearest>& GraphPlanner::nearest_from(const sim::World& world,
                                                                        Cell from) {
  for (std::size_t k = 0; k < nearest_used_; ++k) {
    if (nearest_source_[k] == from)
      return nearest_[k];
  }
  if (nearest_used_ == nearest_.size()) {
    nearest_.emplace_back();
    nearest_source_.emplace_back();
  }
  const std::size_t k = nearest_used_++;
  nearest_source_[k] = from;
  std::vector<UndetectedCells::Nearest>& out = nearest_[k];
  out.assign(static_cast<std::size_t>(tracker_.num_nodes()), UndetectedCells::Nearest{});
  // One field from the planning cell serves every node; the distance cache keeps it for the
  // simulator, which walks the path to the chosen cell along it.
  if (view_targets())
    view_.best(world.distances().field(from), targetable_, out);
  else
    undetected_.nearest(world.distances().field(from), targetable_, out);
  return out;
}

double GraphPlanner::node_distance(const sim::World& world, Cell from, int node) {
  if (!frontier_targets()) {
    // From the centre's field, which the map's store keeps for every episode: path distances
    // are exactly symmetric, so this is the agent's distance to the centre.
    return world.distances().field(tracker_.centre(node)).distance(from);
  }
  return nearest_from(world, from)[static_cast<std::size_t>(node)].distance;
}

PlanResult GraphPlanner::plan(const sim::World& world, std::span<const int> idle_agents) {
  if (in_cleanup_.size() != static_cast<std::size_t>(world.num_agents())) {
    in_cleanup_.assign(static_cast<std::size_t>(world.num_agents()), 0);
  }
  tracker_.update(world);
  if (frontier_targets())
    return plan_frontier(world, idle_agents);
  PlanResult result;
  if (tracker_.all_explored()) {
    targetable_.clear();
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
  targetable_ = tracker_.unexplored_nodes();
  std::vector<int> available;
  for (int k : targetable_) {
    if (!taken[static_cast<std::size_t>(k)])
      available.push_back(k);
  }
  assign_nodes(world, idle_agents, available, result);
  return result;
}

PlanResult GraphPlanner::plan_frontier(const sim::World& world, std::span<const int> idle_agents) {
  const auto agents = static_cast<std::size_t>(world.num_agents());
  if (agent_node_.size() != agents)
    agent_node_.assign(agents, -1);
  undetected_.update(world);
  if (view_targets())
    view_.update(world);
  nearest_used_ = 0;
  world_ = &world;
  targetable_.clear();
  for (int k : tracker_.unexplored_nodes()) {
    if (undetected_.count(k) > 0)
      targetable_.push_back(k);
  }
  // The node each idle agent was heading for when it became idle (its cell was seen or
  // reached, or its node counts explored); idle agents have no node from here on.
  std::vector<int> previous(agents, -1);
  for (std::size_t j = 0; j < agents; ++j) {
    if (!world.agent(static_cast<int>(j)).target) {
      previous[j] = agent_node_[j];
      agent_node_[j] = -1;
    }
  }
  PlanResult result;
  if (targetable_.empty()) {
    world_ = nullptr;
    std::fill(agent_node_.begin(), agent_node_.end(), -1);
    cleanup_.decide(world, idle_agents, result.assignments);
    for (const sim::Assignment& a : result.assignments)
      in_cleanup_[static_cast<std::size_t>(a.agent)] = 1;
    if (result.assignments.empty())
      result.status = PlanStatus::kNoFrontier;
    return result;
  }
  std::vector<char> is_target(static_cast<std::size_t>(tracker_.num_nodes()), 0);
  for (int k : targetable_)
    is_target[static_cast<std::size_t>(k)] = 1;
  // kExplored: an agent whose node still holds undetected cells keeps it (its next nearest
  // cell), without a decision; the others are decided for.
  std::vector<int> deciding;
  for (int i : idle_agents) {
    const int keep = previous[static_cast<std::size_t>(i)];
    if (config_.graph_redecide == GraphRedecide::kExplored && keep >= 0 &&
        is_target[static_cast<std::size_t>(keep)] && !in_cleanup_[static_cast<std::size_t>(i)]) {
      assign(i, keep, result);
    } else {
      deciding.push_back(i);
    }
  }
  if (!deciding.empty()) {
    std::vector<char> taken(static_cast<std::size_t>(tracker_.num_nodes()), 0);
    for (int j = 0; j < world.num_agents(); ++j) {
      const int node = target_node(world, j);
      if (node >= 0)
        taken[static_cast<std::size_t>(node)] = 1;
    }
    std::vector<int> available;
    for (int k : targetable_) {
      if (!taken[static_cast<std::size_t>(k)])
        available.push_back(k);
    }
    const std::size_t kept = result.assignments.size();
    assign_nodes(world, deciding, available, result);
    // A planner that re-solves the team may move an agent just kept on its node: the later
    // assignment stands, and the agent is handed one target.
    if (kept > 0 && result.assignments.size() > kept) {
      std::vector<char> later(agents, 0);
      for (std::size_t k = kept; k < result.assignments.size(); ++k)
        later[static_cast<std::size_t>(result.assignments[k].agent)] = 1;
      std::vector<sim::Assignment> merged;
      for (std::size_t k = 0; k < result.assignments.size(); ++k) {
        if (k >= kept || !later[static_cast<std::size_t>(result.assignments[k].agent)])
          merged.push_back(result.assignments[k]);
      }
      result.assignments = std::move(merged);
    }
  }
  world_ = nullptr;
  return result;
}

bool GraphPlanner::on_agent_step(const sim::World& world, int agent) {
  tracker_.update(world);
  const sim::AgentState& a = world.agent(agent);
  if (!a.target)
    return false;
  if (in_cleanup_[static_cast<std::size_t>(agent)])
    return cleanup_.should_replan(world, agent);
  if (frontier_targets()) {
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

}  // namespace magex::plan

namespace magex::plan {

PlanResult GraphPlanner::plan_with(const sim::World& world, std::span<const int> idle_agents,
                                   int agent, int node) {
  PlanResult result = plan(world, idle_agents);
  if (targetable_.empty())
    return result;
  std::erase_if(result.assignments, [agent](const sim::Assignment& a) { return a.agent == agent; });
  if (node < 0) {
    if (frontier_targets())
      agent_node_[static_cast<std::size_t>(agent)] = -1;
    return result;
  }
  world_ = &world;
  assign(agent, node, result);
  world_ = nullptr;
  return result;
}

std::vector<int> GraphPlanner::ranked_nodes(const sim::World& world, int agent) {
  const Cell from = world.agent(agent).planning_cell();
  std::vector<std::pair<double, int>> order;
  order.reserve(targetable_.size());
  for (int k : targetable_)
    order.emplace_back(node_distance(world, from, k), k);
  std::sort(order.begin(), order.end());
  std::vector<int> out;
  out.reserve(order.size());
  for (const auto& [d, k] : order)
    out.push_back(k);
  return out;
}

Cell GraphPlanner::node_target(const sim::World& world, int agent, int node) {
  if (!frontier_targets())
    return tracker_.centre(node);
  const Cell from = world.agent(agent).planning_cell();
  return world.map().cell(nearest_from(world, from)[static_cast<std::size_t>(node)].cell);
}

}  // namespace magex::plan
