// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/env/decision_rule.hpp"
#include "magex/env/detection_credit.hpp"
#include "magex/env/node_decisions.hpp"
#include "magex/env/node_features.hpp"
#include "magex/env/observation_builder.hpp"
#include "magex/env/reward.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/sim_config.hpp"
#include "magex/sim/simulation.hpp"

namespace magex::env {

/// Settings of an Environment.
struct EnvConfig {
  FeatureSet features = FeatureSet::kPaper;  ///< what each agent observes per node
  DecisionRule decision = DecisionRule::kSequential;
  RewardConfig reward;
  plan::PlannerConfig planner;  ///< the explored rule (as in evaluation)
  sim::SimConfig sim;           ///< sensor range, coverage target, step and decision caps
  /// Keep each transition's observations (EnvTransition::observation and next_observation);
  /// off for episodes whose transitions only count (a greedy evaluation).
  bool keep_observations = true;
  /// Throws ConfigError naming the first bad field.
  void validate() const;
};

/// A map to explore: a working map and its region graph, both outliving the environment's
/// episodes on it.
struct EnvMap {
  std::string name;
  const map::GridMap* map = nullptr;
  const seg::RegionGraph* graph = nullptr;
};

/// The free cells inside some segment of `map`: where an episode may start.
std::vector<Cell> start_cells(const EnvMap& map);

/// One agent's transition, closed: from its decision (s, a) to its next decision (s') or the
/// episode's end, with the reward accumulated in between.
struct EnvTransition {
  int agent = 0;
  int action = 0;           ///< the node chosen at s
  double start_time = 0.0;  ///< when it was chosen
  double end_time = 0.0;    ///< when the transition closed
  double reward = 0.0;      ///< the RewardFunction's, the terminal bonus included
  /// Every node counted explored: the exploration task ended (the bonus was added).
  bool terminated = false;
  /// The episode ended otherwise (coverage target, a step or decision cap, a stall) with the
  /// transition still open.
  bool truncated = false;
  std::vector<float> observation;  ///< s, n x F row-major (empty without keep_observations)
  /// s', n x F row-major: the agent's observation at its next decision; empty when the
  /// episode ended (terminated or truncated) or without keep_observations.
  std::vector<float> next_observation;
  std::vector<std::uint8_t> next_valid;  ///< the nodes valid at s'; empty when it ended
  bool ended() const { return terminated || truncated; }
};

/// Multi-agent exploration of a known map as a learning environment, on the exact event-driven
/// simulator (sim::Simulation): the MDP of MAG-DQN (Luo, Subagdja, Wang and Tan 2019, "Multi-Agent
/// Collaborative Exploration through Graph-based Deep Reinforcement Learning", IEEE ICA), whose
/// actions are region-graph nodes, with asynchronous decisions in continuous time.
///
/// reset() starts an episode and runs it to its first turn; step() takes the turn's choices and
/// runs to the next turn or the end. A decision event (agents idle) has one or more turns under
/// the DecisionRule (NodeDecisions); between events the simulator moves every agent. Each row of
/// a turn (an agent) observes n x F node features (ObservationBuilder), all rows in one
/// contiguous block; its answer is a valid node or -1 (wait, or keep its target).
///
/// Transitions (EnvTransition, reported by closed() after each reset() and step(), in closing
/// order): agent i's opens when it chooses a node and closes
/// - under the sequential rule, when it is asked again: at the start of its next turn, before it
///   chooses, with that turn's observation as s' (so a learner can learn from it first);
/// - under the joint and team rules, when it chooses another node than the one it chose last
///   (an agent that keeps its node continues its transition);
/// - as terminated, with the terminal bonus, as soon as every node counts explored;
/// - as truncated when the episode ends otherwise.
/// Once every node counts explored there are no more turns: the clean-up rule plays the episode
/// to its end (coverage target or a cap) within the same call, so done() follows.
///
/// The state is the simulation plus value-type pieces (node tracking, observation caches, the
/// reward's progress), nothing per episode that holds on to memory elsewhere; the maps are
/// shared. Deterministic: the environment draws no random numbers. Not thread-safe: one per
/// episode stream.
class Environment {
 public:
  /// Validates the config.
  explicit Environment(const EnvConfig& config);

