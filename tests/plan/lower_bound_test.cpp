// SPDX-License-Identifier: MIT
#include "magex/plan/lower_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "magex/core/error.hpp"
#include "magex/sim/lidar.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

TEST(MakespanLowerBound, StraightCorridorNeedsTheWalkToRangeOfTheEnd) {
  const map::GridMap m = map::GridMap::from_ascii("....................\n");  // 20 cells
  const sim::Lidar lidar(3);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{0, 0}), 16.0);  // cell 19 seen from 16
  // From the middle the farther end decides: cell 0 is seen from 3, cell 19 from 16.
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{8, 0}), 8.0);
}

TEST(MakespanLowerBound, SingleAgentNearestPlannerMeetsItInACorridor) {
  const map::GridMap m = map::GridMap::from_ascii("....................\n");
  sim::SimConfig sc;
  sc.sensor_range_cells = 3;
  const sim::EpisodeResult r =
      testutil::run_trial("nearest", PlannerConfig{}, m, nullptr, Cell{0, 0}, 1, 0, sc);
  EXPECT_DOUBLE_EQ(r.makespan, makespan_lower_bound(m, sim::Lidar(3), Cell{0, 0}));
}

TEST(MakespanLowerBound, WallsBlockTheView) {
  // The room right of the wall at x = 3 is hidden from the left side until lines pass the gap in
  // the bottom row; the bound must follow the lines, so compare with the slow reference rule.
  const map::GridMap m = map::GridMap::from_ascii(
      "...#...\n"
      "...#...\n"
      ".......\n");
  const sim::Lidar lidar(10);
  double expected = 0.0;
  const map::DistanceField f(m, Cell{0, 0});
  for (const Cell c : m.free_cells()) {
    double best = map::kUnreachable;
    for (const Cell p : m.free_cells()) {
      if (sim::is_visible(m, p, c, 10))
        best = std::min(best, f.distance(p));
    }
    expected = std::max(expected, best);
  }
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{0, 0}), expected);
  // Without the wall everything is in view from the start.
  const map::GridMap open = map::GridMap::from_ascii(".......\n.......\n.......\n");
  EXPECT_DOUBLE_EQ(makespan_lower_bound(open, lidar, Cell{0, 0}), 0.0);
  EXPECT_GT(expected, 1.0);
}

TEST(MakespanLowerBound, MatchesTheSlowDefinitionOnRandomMaps) {
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const map::GridMap m = testutil::random_connected_map(14, 11, 0.3, seed);
    if (m.count_free() < 2)
      continue;
    const Cell start = testutil::random_free_cell(m, seed);
    const int r = 2 + static_cast<int>(seed % 3);
    const map::DistanceField f(m, start);
    std::vector<double> per_cell;
    for (const Cell c : m.free_cells()) {
      if (!f.reachable(c))
        continue;
      double best = map::kUnreachable;
      for (const Cell p : m.free_cells()) {
        if (f.reachable(p) && sim::is_visible(m, p, c, r))
          best = std::min(best, f.distance(p));
      }
      per_cell.push_back(best);
    }
    std::sort(per_cell.begin(), per_cell.end());
    SCOPED_TRACE(testutil::describe(seed, m, start, 1));
    const sim::Lidar lidar(r);
    EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, start), per_cell.back());
    // Quantile: the least k with k / n >= target.
    const double n = static_cast<double>(per_cell.size());
    const auto k = static_cast<std::size_t>(std::ceil(0.5 * n));
    EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, start, 0.5), per_cell[k - 1]);
  }
}

TEST(MakespanLowerBound, QuantileIgnoresTheFarthestCells) {
  // 10 cells, r = 0: each cell needs a visit; with target 0.7 the 7th nearest decides.
  const map::GridMap m = map::GridMap::from_ascii("..........\n");
  const sim::Lidar lidar(0);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{0, 0}, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{0, 0}, 0.7), 6.0);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{0, 0}, 0.71), 7.0);
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, lidar, Cell{0, 0}, 0.1), 0.0);
}

TEST(MakespanLowerBound, CountsDiagonalSteps) {
  const map::GridMap m = map::GridMap::from_ascii(
      "...\n"
      "...\n"
      "...\n");
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, sim::Lidar(0), Cell{0, 0}), 2 * kSqrt2);
}

TEST(MakespanLowerBound, UnreachableCellsAreNotNeeded) {
  const map::GridMap m = map::GridMap::from_ascii("...#......\n");
  EXPECT_DOUBLE_EQ(makespan_lower_bound(m, sim::Lidar(0), Cell{0, 0}), 2.0);
}

TEST(MakespanLowerBound, RejectsABadStartAndTarget) {
  const map::GridMap m = map::GridMap::from_ascii("..#\n");
  EXPECT_THROW(makespan_lower_bound(m, sim::Lidar(1), Cell{2, 0}), PlanningError);
  EXPECT_THROW(makespan_lower_bound(m, sim::Lidar(1), Cell{5, 0}), PlanningError);
  EXPECT_THROW(makespan_lower_bound(m, sim::Lidar(1), Cell{0, 0}, 0.0), ConfigError);
}

}  // namespace
}  // namespace magex::plan
