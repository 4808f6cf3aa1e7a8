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

/// A makespan lower bound that knows the team size (coverage target 1): the largest of
/// makespan_lower_bound and, for k = 1, 2, ..., B_k below. Pick K = k n + 1 reachable cells
/// c_1..c_K (n = num_agents; greedy farthest-apart by path distance, starting from the cell
/// seen last at best). Let S(c) be the cells from which c is visible, D(S) the least path
/// distance from the start to a cell of S, and d(S, T) the least path distance between a cell
/// of S and one of T. Then
///   B_k = min over sequences of k + 1 distinct chosen cells (a_1..a_{k+1}) of
///         D(S(a_1)) + sum_i d(S(a_i), S(a_{i+1})).
/// Proof: every chosen cell is detected by the end; credit it to one agent that detected it
/// first. By pigeonhole some agent is credited with at least ceil(K / n) = k + 1 of them; take
/// k + 1 in the order that agent detected them. When it detected a_i it stood on a cell p_i of
/// S(a_i) (sensing happens on entered cells and at the start), having walked from the start
/// through p_1, ..., p_i in that order; so its distance is at least D(p_1) + sum dist(p_i,
/// p_{i+1}) >= D(S(a_1)) + sum d(S(a_i), S(a_{i+1})) >= B_k, and the makespan is at least its
/// distance. k grows while K <= the reachable cells, K <= max_cells and the sequences to search
/// (K! / (K - k - 1)!) are at most max_sequences; the minimum is found by depth-first search with
/// pruning, exactly. With a coverage target below 1 only makespan_lower_bound holds (cells may
/// stay undetected), and it is returned.
struct TeamBound {
  double bound = 0.0;   ///< max(makespan_lower_bound, B_1, B_2, ...)
  double single = 0.0;  ///< makespan_lower_bound alone
  int best_k = 0;       ///< the k whose B_k is the bound; 0 when it is `single`
  int largest_k = 0;    ///< the largest k computed
};
TeamBound team_makespan_lower_bound(const sim::MapContext& context, Cell start, int num_agents,
                                    double coverage_target = 1.0, int max_cells = 40,
                                    double max_sequences = 2e6);

}  // namespace magex::plan
