// SPDX-License-Identifier: MIT
#include "magex/plan/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <utility>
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

namespace magex::plan {
namespace {

// Dijkstra from every cell of `sources` at once under the motion rule (MotionGrid's legal
// moves), distances per padded cell.
std::vector<double> multi_source_distances(const map::MotionGrid& grid,
                                           const std::vector<std::uint32_t>& sources) {
  std::vector<double> dist(grid.padded_size(), map::kUnreachable);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::uint32_t p : sources) {
    dist[p] = 0.0;
    queue.emplace(0.0, p);
  }
  while (!queue.empty()) {
    const auto [d, p] = queue.top();
    queue.pop();
    if (d > dist[p])
      continue;
    const std::uint8_t moves = grid.moves(p);
    for (int k = 0; k < 8; ++k) {
      if ((moves & (1u << k)) == 0)
        continue;
      const auto q = static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + grid.offset(k));
      const double nd = d + (k < 4 ? 1.0 : map::kSqrt2);
      if (nd < dist[q]) {
        dist[q] = nd;
        queue.emplace(nd, q);
      }
    }
  }
  return dist;
}

// The least D(S(a_1)) + sum d(S(a_i), S(a_{i+1})) over sequences of `length` distinct indices
// of [0, K): depth-first with pruning against the best found.
struct SequenceSearch {
  const std::vector<double>* first;    // D(S(j))
  const std::vector<double>* between;  // K x K
  int count = 0;
  int length = 0;
  double best = map::kUnreachable;
  std::vector<char> used;
  void run(int last, int depth, double cost) {
    if (cost >= best)
      return;
    if (depth == length) {
      best = cost;
      return;
    }
    for (int j = 0; j < count; ++j) {
      if (used[static_cast<std::size_t>(j)])
        continue;
      const double step =
          depth == 0 ? (*first)[static_cast<std::size_t>(j)]
                     : (*between)[static_cast<std::size_t>(last) * static_cast<std::size_t>(count) +
                                  static_cast<std::size_t>(j)];
      used[static_cast<std::size_t>(j)] = 1;
      run(j, depth + 1, cost + step);
      used[static_cast<std::size_t>(j)] = 0;
    }
  }
};

double sequences(int cells, int length) {
  double s = 1.0;
  for (int i = 0; i < length; ++i)
    s *= static_cast<double>(cells - i);
  return s;
}

}  // namespace

