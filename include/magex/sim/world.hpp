// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/map_context.hpp"
#include "magex/sim/sim_config.hpp"

namespace magex::sim {

/// One agent's state during an episode.
struct AgentState {
  Cell position;                ///< the cell the agent is in (the last cell it entered)
  std::optional<Cell> target;   ///< the cell it heads for; empty when idle
  std::vector<Cell> path;       ///< cells still to enter, in order, ending at the target
  std::size_t path_next = 0;    ///< index in `path` of the next cell to enter
  double distance = 0.0;        ///< distance travelled so far (cells; diagonal sqrt 2)
  double next_time = 0.0;       ///< time at which it enters path[path_next], when moving
  bool is_moving() const { return target.has_value() && path_next < path.size(); }
  /// Where a new plan starts: the cell it enters next when moving (a step is never cut short),
  /// else the cell it is in.
  Cell planning_cell() const { return is_moving() ? path[path_next] : position; }
};

/// The state of an exploration episode: the map, the agents, what has been detected and when.
/// Owned by `Simulation`; controllers see it read-only. What the map fixes (visibility, motion
/// components, distance fields) comes from a shared MapContext, so a World is cheap to copy
/// (a copy shares the context and the cached fields, and owns the detected state).
class World {
 public:
  /// A world on `map`, which (with `lidar`) must outlive it; its context is
  /// MapContext::shared(map, lidar.range_cells()).
  World(const map::GridMap& map, const Lidar& lidar, Cell start, int num_agents);
  /// A world on the context's map and lidar.
  World(std::shared_ptr<const MapContext> context, Cell start, int num_agents);

  const map::GridMap& map() const { return *map_; }
  const Lidar& lidar() const { return *lidar_; }
  const MapContext& context() const { return *context_; }
  const std::shared_ptr<const MapContext>& shared_context() const { return context_; }
  int num_agents() const { return static_cast<int>(agents_.size()); }
  const AgentState& agent(int i) const { return agents_[static_cast<std::size_t>(i)]; }
  std::span<const AgentState> agents() const { return agents_; }
  Cell start() const { return start_; }
  /// Current simulation time (cells travelled by a moving agent).
  double time() const { return time_; }

  bool is_detected(Cell c) const { return first_detected_[map_->index(c)] <= time_; }
  bool is_detected(std::size_t index) const { return (detected_[index] & kDetected) != 0; }
  std::size_t detected_count() const { return detected_count_; }
  std::size_t free_count() const { return free_count_; }
  /// True for the cells coverage counts: free cells in the start's motion component. Free cells
  /// elsewhere are never marked detected.
  bool is_reachable(std::size_t index) const {
    return context_->component(index) == start_component_;
  }
  /// Detected share of reachable free cells, in [0, 1].
  double coverage() const {
    return free_count_ == 0 ? 1.0
                            : static_cast<double>(detected_count_) / static_cast<double>(free_count_);
  }
  /// Time each cell was first detected; +infinity while undetected (and for obstacles).
  const std::vector<double>& first_detected() const { return first_detected_; }
  /// Every detected cell's index in the order the cells were detected: consumers keep a cursor
  /// into it and read only what is new (incremental frontiers, per-region counts).
  std::span<const std::uint32_t> detection_log() const { return detection_log_; }
  /// Detected cells as bytes on the map's padded layout (MotionGrid::padded; 1 detected, 0 not,
  /// the border 0), for searches that test detection per cell.
  std::span<const std::uint8_t> padded_detected() const { return padded_detected_; }
  /// Path distances on this map, cached by source cell in front of the map's shared
  /// DistanceStore. Not thread-safe (one World per trial).
  map::DistanceCache& distances() const { return distances_; }

  // Mutation, used by Simulation only (and by tests and benchmarks that set up a situation).
  AgentState& mutable_agent(int i) { return agents_[static_cast<std::size_t>(i)]; }
  void set_time(double t) { time_ = t; }
  /// Senses from cell p at the current time; returns the number of newly detected cells.
  /// Costs nothing once every cell visible from p is detected (after the first sensing there).
  std::size_t sense_from(Cell p);

 private:
  static constexpr std::uint8_t kDetected = 1;
  static constexpr std::uint8_t kSensed = 2;  // sensed from here: all it sees is detected

  void initialise(Cell start, int num_agents);

  const map::GridMap* map_;
  const Lidar* lidar_;
  std::shared_ptr<const MapContext> context_;
  Cell start_;
  std::int32_t start_component_ = -1;
  double time_ = 0.0;
  std::vector<AgentState> agents_;
  std::vector<std::uint8_t> detected_;
  std::vector<double> first_detected_;
  std::vector<std::uint8_t> padded_detected_;
  std::vector<std::uint32_t> detection_log_;
  std::size_t detected_count_ = 0;
  std::size_t free_count_ = 0;
  mutable map::DistanceCache distances_;
};

}  // namespace magex::sim
