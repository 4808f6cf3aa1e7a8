// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/core/params.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/map_context.hpp"
#include "magex/sim/sim_config.hpp"
#include "magex/sim/world.hpp"

namespace magex::plan {

/// When a region-graph node counts as explored; one rule shared by every graph planner (and
/// MAG-DQN), written into every result.
enum class ExploredRule {
  kCentreVisited,    ///< an agent has entered the node's centre cell
  kSegmentDetected,  ///< the centre was visited, or >= explored_fraction of its cells detected
  kCellsDetected,    ///< >= explored_fraction of its cells detected, whoever entered the centre
                     ///< (for GraphTarget::kFrontier and kView: a centre that misses cells behind
                     ///< furniture leaves its node targetable)
};
/// "centre", "segment" or "cells".
std::string to_string(ExploredRule rule);
/// Parses "centre", "segment" or "cells"; throws ConfigError otherwise.
ExploredRule parse_explored_rule(const std::string& text);

/// What a graph planner's agent heads for once it is assigned a region-graph node; one rule for
/// every graph planner (graph-frontier, hungarian, mtsp, and rollout over them).
enum class GraphTarget {
  kCentre,    ///< the node's centre cell (Luo et al. 2019; the default)
  kFrontier,  ///< the region's nearest undetected reachable cell from the agent, retargeted when
              ///< seen
  kView,      ///< the region's cell that sees the most undetected cells per unit of path distance
              ///< from the agent (ViewGain), retargeted when it sees none any more
};
/// "centre", "frontier" or "view".
std::string to_string(GraphTarget target);
/// Parses "centre", "frontier" or "view"; throws ConfigError otherwise.
GraphTarget parse_graph_target(const std::string& text);

/// Under GraphTarget::kFrontier and kView, which event re-decides an agent's node.
enum class GraphRedecide {
  kSeen,      ///< a new decision whenever the agent's target cell is seen (under kView: sees no
              ///< undetected cell any more; the default)
  kExplored,  ///< the agent keeps its region (next nearest undetected cell) until it is explored
};
/// "seen" or "explored".
std::string to_string(GraphRedecide redecide);
/// Parses "seen" or "explored"; throws ConfigError otherwise.
GraphRedecide parse_graph_redecide(const std::string& text);

/// Settings of the planners; each planner reads the fields it needs.
struct PlannerConfig {
  ExploredRule explored_rule = ExploredRule::kSegmentDetected;
  /// Set when explored_rule was given (by the option table): a learned planner whose model file
  /// records the cells rule follows it where it was not given and refuses another rule given.
  bool explored_rule_given = false;
  double explored_fraction = 1.0;  ///< (0, 1], for kSegmentDetected
  double frontier_beta = 1.0;      ///< Burgard's trade-off of utility against normalised cost, >= 0
  double frontier_discount_radius_cells =
      10.0;                    ///< utility reduction radius around chosen targets, > 0
  int mtsp_iterations = 2000;  ///< local-search move attempts per replanning, >= 0
  /// mtsp: start each search from the previous event's routes (nodes no longer in the instance
  /// dropped, new ones inserted) instead of a fresh construction; off by default.
  bool mtsp_warm_start = false;
  /// hungarian: at each decision event re-solve for every agent (busy ones may be retargeted)
  /// over every unexplored node, the paper's "in each step" read literally (the default); false
  /// assigns only the idle agents to the nodes no busy agent targets, which in continuous time
  /// makes it equal to graph-frontier.
  bool hungarian_reassign_all = true;
  std::string model_path;  ///< learned planners: the model file
  GraphTarget graph_target = GraphTarget::kCentre;      ///< graph planners: what a target is
  GraphRedecide graph_redecide = GraphRedecide::kSeen;  ///< graph planners under kFrontier
  /// Set when graph_target / graph_redecide were given (by the option table: the command line, a
  /// config file, Python). A learned planner follows its model file's semantics where they were
  /// not given, and refuses a model trained under other ones where they were.
  bool graph_target_given = false;
  bool graph_redecide_given = false;
  std::string rollout_base = "hungarian";  ///< rollout: the base planner's registered name
  int rollout_candidates = 2;              ///< rollout: next-best nodes tried per agent, >= 0
  bool rollout_stop = false;               ///< rollout: also try "this agent stops here"
  double rollout_makespan_weight = 0.0;    ///< rollout: cost = mean distance + w makespan, >= 0
  /// Throws ConfigError naming the field when out of range (planner_params()).
  void validate() const;
  /// The part of validate() that a planner or the learning environment also checks at reset,
  /// where a config can arrive without validate() (a model file's semantics): the cells explored
  /// rule needs frontier or view targets. Throws ConfigError.
  void check_semantics() const;
};

/// The planners' option table. Each row names the planners that read it (Spec::readers; empty:
/// every planner), so that a command offers only the options its planners read and eval reports
/// an option that none of the chosen planners reads (docs/cli.md).
const params::Table<PlannerConfig>& planner_params();

/// What a planner is given at the start of an episode.
struct Problem {
  const map::GridMap* map = nullptr;        ///< the working map; outlives the episode
  const seg::RegionGraph* graph = nullptr;  ///< null for planners that don't need it
  Cell start;
  int num_agents = 1;
  std::uint64_t seed = 0;  ///< the trial's own stream, for stochastic planners
  /// The episode's simulator settings and (optionally) its map context, for planners that
  /// simulate the episode themselves (rollout); without a context, MapContext::shared is used.
  sim::SimConfig sim;
  std::shared_ptr<const sim::MapContext> context;
};

/// What a planner needs and is.
struct Capabilities {
  bool needs_region_graph = false;
  bool stochastic = false;
  bool learned = false;
};

enum class PlanStatus {
  kOk,          ///< assignments made (possibly none for some agents)
  kNoFrontier,  ///< nothing left to target; the agents asked stop
  kTimeout,
};

/// A planner's answer: a status (true when kOk) and the targets it hands out.
struct PlanResult {
  PlanStatus status = PlanStatus::kOk;
  std::vector<sim::Assignment> assignments;
  explicit operator bool() const { return status == PlanStatus::kOk; }
};

/// A multi-agent exploration planner: decides targets for idle agents. Small, non-copyable
/// (copies are made with clone()); implementations cite their source in the class comment. Not
/// thread-safe: one per trial.
class Planner {
 public:
  Planner() = default;
  virtual ~Planner() = default;

