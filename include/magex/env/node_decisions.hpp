// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/env/decision_rule.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/plan/node_tracker.hpp"
#include "magex/plan/planner.hpp"
#include "magex/plan/undetected_cells.hpp"
#include "magex/plan/view_gain.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/world.hpp"

namespace magex::env {

/// The decisions of an episode over region-graph nodes: which nodes count as explored (the
/// shared plan::ExploredRule), the decision events and their turns under a DecisionRule, when an
/// agent is asked again, and the clean-up fallback. The rules are plan::GraphPlanner's, so the
/// learned policy and the classical graph planners target nodes alike:
/// - under plan::GraphTarget::kCentre (the paper's) every target is the centre cell of an
///   unexplored node; an agent is asked again as soon as its target node counts as explored;
/// - under plan::GraphTarget::kFrontier the valid nodes are the unexplored ones that still hold
///   undetected reachable cells (GraphPlanner::targetable_nodes()); an agent that chooses node v
///   heads for v's undetected cell nearest to the cell it plans from (ties to the lowest
///   row-major index) and is asked again when v counts explored or that cell is detected. Under
///   plan::GraphRedecide::kExplored an agent whose cell was seen keeps v, retargeted to v's next
///   nearest undetected cell without a turn, until v counts explored;
/// - under plan::GraphTarget::kView as under kFrontier, except that the agent heads for v's cell
///   with the most view gain per unit of path distance (plan::ViewGain::best) and is asked again
///   when v counts explored or that cell sees no undetected cell any more;
/// - once every node counts explored but coverage is short of the target, idle agents follow the
///   simulator's built-in rule (sim::NearestUndetectedController) and are asked again when
///   their cell is detected.
/// Used by the Environment (with a Simulation) and by the magdqn planner (on the World the
/// simulator hands it). A value type: copying it copies the episode's node state.
class NodeDecisions {
 public:
  /// Reads the explored rule from `planner` (validated by the caller).
  NodeDecisions(const plan::PlannerConfig& planner, DecisionRule rule)
      : planner_(planner), rule_(rule) {}

  /// Starts an episode. Throws PlanningError when the graph does not match the map.
  void reset(const map::GridMap& map, const seg::RegionGraph& graph, int num_agents);
  /// Acts with another rule from the next event on.
  void set_rule(DecisionRule rule) { rule_ = rule; }
  DecisionRule rule() const { return rule_; }

  /// After `agent` entered a cell (the simulator's should_replan): brings the node state up to
  /// date; true when the agent should be asked again (its target node counts explored, or its
  /// clean-up cell was detected).
  bool on_agent_step(const sim::World& world, int agent);
  /// A decision event for the simulator's idle agents. When every node counts explored, appends
  /// the clean-up rule's assignments to `out` and returns false (no turns; `status` is kNoFrontier
  /// when none was made). Otherwise starts the event's turns and returns true: call next_turn()
  /// until it returns false, answering each turn with take().
  bool begin_event(const sim::World& world, std::span<const int> idle,
                   std::vector<sim::Assignment>& out, plan::PlanStatus& status);
  /// The event's next turn; false when the event is complete.
  bool next_turn() { return turns_.next(); }
  const Turn& turn() const { return turns_.turn(); }
  /// The current turn's choices (per row a node or -1, see DecisionTurns::take): appends an
  /// assignment for each new target, to the node's centre or under kFrontier to its undetected
  /// cell nearest to the agent's planning cell. `world` is the event's. `shared`: as
  /// DecisionTurns::take.
  void take(const sim::World& world, std::span<const int> choices,
            std::vector<sim::Assignment>& out, bool shared = false);

  const plan::NodeTracker& tracker() const { return tracker_; }
  /// Per agent, the node it heads for as the current event's observations mark it: its target
  /// node, or -1 (idle, in clean-up, or under the team rule, where targets are chosen again).
  std::span<const int> marked_targets() const { return marked_; }
  /// The node `agent` heads for (its centre, or under kFrontier one of its undetected cells), or
  /// -1 (idle, or in clean-up).
  int target_node(const sim::World& world, int agent) const;
  /// True under kFrontier and kView (targets among a node's cells).
  bool frontier_targets() const { return planner_.graph_target != plan::GraphTarget::kCentre; }
  bool view_targets() const { return planner_.graph_target == plan::GraphTarget::kView; }

 private:
  plan::PlannerConfig planner_;
  DecisionRule rule_;
  plan::NodeTracker tracker_;
  std::vector<std::uint8_t> in_cleanup_;  ///< per agent: its target came from the clean-up rule
  std::vector<int> marked_;
  DecisionTurns turns_;
  std::vector<std::pair<int, int>> assigned_;
  // The frontier target semantics.
  plan::UndetectedCells undetected_;
  plan::ViewGain view_;          ///< kView only
  std::vector<int> agent_node_;  ///< kFrontier: per agent, the node of its target, or -1
  std::vector<plan::UndetectedCells::Nearest> nearest_;
  void assign_frontier(const sim::World& world, int agent, int node,
                       std::vector<sim::Assignment>& out);
};

}  // namespace magex::env