TeamBound team_makespan_lower_bound(const sim::MapContext& context, Cell start, int num_agents,
                                    double coverage_target, int max_cells, double max_sequences) {
  if (num_agents < 1)
    throw ConfigError("num_agents", std::to_string(num_agents), "must be >= 1");
  TeamBound out;
  out.single = makespan_lower_bound(context, start, coverage_target);
  out.bound = out.single;
  if (coverage_target < 1.0)
    return out;
  const map::GridMap& map = context.map();
  const map::MotionGrid& grid = context.motion();
  const std::shared_ptr<const map::DistanceField> from_start = context.distances()->field(start);
  std::vector<std::uint32_t> reachable;
  for (std::size_t c = 0; c < map.size(); ++c) {
    if (from_start->distance(c) < map::kUnreachable)
      reachable.push_back(static_cast<std::uint32_t>(c));
  }
  // How many cells the largest k needs.
  int largest_k = 0;
  for (int k = 1;; ++k) {
    const double cells = static_cast<double>(k) * num_agents + 1.0;
    if (cells > static_cast<double>(reachable.size()) || cells > max_cells ||
        sequences(static_cast<int>(cells), k + 1) > max_sequences)
      break;
    largest_k = k;
  }
  if (largest_k == 0)
    return out;
  const int cells = largest_k * num_agents + 1;
  // LB(c): the least start distance of a cell seeing c (as makespan_lower_bound).
  std::vector<double> lb(map.size(), map::kUnreachable);
  for (std::uint32_t p : reachable) {
    const double d = from_start->distance(p);
    context.for_each_visible(p, [&](std::size_t c) { lb[c] = std::min(lb[c], d); });
  }
  // Greedy farthest-apart cells by path distance, from the cell with the largest LB (ties: the
  // first in row-major order); any choice gives a valid bound, spread-out ones a larger one.
  std::vector<std::uint32_t> chosen;
  std::vector<double> nearest_chosen(map.size(), map::kUnreachable);
  std::uint32_t next = reachable.front();
  for (std::uint32_t c : reachable) {
    if (lb[c] > lb[next])
      next = c;
  }
  while (static_cast<int>(chosen.size()) < cells) {
    chosen.push_back(next);
    const std::shared_ptr<const map::DistanceField> f = context.distances()->field(map.cell(next));
    std::uint32_t far = next;
    double far_d = -1.0;
    for (std::uint32_t c : reachable) {
      nearest_chosen[c] = std::min(nearest_chosen[c], f->distance(c));
      if (nearest_chosen[c] > far_d) {
        far_d = nearest_chosen[c];
        far = c;
      }
    }
    if (far_d <= 0.0)
      break;  // every reachable cell is chosen
    next = far;
  }
  const int count = static_cast<int>(chosen.size());
  // Seeing sets, on the padded grid.
  std::vector<std::int32_t> slot(map.size(), -1);
  for (int j = 0; j < count; ++j)
    slot[chosen[static_cast<std::size_t>(j)]] = j;
  std::vector<std::vector<std::uint32_t>> seeing(static_cast<std::size_t>(count));
  std::vector<double> first(static_cast<std::size_t>(count), map::kUnreachable);
  for (std::uint32_t p : reachable) {
    context.for_each_visible(p, [&](std::size_t c) {
      const std::int32_t j = slot[c];
      if (j >= 0) {
        seeing[static_cast<std::size_t>(j)].push_back(grid.padded(p));
        first[static_cast<std::size_t>(j)] =
            std::min(first[static_cast<std::size_t>(j)], from_start->distance(p));
      }
    });
  }
  std::vector<double> between(static_cast<std::size_t>(count) * static_cast<std::size_t>(count),
                              0.0);
  for (int j = 0; j < count; ++j) {
    const std::vector<double> dist =
        multi_source_distances(grid, seeing[static_cast<std::size_t>(j)]);
    for (int l = 0; l < count; ++l) {
      double d = map::kUnreachable;
      for (std::uint32_t p : seeing[static_cast<std::size_t>(l)])
        d = std::min(d, dist[p]);
      between[static_cast<std::size_t>(j) * static_cast<std::size_t>(count) +
              static_cast<std::size_t>(l)] = d;
    }
  }
  for (int k = 1; k <= largest_k; ++k) {
    const int used_cells = std::min(k * num_agents + 1, count);
    if (used_cells < k + 1 || used_cells < k * num_agents + 1)
      break;
    // The first used_cells chosen cells, with their set distances.
    std::vector<double> sub(static_cast<std::size_t>(used_cells) *
                            static_cast<std::size_t>(used_cells));
    for (int a = 0; a < used_cells; ++a) {
      for (int b = 0; b < used_cells; ++b) {
        sub[static_cast<std::size_t>(a) * static_cast<std::size_t>(used_cells) +
            static_cast<std::size_t>(b)] =
            between[static_cast<std::size_t>(a) * static_cast<std::size_t>(count) +
                    static_cast<std::size_t>(b)];
      }
    }
    SequenceSearch search;
    search.first = &first;
    search.between = &sub;
    search.count = used_cells;
    search.length = k + 1;
    search.used.assign(static_cast<std::size_t>(used_cells), 0);
    search.run(-1, 0, 0.0);
    out.largest_k = k;
    if (search.best < map::kUnreachable && search.best > out.bound) {
      out.bound = search.best;
      out.best_k = k;
    }
  }
  return out;
}

}  // namespace magex::plan
