// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "magex/core/cell.hpp"
#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/map_context.hpp"

namespace magex::exp {

/// A working map with everything trials on it share read-only: its region graph and the lidar.
struct PreparedMap {
  std::string name;
  map::GridMap map;
  seg::RegionGraph graph;
  std::shared_ptr<const sim::Lidar> lidar;
  /// What the map fixes for every episode on it (visible sets, components, distance fields with
  /// every region centre's kept), for the lidar above; shared by every trial and thread.
  std::shared_ptr<const sim::MapContext> context;
  double segmentation_s = 0.0;  ///< time spent segmenting and building the graph
  double context_s = 0.0;       ///< time spent building the context
};

/// The planner registry with every module's planners in it (the learned ones included).
plan::PlannerRegistry& planner_registry();

/// Loads, segments and builds the region graph of a map. With `start`, the working map keeps the
/// free component of that cell (load_map's checks: PlanningError for a start off the map or in a
/// wall), else the largest.
PreparedMap prepare(const MapSource& source, const SegmentationSettings& segmentation,
                    int sensor_range_cells, std::optional<Cell> start = std::nullopt);

/// The outcome of one trial: the episode and the status of the planner at its end.
struct TrialOutcome {
  sim::EpisodeResult episode;
  Cell start;
  /// The rule the planner acted under: the options', or a learned planner's model file's.
  plan::ExploredRule explored_rule = plan::ExploredRule::kSegmentDetected;
};

/// A trials.csv row for a finished episode: the identity fields, then mean distance, makespan,
/// coverage, decisions and status from the result (lower bound and wall time are left to the
/// caller).
TrialRow make_trial_row(const std::string& map_name, const std::string& planner, int agents,
                        int trial, std::uint64_t seed, Cell start,
                        const sim::EpisodeResult& result, plan::ExploredRule explored_rule);

/// Runs one trial: `planner_name` (from the registry) with `agents` agents from `start`.
TrialOutcome run_trial(const PreparedMap& prepared, const std::string& planner_name,
                       const plan::PlannerConfig& planner_config, const sim::SimConfig& sim_config,
                       Cell start, int agents, std::uint64_t trial_seed);

}  // namespace magex::exp
