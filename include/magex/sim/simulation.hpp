// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/map_context.hpp"
#include "magex/sim/sim_config.hpp"
#include "magex/sim/world.hpp"

namespace magex::sim {

/// An exact time (or distance) a + b sqrt(2): every time in an episode is a sum of straight and
/// diagonal steps, so "the same time" is decided exactly rather than up to rounding.
struct ExactTime {
  std::int64_t straight = 0;
  std::int64_t diagonal = 0;
  double value() const;
};
/// Sign of p - q, computed exactly in integers.
int compare(const ExactTime& p, const ExactTime& q);

/// One episode advanced from decision event to decision event: the stepping form of
/// run_episode (which is a loop over it), for environments, rollouts, bindings and viewers.
///
/// After construction and after every step() the simulation stands at a decision event (some
/// agents are idle and need targets: idle_agents()) or has ended (done()). step() applies the
/// targets chosen at this event and moves every agent, in time order (ties by agent index),
/// until the next event at which an agent is idle, or the end. FORMATS.md's rules hold exactly
/// as in run_episode: the same controller decisions give the same trace and distances.
///
/// Holds a reference to the map, which must outlive it, or shares a MapContext. Copyable: a
/// copy taken at a decision event is an independent episode from that point (rollouts), sharing
/// the map's context and cached distance fields and owning the agents and detected state. Not
/// thread-safe (copies may run on different threads).
class Simulation {
 public:
  /// Starts the episode: `num_agents` agents at `start`, sensing at time 0; every agent is idle.
  /// The map's context is MapContext::shared(map, config.sensor_range_cells). Throws
  /// PlanningError when the start is off the map or not free, ConfigError for a bad config or
  /// num_agents < 1.
  Simulation(const map::GridMap& map, Cell start, int num_agents, const SimConfig& config);
  /// The same on a prebuilt context (a sweep or a trainer builds one per map). Throws
  /// ConfigError too when config.sensor_range_cells differs from the context's range.
  Simulation(std::shared_ptr<const MapContext> context, Cell start, int num_agents,
             const SimConfig& config);
  Simulation(const Simulation&) = default;
  Simulation& operator=(const Simulation&) = default;
  Simulation(Simulation&&) = default;
  Simulation& operator=(Simulation&&) = default;
  ~Simulation();

  /// The episode has ended (covered, capped or stalled); idle_agents() is then empty.
  bool done() const { return done_; }
  /// How it ended; meaningful once done().
  EpisodeStatus status() const { return result_.status; }
  const World& world() const { return world_; }
  const SimConfig& config() const { return config_; }
  /// The agents that need a target at this decision event, in index order: those that reached
  /// their target or were made idle by the observer, and those left idle at earlier events.
  std::span<const int> idle_agents() const { return idle_; }
  /// Targets handed out so far.
  std::int64_t decisions() const { return result_.decisions; }
  /// Cells entered so far, all agents together.
  std::int64_t steps() const { return result_.steps; }

  /// Applies this event's assignments (as Controller::decide writes them: idle agents that
  /// should move, busy agents that are retargeted; an idle agent left out waits) and runs to the
  /// next decision event or the end. `observer`, when given, is asked after every cell an agent
  /// enters, as Controller::should_replan, whether the agent becomes idle there. Throws
  /// PlanningError for a target that is off the map, an obstacle or unreachable, or an agent
  /// index out of range. Precondition: !done().
  void step(std::span<const Assignment> assignments, Controller* observer = nullptr);

  /// The outcome so far (distances up to the current time); the full result once done().
  /// Moves the trace and decision log out: call once, at the end.
  EpisodeResult take_result();

 private:
  // Per-agent bookkeeping the public AgentState does not carry.
  struct Motion {
    ExactTime next;        // when the agent enters path[path_next]
    ExactTime step_start;  // when the step in progress began
    ExactTime walked;      // completed steps
  };

  Motion& motion(int i) { return motion_[static_cast<std::size_t>(i)]; }
  bool is_covered() const { return world_.coverage() >= config_.coverage_target; }
  void record_entry(int agent, Cell cell);
  void start_step(int i);
  void apply(const Assignment& assignment);
  /// Moves agents until an event leaves some agent idle or the episode ends.
  void advance(Controller* observer);
  void finish(EpisodeStatus status);
  void begin();

  const map::GridMap* map_;
  SimConfig config_;
  World world_;
  std::vector<Motion> motion_;
  std::int64_t max_steps_ = 0;
  ExactTime now_;
  bool done_ = false;
  std::vector<int> idle_;
  std::vector<int> batch_;
  EpisodeResult result_;
};

}  // namespace magex::sim
