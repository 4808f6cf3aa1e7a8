// SPDX-License-Identifier: MIT
#include "magex/env/decision_rule.hpp"

#include <algorithm>
#include <string>

#include "magex/core/error.hpp"

namespace magex::env {

std::string to_string(DecisionRule rule) {
  switch (rule) {
    case DecisionRule::kSequential:
      return "sequential";
    case DecisionRule::kJoint:
      return "joint";
    case DecisionRule::kTeam:
      return "team";
  }
  return "sequential";
}

DecisionRule parse_decision_rule(const std::string& text, const std::string& key) {
  for (DecisionRule rule : {DecisionRule::kSequential, DecisionRule::kJoint, DecisionRule::kTeam}) {
    if (to_string(rule) == text)
      return rule;
  }
  throw ConfigError(key, text, "must be 'sequential', 'joint' or 'team'");
}

void DecisionTurns::begin(DecisionRule rule, std::span<const int> idle,
                          std::span<const int> available, std::span<const int> unexplored,
                          std::span<const int> targets, int num_nodes) {
  rule_ = rule;
  idle_.assign(idle.begin(), idle.end());
  available_.assign(available.begin(), available.end());
  targets_.assign(targets.begin(), targets.end());
  next_idle_ = 0;
  joint_turn_done_ = false;
  turn_ = Turn{};
  turn_.valid.assign(static_cast<std::size_t>(num_nodes), 0);
  // team: every agent over every unexplored node; joint: the idle agents over the nodes no busy
  // agent targets (busy agents keep their targets, as under sequential decisions).
  if (rule == DecisionRule::kTeam) {
    joint_nodes_.assign(unexplored.begin(), unexplored.end());
  } else {
    joint_nodes_.assign(available.begin(), available.end());
  }
}

bool DecisionTurns::next() {
  const int n = static_cast<int>(turn_.valid.size());
  if (rule_ == DecisionRule::kSequential) {
    while (next_idle_ < idle_.size()) {
      const int agent = idle_[next_idle_++];
      std::fill(turn_.valid.begin(), turn_.valid.end(), 0);
      bool any = false;
      for (int v : available_) {
        if (std::find(turn_.pending.begin(), turn_.pending.end(), v) == turn_.pending.end()) {
          turn_.valid[static_cast<std::size_t>(v)] = 1;
          any = true;
        }
      }
      if (!any)
        continue;  // nothing left for this agent: it waits, as under Hungarian
      turn_.agents.assign(1, agent);
      turn_.idle.assign(1, agent);
      turn_.distinct = false;
      return true;
    }
    return false;
  }
  if (joint_turn_done_)
    return false;
  joint_turn_done_ = true;
  turn_.agents.clear();
  if (rule_ == DecisionRule::kTeam) {
    for (int i = 0; i < static_cast<int>(targets_.size()); ++i)
      turn_.agents.push_back(i);
  } else {
    turn_.agents = idle_;
    std::sort(turn_.agents.begin(), turn_.agents.end());
  }
  if (joint_nodes_.empty() || turn_.agents.empty())
    return false;
  turn_.idle = idle_;
  std::sort(turn_.idle.begin(), turn_.idle.end());
  std::fill(turn_.valid.begin(), turn_.valid.end(), 0);
  for (int v : joint_nodes_) {
    if (v >= 0 && v < n)
      turn_.valid[static_cast<std::size_t>(v)] = 1;
  }
  turn_.distinct = true;
  return true;
}

void DecisionTurns::take(std::span<const int> choices, std::vector<std::pair<int, int>>& assigned,
                         bool shared) {
  const std::size_t rows = turn_.agents.size();
  if (choices.size() != rows) {
    throw PlanningError("a turn of " + std::to_string(rows) + " agent(s) was given " +
                        std::to_string(choices.size()) + " choice(s)");
  }
  const int n = static_cast<int>(turn_.valid.size());
  for (std::size_t r = 0; r < rows; ++r) {
    const int node = choices[r];
    if (node < 0)
      continue;
    const int agent = turn_.agents[r];
    if (node >= n || turn_.valid[static_cast<std::size_t>(node)] == 0) {
      throw PlanningError("agent " + std::to_string(agent) + " chose node " + std::to_string(node) +
                          ", which this turn does not offer (explored, taken or not a node)");
    }
    for (std::size_t k = 0; k < r && turn_.distinct && !shared; ++k) {
      if (choices[k] == node) {
        throw PlanningError("agents " + std::to_string(turn_.agents[k]) + " and " +
                            std::to_string(agent) + " both chose node " + std::to_string(node) +
                            ", expected distinct nodes");
      }
    }
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const int node = choices[r];
    const int agent = turn_.agents[r];
    if (node < 0)
      continue;  // sequential: the agent waits; joint and team: no node, or keep the target
    if (rule_ == DecisionRule::kSequential) {
      turn_.pending.push_back(node);
    } else if (targets_[static_cast<std::size_t>(agent)] == node) {
      continue;  // already heading there
    }
    assigned.emplace_back(agent, node);
  }
}

}  // namespace magex::env
