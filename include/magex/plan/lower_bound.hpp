// SPDX-License-Identifier: MIT
#pragma once

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/map_context.hpp"

namespace magex::plan {

/// A lower bound on the makespan of any exploration from `start` (any team size): for each free
/// cell c, the shortest path distance from the start to a cell from which c can be sensed; the
/// largest of these over all reachable free cells (those needed for the coverage target: with a
/// target below 1 the bound uses the corresponding quantile). Valid because every cell must be
/// sensed from a cell some agent entered, every agent starts at `start`, and time is distance.
double makespan_lower_bound(const map::GridMap& map, const sim::Lidar& lidar, Cell start,
                            double coverage_target = 1.0);
/// The same from a map context's precomputed visible sets and distance store.
double makespan_lower_bound(const sim::MapContext& context, Cell start,
                            double coverage_target = 1.0);

}  // namespace magex::plan
