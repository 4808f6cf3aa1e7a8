// SPDX-License-Identifier: MIT
#include "magex/plan/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/distance_field.hpp"

namespace magex::plan {

// Why this is a lower bound on the makespan (largest agent distance) of any team and planner:
// a cell c is detected only when some agent stands on a cell p that sees c (at time 0 on the
// start, later on each entered cell). That agent has walked at least D(p), the shortest motion
// path from the start, to get there, and distance never decreases. So whichever agent detects c
// has travelled at least LB(c) = min over p seeing c of D(p) by the end, and the makespan is at
// least LB(c) for every detected cell. The episode ends once k = the least count with
// k / reachable >= coverage_target cells are detected (the simulator's rule), so the makespan is
// at least the k-th smallest LB; with a target of 1 that is the largest LB. Also a bound on the
// end time, which is never below the makespan.
double makespan_lower_bound(const map::GridMap& map, const sim::Lidar& lidar, Cell start,
                            double coverage_target) {
  if (!map.is_free(start)) {
    throw PlanningError("lower bound: start (" + std::to_string(start.x) + ", " +
                        std::to_string(start.y) + ") is off the map or inside an obstacle");
  }
  return makespan_lower_bound(*sim::MapContext::shared(map, lidar.range_cells()), start,
                              coverage_target);
}

double makespan_lower_bound(const sim::MapContext& context, Cell start, double coverage_target) {
  const map::GridMap& map = context.map();
  if (!map.is_free(start)) {
    throw PlanningError("lower bound: start (" + std::to_string(start.x) + ", " +
                        std::to_string(start.y) + ") is off the map or inside an obstacle");
  }
  if (!(coverage_target > 0.0 && coverage_target <= 1.0)) {
    throw ConfigError("coverage_target", std::to_string(coverage_target), "must be in (0, 1]");
  }
  const std::shared_ptr<const map::DistanceField> field = context.distances()->field(start);
  // Cells off the start's component never count, so the visible sets restricted to a cell's
  // component (the start's, for every reachable cell) are all that matter.
  std::vector<double> lb(map.size(), std::numeric_limits<double>::infinity());
  for (std::size_t p = 0; p < map.size(); ++p) {
    const double d = field->distance(p);
    if (!(d < map::kUnreachable))
      continue;
    context.for_each_visible(p, [&](std::size_t c) {
      if (d < lb[c])
        lb[c] = d;
    });
  }
  std::vector<double> needed;
  for (std::size_t c = 0; c < map.size(); ++c) {
    if (field->distance(c) < map::kUnreachable)
      needed.push_back(lb[c]);  // every reachable cell sees itself
  }
  if (needed.empty())
    return 0.0;
  const double total = static_cast<double>(needed.size());
  // The least k with k / total >= target, computed the way the simulator compares coverage.
  auto k = static_cast<std::size_t>(std::ceil(coverage_target * total));
  k = std::clamp<std::size_t>(k, 1, needed.size());
  while (k > 1 && static_cast<double>(k - 1) / total >= coverage_target)
    --k;
  while (k < needed.size() && static_cast<double>(k) / total < coverage_target)
    ++k;
  std::nth_element(needed.begin(), needed.begin() + static_cast<std::ptrdiff_t>(k - 1),
                   needed.end());
  return needed[k - 1];
}

}  // namespace magex::plan
