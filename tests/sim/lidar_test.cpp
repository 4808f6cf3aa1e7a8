// SPDX-License-Identifier: MIT
#include "magex/sim/lidar.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "magex/map/grid_map.hpp"
#include "sim_test_util.hpp"

namespace magex::sim {
namespace {

using ::testing::ElementsAre;

std::vector<Cell> line(int x1, int y1) {
  return bresenham_line({0, 0}, {x1, y1});
}

TEST(BresenhamLine, ShallowOctantsMatchHandTrace) {
  // Traced by hand from the FORMATS.md rule.
  EXPECT_THAT(line(5, 2),
              ElementsAre(Cell{0, 0}, Cell{1, 0}, Cell{2, 1}, Cell{3, 1}, Cell{4, 2}, Cell{5, 2}));
  EXPECT_THAT(line(-5, 2), ElementsAre(Cell{0, 0}, Cell{-1, 0}, Cell{-2, 1}, Cell{-3, 1},
                                       Cell{-4, 2}, Cell{-5, 2}));
  EXPECT_THAT(line(-5, -2), ElementsAre(Cell{0, 0}, Cell{-1, 0}, Cell{-2, -1}, Cell{-3, -1},
                                        Cell{-4, -2}, Cell{-5, -2}));
  EXPECT_THAT(line(5, -2), ElementsAre(Cell{0, 0}, Cell{1, 0}, Cell{2, -1}, Cell{3, -1},
                                       Cell{4, -2}, Cell{5, -2}));
  EXPECT_THAT(line(3, 1), ElementsAre(Cell{0, 0}, Cell{1, 0}, Cell{2, 1}, Cell{3, 1}));
}

TEST(BresenhamLine, SteepOctantsMatchHandTrace) {
  EXPECT_THAT(line(2, 5),
              ElementsAre(Cell{0, 0}, Cell{0, 1}, Cell{1, 2}, Cell{1, 3}, Cell{2, 4}, Cell{2, 5}));
  EXPECT_THAT(line(-2, 5), ElementsAre(Cell{0, 0}, Cell{0, 1}, Cell{-1, 2}, Cell{-1, 3},
                                       Cell{-2, 4}, Cell{-2, 5}));
  EXPECT_THAT(line(-2, -5), ElementsAre(Cell{0, 0}, Cell{0, -1}, Cell{-1, -2}, Cell{-1, -3},
                                        Cell{-2, -4}, Cell{-2, -5}));
  EXPECT_THAT(line(2, -5), ElementsAre(Cell{0, 0}, Cell{0, -1}, Cell{1, -2}, Cell{1, -3},
                                       Cell{2, -4}, Cell{2, -5}));
  EXPECT_THAT(line(1, 2), ElementsAre(Cell{0, 0}, Cell{1, 1}, Cell{1, 2}));
}

TEST(BresenhamLine, AxesDiagonalsAndSinglePoint) {
  EXPECT_THAT(line(4, 0), ElementsAre(Cell{0, 0}, Cell{1, 0}, Cell{2, 0}, Cell{3, 0}, Cell{4, 0}));
  EXPECT_THAT(line(0, -3), ElementsAre(Cell{0, 0}, Cell{0, -1}, Cell{0, -2}, Cell{0, -3}));
  EXPECT_THAT(line(3, 3), ElementsAre(Cell{0, 0}, Cell{1, 1}, Cell{2, 2}, Cell{3, 3}));
  EXPECT_THAT(line(-3, 3), ElementsAre(Cell{0, 0}, Cell{-1, 1}, Cell{-2, 2}, Cell{-3, 3}));
  EXPECT_THAT(line(0, 0), ElementsAre(Cell{0, 0}));
  EXPECT_THAT(bresenham_line({7, -2}, {7, -2}), ElementsAre(Cell{7, -2}));
}

TEST(BresenhamLine, IsNotAlwaysSymmetricSoDirectionMatters) {
  // (0,0)->(1,2) passes (1,1); the reverse passes (0,1). Sensing uses the agent-to-cell line.
  EXPECT_THAT(bresenham_line({1, 2}, {0, 0}), ElementsAre(Cell{1, 2}, Cell{0, 1}, Cell{0, 0}));
  EXPECT_THAT(bresenham_line({5, 2}, {0, 0}),
              ElementsAre(Cell{5, 2}, Cell{4, 2}, Cell{3, 1}, Cell{2, 1}, Cell{1, 0}, Cell{0, 0}));
}

TEST(BresenhamLine, TranslatesWithItsEndpointsAndStaysConnected) {
  Rng rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const Cell a{static_cast<int>(rng.uniform_int(-20, 20)),
                 static_cast<int>(rng.uniform_int(-20, 20))};
    const Cell b{static_cast<int>(rng.uniform_int(-20, 20)),
                 static_cast<int>(rng.uniform_int(-20, 20))};
    const std::vector<Cell> l = bresenham_line(a, b);
    ASSERT_EQ(l.front(), a);
    ASSERT_EQ(l.back(), b);
    ASSERT_EQ(l.size(),
              static_cast<std::size_t>(std::max(std::abs(b.x - a.x), std::abs(b.y - a.y))) + 1);
    for (std::size_t k = 1; k < l.size(); ++k) {
      ASSERT_LE(std::abs(l[k].x - l[k - 1].x), 1);
      ASSERT_LE(std::abs(l[k].y - l[k - 1].y), 1);
    }
    const std::vector<Cell> from_origin = bresenham_line({0, 0}, {b.x - a.x, b.y - a.y});
    for (std::size_t k = 0; k < l.size(); ++k) {
      ASSERT_EQ(l[k], (Cell{from_origin[k].x + a.x, from_origin[k].y + a.y}));
    }
  }
}

TEST(IsVisible, WallBlocksAndRangeIsInclusive) {
  const map::GridMap m = map::GridMap::from_ascii(
      "..........\n"
      "..........\n"
      "....#.....\n"
      "..........\n");
  EXPECT_TRUE(is_visible(m, {0, 2}, {3, 2}, 3));    // distance exactly r
  EXPECT_FALSE(is_visible(m, {0, 2}, {4, 2}, 10));  // the wall itself is not free
  EXPECT_FALSE(is_visible(m, {0, 2}, {6, 2}, 10));  // behind the wall
  EXPECT_FALSE(is_visible(m, {0, 2}, {4, 0}, 3));   // 4^2 + 2^2 = 20 > 9
  EXPECT_TRUE(is_visible(m, {0, 2}, {2, 0}, 3));    // 8 <= 9
  EXPECT_TRUE(is_visible(m, {0, 0}, {0, 0}, 0));    // the own cell at range 0
  EXPECT_FALSE(is_visible(m, {0, 0}, {1, 0}, 0));
}

TEST(IsVisible, DiagonalLineThroughAGapFollowsTheLineCellsOnly) {
  // From (0,0) to (2,2) the line is (0,0),(1,1),(2,2): the walls beside it do not block it.
  const map::GridMap m = map::GridMap::from_ascii(
      ".#.\n"
      "#..\n"
      "...\n");
  EXPECT_TRUE(is_visible(m, {0, 0}, {2, 2}, 5));
  EXPECT_FALSE(is_visible(m, {0, 0}, {2, 0}, 5));
}

TEST(Lidar, RayCountIsTheLatticeDisc) {
  EXPECT_EQ(Lidar(0).num_rays(), 1u);
  EXPECT_EQ(Lidar(1).num_rays(), 5u);
  EXPECT_EQ(Lidar(2).num_rays(), 13u);
  int count = 0;
  for (int dy = -10; dy <= 10; ++dy) {
    for (int dx = -10; dx <= 10; ++dx)
      count += dx * dx + dy * dy <= 100 ? 1 : 0;
  }
  EXPECT_EQ(Lidar(10).num_rays(), static_cast<std::size_t>(count));
  EXPECT_EQ(Lidar(10).range_cells(), 10);
}

TEST(Lidar, MatchesIsVisibleBruteForceOnRandomMaps) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Rng rng(seed);
    const int w = static_cast<int>(rng.uniform_int(1, 24));
    const int h = static_cast<int>(rng.uniform_int(1, 24));
    const double density = rng.uniform(0.0, 0.45);
    const int range = static_cast<int>(rng.uniform_int(0, 12));
    map::GridMap m = testutil::random_map(w, h, density, seed);
    if (m.count_free() == 0)
      continue;
    const Lidar lidar(range);
    for (const Cell p : m.free_cells()) {
      std::vector<Cell> expected;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          if (is_visible(m, p, {x, y}, range))
            expected.push_back({x, y});
        }
      }
      const std::vector<Cell> got = lidar.visible_cells(m, p);
      ASSERT_EQ(got, expected) << "from (" << p.x << ", " << p.y << ") r=" << range << ", "
                               << testutil::describe(m, seed);
    }
  }
}

TEST(Lidar, SeesOwnCellAndNothingThroughWalls) {
  const map::GridMap m = map::GridMap::from_ascii(
      ".....\n"
      "#####\n"
      ".....\n");
  const Lidar lidar(10);
  const std::vector<Cell> seen = lidar.visible_cells(m, {2, 0});
  EXPECT_EQ(seen.size(), 5u);
  for (const Cell c : seen)
    EXPECT_EQ(c.y, 0);
  const std::vector<Cell> own = Lidar(0).visible_cells(m, {2, 2});
  EXPECT_THAT(own, ElementsAre(Cell{2, 2}));
}

}  // namespace
}  // namespace magex::sim
