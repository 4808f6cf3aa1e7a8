// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <string>
#include <vector>

#include "magex/plan/node_tracker.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/nearest_controller.hpp"

namespace magex::plan {

/// Shared machinery of the planners that target region-graph nodes: node tracking under the
/// ExploredRule, the choice of targetable nodes, replanning, and the clean-up fallback.
///
/// Every target a graph planner hands out is the centre cell of an unexplored node. An agent is
/// asked again (on_agent_step returns true) as soon as its target node counts as explored, since
/// walking on to an explored node's centre only adds distance.
///
/// Clean-up: when every node counts explored but coverage is still below the target (possible
/// under kSegmentDetected with explored_fraction < 1, or when a centre's view misses cells of its
/// segment, e.g. behind clutter), idle agents fall back to the simulator's built-in rule
/// (sim::NearestUndetectedController): each idle agent in index order heads for the nearest
/// undetected cell that no other agent heads for, and is asked again when that cell is detected.
/// So every graph planner finishes with full coverage whatever the segmentation.
class GraphPlanner : public Planner {
 public:
  explicit GraphPlanner(const PlannerConfig& config) : config_(config) {}
  GraphPlanner& operator=(const GraphPlanner&) = delete;
  Capabilities capabilities() const override;
  /// Throws PlanningError naming the planner when the problem has no region graph or the graph
  /// does not match the map.
  void reset(const Problem& problem) override;
  PlanResult plan(const sim::World& world, std::span<const int> idle_agents) override;
  bool on_agent_step(const sim::World& world, int agent) override;

  const NodeTracker& tracker() const { return tracker_; }

 protected:
  /// Chooses node targets for the idle agents (called when some node is still unexplored).
  /// `available` holds the unexplored nodes no busy agent targets, ascending. Appends
  /// assignments to `out` with assign().
  virtual void assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                            const std::vector<int>& available, PlanResult& out) = 0;
  /// Records agent -> node centre in `out`.
  void assign(int agent, int node, PlanResult& out);
  /// The node a busy agent heads for, or -1 (idle, or in clean-up).
  int target_node(const sim::World& world, int agent) const;
  const PlannerConfig& config() const { return config_; }
  const Problem& problem() const { return problem_; }
  /// For clone() in implementations: copies the per-episode state (tracker, clean-up flags).
  GraphPlanner(const GraphPlanner& other);

 private:
  PlannerConfig config_;
  Problem problem_;
  NodeTracker tracker_;
  sim::NearestUndetectedController cleanup_;
  std::vector<char> in_cleanup_;  // per agent: its current target came from the clean-up rule
};

}  // namespace magex::plan
