// SPDX-License-Identifier: MIT
#include "magex/plan/planner.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "magex/core/error.hpp"
#include "magex/plan/frontier_planner.hpp"
#include "magex/plan/graph_frontier_planner.hpp"
#include "magex/plan/hungarian_planner.hpp"
#include "magex/plan/mtsp_planner.hpp"
#include "magex/plan/nearest_planner.hpp"
#include "magex/plan/rollout_planner.hpp"

namespace magex::plan {

std::string to_string(ExploredRule rule) {
  switch (rule) {
    case ExploredRule::kCentreVisited:
      return "centre";
    case ExploredRule::kSegmentDetected:
      return "segment";
  }
  return "unknown";
}

ExploredRule parse_explored_rule(const std::string& text) {
  if (text == "centre")
    return ExploredRule::kCentreVisited;
  if (text == "segment")
    return ExploredRule::kSegmentDetected;
  throw ConfigError("explored_rule", "'" + text + "'", "expected 'centre' or 'segment'");
}

std::string to_string(GraphTarget target) {
  return target == GraphTarget::kFrontier ? "frontier" : "centre";
}

GraphTarget parse_graph_target(const std::string& text) {
  if (text == "centre")
    return GraphTarget::kCentre;
  if (text == "frontier")
    return GraphTarget::kFrontier;
  throw ConfigError("graph_target", "'" + text + "'", "expected 'centre' or 'frontier'");
}

std::string to_string(GraphRedecide redecide) {
  return redecide == GraphRedecide::kExplored ? "explored" : "seen";
}

GraphRedecide parse_graph_redecide(const std::string& text) {
  if (text == "seen")
    return GraphRedecide::kSeen;
  if (text == "explored")
    return GraphRedecide::kExplored;
  throw ConfigError("graph_redecide", "'" + text + "'", "expected 'seen' or 'explored'");
}

void PlannerConfig::validate() const {
  // Written as negated ranges so that NaN fails too.
  if (!(explored_fraction > 0.0 && explored_fraction <= 1.0)) {
    throw ConfigError("explored_fraction", format_number(explored_fraction), "must be in (0, 1]");
  }
  if (!(frontier_beta >= 0.0 && std::isfinite(frontier_beta))) {
    throw ConfigError("frontier_beta", format_number(frontier_beta), "must be finite and >= 0");
  }
  if (!(frontier_discount_radius_cells > 0.0 && std::isfinite(frontier_discount_radius_cells))) {
    throw ConfigError("frontier_discount_radius_cells",
                      format_number(frontier_discount_radius_cells), "must be finite and > 0");
  }
  if (mtsp_iterations < 0) {
    throw ConfigError("mtsp_iterations", std::to_string(mtsp_iterations), "must be >= 0");
  }
  if (rollout_candidates < 0) {
    throw ConfigError("rollout_candidates", std::to_string(rollout_candidates), "must be >= 0");
  }
  if (!(rollout_makespan_weight >= 0.0 && std::isfinite(rollout_makespan_weight))) {
    throw ConfigError("rollout_makespan_weight", format_number(rollout_makespan_weight),
                      "must be finite and >= 0");
  }
  if (rollout_base.empty() || rollout_base == "rollout") {
    throw ConfigError("rollout_base", "'" + rollout_base + "'",
                      "must name a registered planner other than rollout");
  }
}

void PlannerController::decide(const sim::World& world, std::span<const int> idle_agents,
                               std::vector<sim::Assignment>& out) {
  PlanResult result = planner_->plan(world, idle_agents);
  last_status_ = result.status;
  out.insert(out.end(), result.assignments.begin(), result.assignments.end());
}

bool PlannerController::should_replan(const sim::World& world, int agent) {
  return planner_->on_agent_step(world, agent);
}

PlannerRegistry& PlannerRegistry::instance() {
  static PlannerRegistry registry;
  return registry;
}

PlannerRegistry::PlannerRegistry() {
  add("frontier", "grid frontiers with utility discount (Burgard et al. 2005)",
      [](const PlannerConfig& c) { return std::make_unique<FrontierPlanner>(c); });
  add("frontier-paper",
      "the frontier baseline as the MAG-DQN paper prints it: squared cost, no replanning when "
      "the target is seen",
      [](const PlannerConfig& c) {
        return std::make_unique<FrontierPlanner>(c, FrontierPlanner::Variant::kPaper);
      });
  add("graph-frontier", "nearest unexplored region node not taken by another agent",
      [](const PlannerConfig& c) { return std::make_unique<GraphFrontierPlanner>(c); });
  add("hungarian", "optimal assignment of agents to unexplored nodes at each decision event (Kuhn 1955)",
      [](const PlannerConfig& c) { return std::make_unique<HungarianPlanner>(c); });
  add("mtsp", "min-max multi-agent routes over the unexplored nodes, replanned",
      [](const PlannerConfig& c) { return std::make_unique<MtspPlanner>(c); });
  add("rollout",
      "fortified rollout over a graph planner (--rollout-base): each candidate played to the end "
      "(Bertsekas, Tsitsiklis and Wu 1997)",
      [](const PlannerConfig& c) { return std::make_unique<RolloutPlanner>(c); });
  add("nearest", "nearest undetected cell not taken by another agent (simulator rule)",
      [](const PlannerConfig&) { return std::make_unique<NearestPlanner>(); });
}

void PlannerRegistry::add(const std::string& name, const std::string& description,
                          PlannerFactory factory) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry entry{description, std::move(factory)};
  auto it = std::lower_bound(entries_.begin(), entries_.end(), name,
                             [](const auto& e, const std::string& n) { return e.first < n; });
  if (it != entries_.end() && it->first == name) {
    it->second = std::move(entry);
  } else {
    entries_.insert(it, {name, std::move(entry)});
  }
}

bool PlannerRegistry::remove(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = std::find_if(entries_.begin(), entries_.end(),
                         [&](const auto& e) { return e.first == name; });
  if (it == entries_.end())
    return false;
  entries_.erase(it);
  return true;
}

std::unique_ptr<Planner> PlannerRegistry::create(const std::string& name,
                                                 const PlannerConfig& config) const {
  PlannerFactory factory;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [n, entry] : entries_) {
      if (n == name)
        factory = entry.factory;
    }
  }
  if (!factory) {
    std::string known;
    for (const std::string& n : names())
      known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("unknown planner '" + name + "'; known: " + known);
  }
  config.validate();
  return factory(config);
}

bool PlannerRegistry::contains(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == name; });
}

std::vector<std::string> PlannerRegistry::names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_)
    out.push_back(e.first);
  return out;  // entries_ is kept sorted by name
}

std::string PlannerRegistry::description(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [n, entry] : entries_) {
    if (n == name)
      return entry.description;
  }
  return {};
}

}  // namespace magex::plan
