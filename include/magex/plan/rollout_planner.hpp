// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/plan/graph_planner.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/simulation.hpp"

namespace magex::plan {

/// How candidates are formed and scored at a decision event.
struct RolloutOptions {
  int candidates = 2;            ///< next-best nodes tried per deciding agent, >= 0
  bool stop = false;             ///< also try "this agent waits here" per deciding agent
  double makespan_weight = 0.0;  ///< cost = mean distance per agent + weight x makespan
};

/// One candidate assignment evaluated at a decision event, with its rollout value: a teacher's
/// Q-value (for agent i and node v, the team's cost when i heads for v and the rest follow the
/// base policy to the end of the episode).
struct CandidateValue {
  int agent = -1;  ///< the agent whose choice differs from the base's; -1: the base's own choice
  int node = -1;   ///< the node that agent heads for; -1 with agent >= 0: it waits
  std::vector<sim::Assignment> assignments;  ///< the event's assignments under this candidate
  double cost = 0.0;           ///< objective of the whole episode: mean distance + w makespan
  double remaining = 0.0;      ///< cost less the same objective of the distances walked so far
  double mean_distance = 0.0;  ///< of the finished rollout episode
  double makespan = 0.0;       ///< of the finished rollout episode
  sim::EpisodeStatus status = sim::EpisodeStatus::kCovered;
};

/// Evaluates the candidates of `simulation`'s current decision event (precondition: !done()):
/// the base's own assignment first, then for each idle agent in index order its next-best
/// `options.candidates` nodes by the base's node cost (ranked_nodes, skipping the node whose
/// target the base gave it) and, with options.stop, "it waits", the other agents as the base
/// assigns them. Each candidate is played to the end of the episode on a copy of the simulation
/// with a copy of the base planner (`base` is in its state at this event, before its plan() for
/// it, and is not changed). In clean-up (no targetable node) there is only the base's candidate.
/// Deterministic for a deterministic base.
std::vector<CandidateValue> evaluate_candidates(const sim::Simulation& simulation,
                                                const GraphPlanner& base,
                                                const RolloutOptions& options);

/// Rollout over a graph planner: Bertsekas, Tsitsiklis and Wu 1997, "Rollout algorithms for
/// combinatorial optimization", Journal of Heuristics 3(3), 245-262, in its fortified form
/// (their Section 3; also Bertsekas 2020, "Rollout, Policy Iteration, and Distributed
/// Reinforcement Learning", Section 2.3.1).
///
/// At every decision event it evaluates the candidates of evaluate_candidates (the base policy
/// named by PlannerConfig::rollout_base, a graph planner, under the configured target semantics)
/// by simulating each to the end, and takes the cheapest; ties, and any candidate not strictly
/// cheaper than the incumbent, keep the base's own choice. Fortified: the incumbent is the best
/// complete trajectory found so far, which is "the base policy from the last adopted candidate
/// on"; the planner carries the base's state along the trajectory it follows (the base plans at
/// every event with the candidate's choice forced on it), so the incumbent's continuation is
/// exactly the base's own candidate at the next event, with the same cost (a check). A candidate
/// replaces it only when strictly cheaper, so the episode's cost never exceeds the base's from
/// the same start (deterministic simulator and base).
///
/// The planner follows the episode on its own copy of the simulation (built from Problem::sim
/// and Problem::context at reset, advanced with the assignments it handed out; a check compares
/// it with the World it is given), so Problem::sim must be the episode's simulator settings.
class RolloutPlanner final : public Planner {
 public:
  explicit RolloutPlanner(const PlannerConfig& config);
  std::string name() const override { return "rollout"; }
  Capabilities capabilities() const override;
  /// Creates the base; throws ConfigError when rollout_base is not a graph planner, and the
  /// base's PlanningError for a problem it cannot plan.
  void reset(const Problem& problem) override;
  PlanResult plan(const sim::World& world, std::span<const int> idle_agents) override;
  bool on_agent_step(const sim::World& world, int agent) override;
  std::unique_ptr<Planner> clone() const override;

  /// The candidates evaluated at the last decision event.
  const std::vector<CandidateValue>& last_candidates() const { return last_; }
  /// Cost of the incumbent trajectory (the cost the episode will have if nothing better is
  /// found); +infinity before the first event.
  double incumbent_cost() const { return incumbent_; }
  /// Events at which a candidate other than the base's own choice was adopted.
  int improvements() const { return improvements_; }

 private:
  RolloutPlanner(const RolloutPlanner& other);
  PlannerConfig config_;
  RolloutOptions options_;
  Problem problem_;
  std::unique_ptr<GraphPlanner> base_;      // follows the real episode
  std::unique_ptr<GraphPlanner> observer_;  // the base as it was after the last decision
  std::optional<sim::Simulation> shadow_;   // the episode, at the last decision event
  std::vector<sim::Assignment> pending_;    // the assignments handed out there
  std::vector<CandidateValue> last_;
  double incumbent_ = 0.0;
  int improvements_ = 0;
};

}  // namespace magex::plan