  /// Starts an episode of `num_agents` agents at `start` on `map` and runs it to its first turn
  /// (or its end). Throws PlanningError when the map has no region graph or one of another size,
  /// or the start is not a free cell (sim::Simulation), ConfigError for num_agents < 1.
  void reset(const EnvMap& map, int num_agents, Cell start);
  /// As above from a start drawn uniformly from start_cells(map) with Rng(seed) (the Gymnasium
  /// form, reset(map, team size, seed)). Throws PlanningError when the map has no start cell.
  void reset(const EnvMap& map, int num_agents, std::uint64_t seed);
  /// Takes the current turn's choices, per row of turn() a node it allows or -1, and runs to the
  /// next turn or the end. Throws PlanningError naming the agent for a choice the turn does not
  /// allow. Precondition: !done(). `shared`: rows of a joint or team turn may choose the same
  /// node, as the simulator takes a planner's answer (the rollout planner may send two agents
  /// to one node); a learning policy's joint action keeps them distinct.
  void step(std::span<const int> choices, bool shared = false);

  /// Shows every cell an agent enters to `watcher` too (its should_replan is asked, its answer
  /// ignored): a teacher planner acting in the environment keeps its own node state up to date
  /// this way, as the simulator would keep it. Null for none; it must outlive the episodes.
  void set_watcher(sim::Controller* watcher) { watcher_ = watcher; }

  /// No turn is left: the episode has ended (then result() holds its outcome).
  bool done() const { return done_; }
  /// The current turn. Precondition: !done().
  const Turn& turn() const { return decisions_.turn(); }
  /// The current turn's observations: rows x n x F floats, row-major (row r = turn().agents[r]),
  /// the layout of a C-contiguous array of that shape. Precondition: !done().
  std::span<const float> observations() const { return observations_; }
  /// Row r's observation, n x F floats.
  std::span<const float> observation(int row) const;
  /// The transitions that closed during the last reset() or step(), in closing order.
  std::span<const EnvTransition> closed() const { return closed_; }

  const EnvConfig& config() const { return config_; }
  const EnvMap& map() const { return map_; }
  /// The simulator's state (for classical planners, which act on a sim::World, and viewers).
  /// Precondition: reset() was called.
  const sim::World& world() const { return simulation_->world(); }
  const plan::NodeTracker& tracker() const { return decisions_.tracker(); }
  int num_agents() const { return num_agents_; }
  /// Region-graph nodes n (the actions).
  int num_nodes() const { return decisions_.tracker().num_nodes(); }
  /// Features per node F.
  int feature_count() const { return builder_.width(); }
  /// The map's distance unit (mean region-graph edge length, cells) and cell unit (mean segment
  /// size, cells), the reward's units.
  double distance_unit() const { return distance_unit_; }
  double cell_unit() const { return cell_unit_; }
  /// The episode's outcome (distances, coverage, status, decision log). Precondition: done().
  const sim::EpisodeResult& result() const { return result_; }

 private:
  struct Open {
    bool active = false;
    int action = 0;
    double time = 0.0;
    Progress progress;
    std::vector<float> observation;
  };
  class Observer;

  /// Runs decision events and the simulation until a turn needs the caller, or the end.
  void advance();
  /// Prepares the current turn (its observations; sequential: closes the asked agent's
  /// transition). False when the event has no turn left.
  bool prepare_turn();
  /// After an agent entered a cell: node state, credit, progress, the all-explored moment.
  bool on_agent_step(const sim::World& world, int agent);
  /// At every decision event and agent step: credit and the progress rewards are measured to.
  void observe(const sim::World& world);
  void report_all_explored(const sim::World& world);
  Progress progress_of(int agent) const;
  Progress current_progress(const sim::World& world, int agent) const;
  void open(const sim::World& world, int agent, int row, int action);
  void close(int agent, double time, int row, bool terminated, bool truncated, double bonus);

  EnvConfig config_;
  EnvMap map_;
  int num_agents_ = 0;
  double distance_unit_ = 1.0;
  double cell_unit_ = 1.0;
  NodeDecisions decisions_;
  ObservationBuilder builder_;
  DetectionCredit credit_;
  RewardFunction reward_;
  std::optional<sim::Simulation> simulation_;
  sim::Controller* watcher_ = nullptr;
  bool done_ = true;
  bool all_explored_reported_ = false;
  std::vector<sim::Assignment> assignments_;  ///< the current event's, applied when it is done
  std::vector<float> observations_;
  std::vector<Open> open_;
  // The progress at the last observe(): what transitions closing now are measured to.
  std::vector<double> last_distance_;
  double last_detected_ = 0.0;
  double last_time_ = 0.0;
  std::vector<EnvTransition> closed_;
  sim::EpisodeResult result_;
};

}  // namespace magex::env