  /// A copy with all its per-episode state, which plans on a copy of the World it was planning
  /// on (a rollout from a copied sim::Simulation); shares what is immutable (the map, the graph,
  /// a model). Null for a planner that cannot be copied (the default).
  virtual std::unique_ptr<Planner> clone() const { return nullptr; }

  virtual std::string name() const = 0;
  virtual Capabilities capabilities() const = 0;
  /// Starts an episode. Throws PlanningError when the problem doesn't fit the planner (no graph
  /// for a graph planner, a model for another graph).
  virtual void reset(const Problem& problem) = 0;
  /// Targets for the idle agents (busy agents may be retargeted). Called at time 0 and whenever
  /// agents are idle.
  virtual PlanResult plan(const sim::World& world, std::span<const int> idle_agents) = 0;
  /// Called after an agent entered a cell (the place to track visited centres); true makes the
  /// agent idle so that it is planned for again.
  virtual bool on_agent_step(const sim::World& /*world*/, int /*agent*/) { return false; }
  /// The explored rule it acts under when that is not the options' (a learned planner following
  /// its model file's rule); empty: the options' rule. What trials.csv records.
  virtual std::optional<ExploredRule> acting_explored_rule() const { return std::nullopt; }

 protected:
  /// For clone() in implementations.
  Planner(const Planner&) = default;
  Planner& operator=(const Planner&) = default;
};

/// Adapts a Planner to the simulator's Controller interface.
class PlannerController final : public sim::Controller {
 public:
  explicit PlannerController(Planner& planner) : planner_(&planner) {}
  void decide(const sim::World& world, std::span<const int> idle_agents,
              std::vector<sim::Assignment>& out) override;
  bool should_replan(const sim::World& world, int agent) override;
  PlanStatus last_status() const { return last_status_; }

 private:
  Planner* planner_;
  PlanStatus last_status_ = PlanStatus::kOk;
};

/// Makes a planner from its config.
using PlannerFactory = std::function<std::unique_ptr<Planner>(const PlannerConfig&)>;

/// The planners known by name. Built-in planners are registered on first use; other modules
/// (learn) add theirs with add(). Thread-safe.
class PlannerRegistry {
 public:
  static PlannerRegistry& instance();
  /// Registers a factory; replaces one of the same name.
  void add(const std::string& name, const std::string& description, PlannerFactory factory);
  /// Removes a planner; false when the name is not registered.
  bool remove(const std::string& name);
  /// Creates a planner; throws ConfigError "unknown planner 'x'; known: a, b" for unknown names.
  std::unique_ptr<Planner> create(const std::string& name, const PlannerConfig& config) const;
  bool contains(const std::string& name) const;
  /// Known names, sorted.
  std::vector<std::string> names() const;
  std::string description(const std::string& name) const;

 private:
  PlannerRegistry();
  struct Entry {
    std::string description;
    PlannerFactory factory;
  };
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, Entry>> entries_;
};

}  // namespace magex::plan
