// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <string>
#include <vector>

#include "magex/plan/node_tracker.hpp"
#include "magex/plan/planner.hpp"
#include "magex/plan/undetected_cells.hpp"
#include "magex/plan/view_gain.hpp"
#include "magex/sim/nearest_controller.hpp"

namespace magex::plan {

/// Shared machinery of the planners that target region-graph nodes: node tracking under the
/// ExploredRule, the choice of targetable nodes, replanning, and the clean-up fallback.
///
/// What a target is follows PlannerConfig::graph_target:
/// - kCentre (Luo et al. 2019): every target is the centre cell of an unexplored node, and a
///   node's cost (node_distance) is the path distance from the agent to the centre. An agent is
///   asked again (on_agent_step returns true) as soon as its target node counts as explored,
///   since walking on to an explored node's centre only adds distance.
/// - kFrontier: the targetable nodes are the unexplored ones that still hold undetected
///   reachable cells; an agent assigned to node v heads for v's undetected cell nearest to it
///   (path distance from the cell it plans from, ties to the lowest row-major index), and the
///   node's cost is the path distance to that cell. An agent is asked again when its node counts
///   explored or its target cell is detected. Under GraphRedecide::kSeen that is a new decision
///   (for hungarian, a re-solve of the team); under kExplored an agent whose cell was seen is
///   retargeted to its node's next nearest undetected cell without a decision, and the planner
///   decides only for the agents whose node counts explored (or that were idle already).
///   Distances come from one field per distinct planning cell and decision event (the World's
///   distance cache), scanned over the per-node undetected cells (UndetectedCells).
/// - kView: as kFrontier (the same targetable nodes, re-decide rules and costs), except that an
///   agent assigned to node v heads for v's reachable cell c that maximises gain(c) / (1 + d(c)),
///   gain the number of undetected cells c sees and d the path distance from the agent's
///   planning cell (ViewGain::best), and that its target counts as seen once it sees no
///   undetected cell any more.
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

  /// The nodes a decision may target, ascending: the unexplored nodes, and under kFrontier only
  /// those that still hold undetected reachable cells. Valid during assign_nodes and
  /// after plan() (empty in clean-up).
  const std::vector<int>& targetable_nodes() const { return targetable_; }
  /// For rollouts (RolloutPlanner): this event's plan() with `agent`'s own assignment replaced
  /// by one to `node` (its centre, or under kFrontier its nearest undetected cell), or with no
  /// assignment when node is -1 (the agent waits). The planner's state records the replacement,
  /// so that continuing with plan() from here is the base policy after that choice. Without any
  /// targetable node (clean-up) it is plain plan(). Precondition: `agent` is idle, and `node`
  /// is -1 or one of ranked_nodes().
  PlanResult plan_with(const sim::World& world, std::span<const int> idle_agents, int agent,
                       int node);
  /// After plan() or plan_with() on `world`: the targetable nodes by cost for `agent`
  /// (node_distance from its planning cell), ascending, ties to the lower id.
  std::vector<int> ranked_nodes(const sim::World& world, int agent);
  /// The target cell `node` would be for `agent` at the event just planned (see plan_with).
  Cell node_target(const sim::World& world, int agent, int node);

 protected:
  /// Chooses node targets for the idle agents (called when some node is still unexplored).
  /// `available` holds the unexplored nodes no busy agent targets, ascending. Appends
  /// assignments to `out` with assign().
  virtual void assign_nodes(const sim::World& world, std::span<const int> idle_agents,
                            const std::vector<int>& available, PlanResult& out) = 0;
  /// Records agent -> node target in `out`: the node's centre, or under kFrontier its undetected
  /// cell nearest to the agent's planning cell. Call during assign_nodes only.
  void assign(int agent, int node, PlanResult& out);
  /// The node a busy agent heads for (or was assigned at this event), or -1 (idle, or in
  /// clean-up).
  int target_node(const sim::World& world, int agent) const;
  /// A node's cost for an agent planning from `from`: the path distance to its centre, or under
  /// kFrontier to its nearest undetected cell (kUnreachable when it holds none). During
  /// assign_nodes only.
  double node_distance(const sim::World& world, Cell from, int node);
  /// True under kFrontier and kView (targets among a region's cells, re-decided when seen).
  bool frontier_targets() const { return config_.graph_target != GraphTarget::kCentre; }
  bool view_targets() const { return config_.graph_target == GraphTarget::kView; }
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

  // The frontier target semantics.
  PlanResult plan_frontier(const sim::World& world, std::span<const int> idle_agents);
  const std::vector<UndetectedCells::Nearest>& nearest_from(const sim::World& world, Cell from);
  std::vector<int> targetable_;
  std::vector<int> agent_node_;  // kFrontier: per agent, the node of its target, or -1
  UndetectedCells undetected_;
  ViewGain view_;                      // kView only
  const sim::World* world_ = nullptr;  // the world of the decision in progress
  // Per decision event: the nearest undetected cell of every targetable node from a few cells.
  std::vector<Cell> nearest_source_;
  std::vector<std::vector<UndetectedCells::Nearest>> nearest_;
  std::size_t nearest_used_ = 0;
};

}  // namespace magex::plan
