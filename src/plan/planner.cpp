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
    case ExploredRule::kCellsDetected:
      return "cells";
  }
  return "unknown";
}

ExploredRule parse_explored_rule(const std::string& text) {
  if (text == "centre")
    return ExploredRule::kCentreVisited;
  if (text == "segment")
    return ExploredRule::kSegmentDetected;
  if (text == "cells")
    return ExploredRule::kCellsDetected;
  throw ConfigError("explored_rule", "'" + text + "'", "expected 'centre', 'segment' or 'cells'");
}

std::string to_string(GraphTarget target) {
  switch (target) {
    case GraphTarget::kFrontier:
      return "frontier";
    case GraphTarget::kView:
      return "view";
    case GraphTarget::kCentre:
      break;
  }
  return "centre";
}

GraphTarget parse_graph_target(const std::string& text) {
  if (text == "centre")
    return GraphTarget::kCentre;
  if (text == "frontier")
    return GraphTarget::kFrontier;
  if (text == "view")
    return GraphTarget::kView;
  throw ConfigError("graph_target", "'" + text + "'", "expected 'centre', 'frontier' or 'view'");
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

// The rows leave the fields they do not name at their defaults; GCC before 13 warns of each.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const params::Table<PlannerConfig>& planner_params() {
  using params::Range;
  static const params::Table<PlannerConfig> table = [] {
    params::Table<PlannerConfig> t;
    t.word(
        {.option = "explored-rule",
         .field = "explored_rule",
         .help = "when a node counts as explored: centre (an agent entered its centre), "
                 "segment (its centre was entered or --explored-fraction of its cells were "
                 "detected) or cells (--explored-fraction of its cells were detected; needs "
                 "--graph-target frontier or view)",
         .words = {"centre", "segment", "cells"},
         .example = "centre"},
        [](const PlannerConfig& c) { return to_string(c.explored_rule); },
        [](PlannerConfig& c, const std::string& w) {
          c.explored_rule = parse_explored_rule(w);
          c.explored_rule_given = true;
        });
    t.number(
        {.option = "explored-fraction",
         .field = "explored_fraction",
         .help = "detected share of a segment that makes its node explored",
         .range = Range::open_closed(0, 1),
         .example = "0.9"},
        [](auto& c) -> auto& { return c.explored_fraction; });
    t.number(
        {.option = "frontier-beta",
         .field = "frontier_beta",
         .help = "frontier: weight of the normalised path cost against the utility",
         .range = Range::at_least(0),
         .example = "2",
         .readers = {"frontier", "frontier-paper"}},
        [](auto& c) -> auto& { return c.frontier_beta; });
    t.number(
        {.option = "frontier-radius",
         .field = "frontier_discount_radius_cells",
         .help = "frontier: utility discount radius around chosen targets",
         .unit = "cells",
         .range = Range::above(0),
         .example = "5",
         .readers = {"frontier", "frontier-paper"}},
        [](auto& c) -> auto& { return c.frontier_discount_radius_cells; });
    t.flag(
        {.option = "hungarian-idle-only",
         .field = "hungarian_reassign_all",
         .help = "hungarian: assign only idle agents at each event (default: re-solve for the "
                 "whole team)",
         .readers = {"hungarian"}},
        [](auto& c) -> auto& { return c.hungarian_reassign_all; }, /*sets=*/false);
    t.number(
        {.option = "mtsp-iterations",
         .field = "mtsp_iterations",
         .help = "mtsp: local-search move attempts per replanning",
         .range = Range::at_least(0),
         .example = "50",
         .readers = {"mtsp"}},
        [](auto& c) -> auto& { return c.mtsp_iterations; });
    t.flag(
        {.option = "mtsp-warm-start",
         .field = "mtsp_warm_start",
         .help = "mtsp: start each replanning from the previous routes (default: a fresh "
                 "construction)",
         .recorded_when_default = false,
         .readers = {"mtsp"}},
        [](auto& c) -> auto& { return c.mtsp_warm_start; });
    t.text(
        {.option = "model",
         .field = "model_path",
         .help = "learned planners: the model file (default: the product model)",
         .key = "model",
         .readers = {"magdqn"}},
        [](auto& c) -> auto& { return c.model_path; });
    t.word(
        {.option = "graph-target",
         .field = "graph_target",
         .help = "graph planners: what an assigned node means, centre (walk to its centre, the "
                 "paper's), frontier (its nearest undetected cell, retargeted when seen) or view "
                 "(its cell seeing the most undetected cells per unit of path distance, "
                 "retargeted when that cell sees none)",
         .words = {"centre", "frontier", "view"},
         .example = "frontier",
         .recorded_when_default = false,
         .readers = {"graph-frontier", "hungarian", "mtsp", "rollout", "magdqn"}},
        [](const PlannerConfig& c) { return to_string(c.graph_target); },
        [](PlannerConfig& c, const std::string& w) {
          c.graph_target = parse_graph_target(w);
          c.graph_target_given = true;
        });
    t.word(
        {.option = "graph-redecide",
         .field = "graph_redecide",
         .help = "graph planners under --graph-target frontier or view: seen (decide again "
                 "whenever a target cell is seen, or sees nothing new) or explored (keep the "
                 "region until it counts explored)",
         .words = {"seen", "explored"},
         .example = "explored",
         .recorded_when_default = false,
         .readers = {"graph-frontier", "hungarian", "mtsp", "rollout", "magdqn"}},
        [](const PlannerConfig& c) { return to_string(c.graph_redecide); },
        [](PlannerConfig& c, const std::string& w) {
          c.graph_redecide = parse_graph_redecide(w);
          c.graph_redecide_given = true;
        });
    t.text(
        {.option = "rollout-base",
         .field = "rollout_base",
         .help = "rollout: the base planner, a registered graph planner",
         .example = "graph-frontier",
         .recorded_when_default = false,
         .readers = {"rollout"}},
        [](auto& c) -> auto& { return c.rollout_base; });
    t.number(
        {.option = "rollout-candidates",
         .field = "rollout_candidates",
         .help = "rollout: next-best nodes tried per deciding agent",
         .range = Range::at_least(0),
         .example = "3",
         .recorded_when_default = false,
         .readers = {"rollout"}},
        [](auto& c) -> auto& { return c.rollout_candidates; });
    t.flag(
        {.option = "rollout-stop",
         .field = "rollout_stop",
         .help = "rollout: also try 'this agent stops here' for each deciding agent",
         .recorded_when_default = false,
         .readers = {"rollout"}},
        [](auto& c) -> auto& { return c.rollout_stop; });
    t.number(
        {.option = "rollout-makespan-weight",
         .field = "rollout_makespan_weight",
         .help = "rollout: cost = mean distance per agent + weight x makespan",
         .range = Range::at_least(0),
         .example = "0.5",
         .recorded_when_default = false,
         .readers = {"rollout"}},
        [](auto& c) -> auto& { return c.rollout_makespan_weight; });
    return t;
  }();
  return table;
}
#pragma GCC diagnostic pop

void PlannerConfig::check_semantics() const {
  if (explored_rule == ExploredRule::kCellsDetected && graph_target == GraphTarget::kCentre) {
    // Under centre targets an agent standing on a centre whose cells are not all detected would
    // be sent to it again.
    throw ConfigError("explored_rule", "'cells'", "needs --graph-target frontier or view");
  }
}

void PlannerConfig::validate() const {
  planner_params().validate(*this);
  check_semantics();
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
