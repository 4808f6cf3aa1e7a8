// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/episode.hpp"

namespace magex::viz {

/// Where an agent is at a moment of an episode.
struct AgentPose {
  Point position;          ///< cell units: cell (x, y) has its centre at (x, y)
  Cell cell;               ///< the last cell the agent entered at or before the moment
  bool is_moving = false;  ///< between two cells
};

/// A target shown for an agent from `from` until (not including) `until`: from its decision to
/// the moment the agent enters it or gets another target, whichever comes first (+infinity when
/// neither happens).
struct TargetSpan {
  double from = 0.0;
  double until = 0.0;
  Cell cell;
};

/// An episode as a function of time, for pictures that show any moment of it (the animated
/// viewer and GIF): each agent's pose, path so far, distance and target, and the team's coverage.
///
/// Motion follows FORMATS.md: an agent moves at one cell per unit of time, so the step into an
/// entered cell c_j at t_j began at t_j - |c_j - c_{j-1}| (1 or sqrt 2); before that moment the
/// agent waited in c_{j-1} (it was idle). Between the step's start and t_j it is on the straight
/// segment between the two centres. After its last entered cell it stays there: the trace holds
/// no cell for a step still in progress when the episode ends, whose walked part is counted in
/// distance() (from the result's final agent_distance) but not drawn. The viewer page
/// (html_view.hpp) implements the same rules in JavaScript; its browser test compares the two.
class EpisodeTimeline {
 public:
  /// Reads the trace (any order; each agent's entries are sorted by time, ties kept in order),
  /// the decision log, the final distances and first-detection times of `episode` (either may be
  /// empty, then distance() has no tail and coverage() is 0). Throws ConfigError when an agent is
  /// outside [0, num_agents), an agent has no entry at t = 0, a cell is off the map or two
  /// consecutive cells of an agent are not 8-neighbours, or first_detected does not have one
  /// entry per map cell.
  EpisodeTimeline(const map::GridMap& map, const sim::EpisodeResult& episode, int num_agents);

  int num_agents() const { return static_cast<int>(paths_.size()); }
  /// The episode's end time (the result's end_time, or the last entry when it is smaller).
  double end_time() const { return end_time_; }

  /// Agent `agent`'s entered cells in time order (t = 0 first).
  std::span<const sim::TraceEntry> path(int agent) const;
  /// How many of path(agent) were entered at or before t.
  std::size_t entered_count(int agent, double t) const;
  /// Where the agent is at time t (t < 0 is the start).
  AgentPose pose(int agent, double t) const;
  /// Distance the agent has travelled by time t, including the walked part of a step.
  double distance(int agent, double t) const;
  /// The agent's target at time t, if one is shown (see TargetSpan).
  std::optional<Cell> target(int agent, double t) const;
  /// Every target span of the agent, in decision order.
  std::span<const TargetSpan> targets(int agent) const;
  /// Share of the map's free cells detected at or before time t.
  double coverage(double t) const;

 private:
  struct Path {
    std::vector<sim::TraceEntry> entries;
    std::vector<double> walked;  // distance at each entry
    double tail = 0.0;           // walked part of a step in progress at the end
    std::vector<TargetSpan> targets;
  };
  const Path& at(int agent) const;
  // The moment the step into entries[j] began (j >= 1).
  static double step_start(const Path& p, std::size_t j);

  std::vector<Path> paths_;
  std::vector<double> detection_times_;  // finite first-detection times of free cells, sorted
  std::size_t free_cells_ = 0;
  double end_time_ = 0.0;
};

}  // namespace magex::viz
