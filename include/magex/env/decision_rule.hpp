// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace magex::env {

/// How the agents of a decision event choose their region-graph nodes (the model file's
/// "decision"; ChebGcnConfig::decision names it).
enum class DecisionRule {
  /// "sequential", the paper's (Luo et al. 2019): the idle agents choose one after the other in
  /// index order, each seeing the nodes chosen before it as targeted by another agent, over the
  /// unexplored nodes that no agent targets.
  kSequential,
  /// "joint": the idle agents of an event choose together, over the unexplored nodes no busy
  /// agent targets, each a distinct node.
  kJoint,
  /// "team": at every event the whole team chooses again, over every unexplored node, each a
  /// distinct node, as the Hungarian baseline re-assigns it; observations mark the other agents'
  /// positions only, not their targets (those are being chosen again).
  kTeam,
};
/// The rule names, for error messages and option help.
inline constexpr const char* kDecisionRuleNames = "sequential, joint, team";
/// "sequential", "joint" or "team".
std::string to_string(DecisionRule rule);
/// Parses a rule name; throws ConfigError naming `key` and the known names.
DecisionRule parse_decision_rule(const std::string& text, const std::string& key = "decision");

/// One turn of a decision event: the agents that choose now, together. Each row (an agent) gets
/// an observation and answers with a node or -1.
struct Turn {
  /// The agents choosing, ascending: one idle agent (sequential), the idle agents (joint) or the
  /// whole team (team).
  std::vector<int> agents;
  /// The agents of `agents` that have no target now (all of them except under the team rule,
  /// where a busy agent that keeps its target, by choosing it or -1, keeps going).
  std::vector<int> idle;
  /// Per node, 1 when a row may choose it; the same for every row, at least one 1.
  std::vector<std::uint8_t> valid;
  /// The rows must choose distinct nodes (joint and team); a sequential turn has one row.
  bool distinct = false;
  /// Nodes chosen by earlier turns of this event; observations mark them as targeted by another
  /// agent (sequential only).
  std::vector<int> pending;
};

/// The turns of one decision event under a DecisionRule: who chooses, alone or together, over
/// which nodes, and which target changes their choices make. Knows nothing of maps or networks:
/// it is given the event's node lists. A value type, copyable.
class DecisionTurns {
 public:
  /// Starts an event. `idle`: the agents that need a target, ascending; `available`: the
  /// unexplored nodes no busy agent targets, ascending; `unexplored`: every unexplored node,
  /// ascending; `targets`: per agent, the node it heads for or -1; `num_nodes`: the graph's.
  void begin(DecisionRule rule, std::span<const int> idle, std::span<const int> available,
             std::span<const int> unexplored, std::span<const int> targets, int num_nodes);
  /// Moves to the event's next turn; false when none is left. A sequential event has a turn per
  /// idle agent that has a node left to choose (an agent without one waits); a joint or team
  /// event has one turn, or none when there are no nodes or no rows.
  bool next();
  /// The current turn (after next() returned true).
  const Turn& turn() const { return turn_; }
  /// Takes the current turn's choices, per row a node the turn allows or -1, and appends
  /// (agent, node) for each new target: every chosen node under the sequential rule; under the
  /// joint and team rules a node other than the one the agent already heads for. Throws
  /// PlanningError naming the agent for a choice the turn does not allow (a node not valid, or
  /// one chosen twice in a distinct turn) or a count other than the turn's rows. `shared`: rows
  /// of a distinct turn may choose the same node, as the simulator lets a planner send two
  /// agents to one target (the rollout planner's candidates do).
  void take(std::span<const int> choices, std::vector<std::pair<int, int>>& assigned,
            bool shared = false);

 private:
  DecisionRule rule_ = DecisionRule::kSequential;
  std::vector<int> idle_;
  std::vector<int> available_;
  std::vector<int> targets_;
  std::size_t next_idle_ = 0;  ///< sequential: the next idle agent to ask
  bool joint_turn_done_ = false;
  std::vector<int> joint_nodes_;
  Turn turn_;
};

}  // namespace magex::env
