// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/lidar.hpp"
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
/// Owned by `Episode`; controllers see it read-only. The map and lidar must outlive it.
class World {
 public:
  World(const map::GridMap& map, const Lidar& lidar, Cell start, int num_agents);

  const map::GridMap& map() const { return *map_; }
  const Lidar& lidar() const { return *lidar_; }
  int num_agents() const { return static_cast<int>(agents_.size()); }
  const AgentState& agent(int i) const { return agents_[static_cast<std::size_t>(i)]; }
  std::span<const AgentState> agents() const { return agents_; }
  Cell start() const { return start_; }
  /// Current simulation time (cells travelled by a moving agent).
  double time() const { return time_; }

  bool is_detected(Cell c) const { return first_detected_[map_->index(c)] <= time_; }
  bool is_detected(std::size_t index) const { return detected_[index] != 0; }
  std::size_t detected_count() const { return detected_count_; }
  std::size_t free_count() const { return free_count_; }
  /// True for the cells coverage counts: free cells in the start's motion component. Free cells
  /// elsewhere are never marked detected.
  bool is_reachable(std::size_t index) const { return reachable_[index] != 0; }
  /// Detected share of reachable free cells, in [0, 1].
  double coverage() const {
    return free_count_ == 0 ? 1.0
                            : static_cast<double>(detected_count_) / static_cast<double>(free_count_);
  }
  /// Time each cell was first detected; +infinity while undetected (and for obstacles).
  const std::vector<double>& first_detected() const { return first_detected_; }
  /// Path distances on this map, cached by source cell. Not thread-safe (one World per trial).
  map::DistanceCache& distances() const { return distances_; }

  // Mutation, used by Episode only.
  AgentState& mutable_agent(int i) { return agents_[static_cast<std::size_t>(i)]; }
  void set_time(double t) { time_ = t; }
  /// Senses from cell p at the current time; returns the number of newly detected cells.
  std::size_t sense_from(Cell p);

 private:
  const map::GridMap* map_;
  const Lidar* lidar_;
  Cell start_;
  double time_ = 0.0;
  std::vector<AgentState> agents_;
  std::vector<std::uint8_t> detected_;
  std::vector<std::uint8_t> reachable_;
  std::vector<double> first_detected_;
  std::size_t detected_count_ = 0;
  std::size_t free_count_ = 0;
  mutable map::DistanceCache distances_;
};

}  // namespace magex::sim
