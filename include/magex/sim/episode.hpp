// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/map_context.hpp"
#include "magex/sim/sim_config.hpp"
#include "magex/sim/world.hpp"

namespace magex::sim {

/// A target handed to an agent by a controller.
struct Assignment {
  int agent = 0;
  Cell target;
};

/// Chooses agents' targets during an episode. The simulator knows nothing of planners: the plan
/// and learn modules adapt their planners to this interface. Non-copyable.
class Controller {
 public:
  Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;
  virtual ~Controller() = default;

  /// Called at time 0 and at every event after which some agents are idle (they reached their
  /// target, or should_replan said so). Append one assignment per idle agent that should move;
  /// an idle agent left out stops (adds no distance) until it is asked again at a later event.
  /// Busy agents may be retargeted too. Targets must be free cells reachable from the agent.
  virtual void decide(const World& world, std::span<const int> idle_agents,
                      std::vector<Assignment>& out) = 0;
  /// Called after `agent` entered a cell; true makes it idle now so it is asked again.
  virtual bool should_replan(const World& /*world*/, int /*agent*/) { return false; }
  /// Called once when the episode ends.
  virtual void on_episode_end(const World& /*world*/) {}
};

/// How an episode ended.
enum class EpisodeStatus {
  kCovered,  ///< coverage reached the target
  kStepCap,  ///< the step or decision cap was hit first
  kStalled,  ///< every agent was idle and the controller gave none a target
};
/// "ok", "step_cap" or "stalled" (the trials.csv status words).
std::string to_string(EpisodeStatus status);

/// A cell entered by an agent at time t (t = 0 for the start cell).
struct TraceEntry {
  int agent = 0;
  double t = 0.0;
  Cell cell;
};

/// A target chosen for an agent at time t.
struct DecisionRecord {
  double t = 0.0;
  int agent = 0;
  Cell target;
};

/// The outcome of an episode.
struct EpisodeResult {
  EpisodeStatus status = EpisodeStatus::kStalled;
  double end_time = 0.0;
  /// Distance each agent travelled until the end time; a step in progress at the end counts for
  /// the part already walked (every agent moves at one cell per unit of time).
  std::vector<double> agent_distance;
  double mean_distance = 0.0;  ///< mean of agent_distance (the paper's metric)
  double makespan = 0.0;       ///< largest of agent_distance
  double coverage = 0.0;       ///< detected / reachable free cells at the end
  std::int64_t steps = 0;      ///< cells entered, all agents together
  std::int64_t decisions = 0;  ///< targets handed out
  std::vector<TraceEntry> trace;           ///< every entered cell, per agent in time order
  std::vector<DecisionRecord> decision_log;
  std::vector<double> first_detected;      ///< per cell index; +infinity if never detected
};

/// Runs one episode: `num_agents` agents start together at `start` and move simultaneously along
/// shortest grid paths to the targets the controller picks, sensing at every cell they enter,
/// until coverage reaches the target or a cap is hit. Steps are processed in time order, ties by
/// agent index. Throws PlanningError when the start is off the map or not free, ConfigError for a
/// bad config or num_agents < 1.
EpisodeResult run_episode(const map::GridMap& map, Cell start, int num_agents,
                          Controller& controller, const SimConfig& config);
/// The same on a prebuilt map context (Simulation's context constructor).
EpisodeResult run_episode(std::shared_ptr<const MapContext> context, Cell start, int num_agents,
                          Controller& controller, const SimConfig& config);

}  // namespace magex::sim
