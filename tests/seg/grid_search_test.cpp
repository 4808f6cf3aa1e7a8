// SPDX-License-Identifier: MIT
#include "../../src/seg/detail/grid_search.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "magex/core/rng.hpp"
#include "magex/map/distance_field.hpp"
#include "../../src/seg/detail/assign.hpp"
#include "seg_test_util.hpp"

namespace magex::seg::detail {
namespace {

map::GridMap clutter(int w, int h, double p, std::uint64_t seed) {
  Rng rng(seed);
  map::GridMap m(w, h, map::Occupancy::kFree);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (rng.bernoulli(p)) m.set(i, map::Occupancy::kObstacle);
  }
  return m;
}

TEST(GridSearch, DistancesEqualTheMapDistanceField) {
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const map::GridMap m = seed < 4 ? clutter(37, 23, 0.25, seed) : testing::floorplan(60, 50, seed);
    const std::vector<Cell> free = m.free_cells();
    ASSERT_FALSE(free.empty());
    const Cell source = free[free.size() / 3];
    const map::DistanceField field(m, source);
    GridSearch search(m.width(), m.height());
    const Source s{m.index(source), 0};
    search.run(free_mask(m), std::span<const Source>(&s, 1));
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double expected = field.distance(i);
      const double got = search.distance()[i];
      if (std::isinf(expected)) {
        ASSERT_TRUE(std::isinf(got)) << "seed " << seed << " cell " << i;
      } else {
        ASSERT_NEAR(got, expected, 1e-9) << "seed " << seed << " cell " << i;
      }
    }
  }
}

TEST(GridSearch, TiesGoToTheSmallerLabel) {
  const map::GridMap m = map::GridMap::from_ascii(".....\n");
  GridSearch search(5, 1);
  const std::vector<Source> sources{{4, 1}, {0, 0}};
  search.run(free_mask(m), sources);
  EXPECT_EQ(search.label(), (std::vector<int>{0, 0, 0, 1, 1}));
}

TEST(GridSearch, DiagonalsDoNotCutCorners) {
  const map::GridMap m = map::GridMap::from_ascii(
      ".#\n"
      "#.\n");
  GridSearch search(2, 2);
  const Source s{0, 0};
  search.run(free_mask(m), std::span<const Source>(&s, 1));
  EXPECT_TRUE(std::isinf(search.distance()[3]));
}

TEST(DistanceTransform, EqualsBruteForceWithBorderAsWall) {
  const map::GridMap m = clutter(19, 13, 0.1, 3);
  std::vector<std::uint8_t> obstacle(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) obstacle[i] = m.is_free(i) ? 0 : 1;
  const DistanceTransform dt = distance_transform(m.width(), m.height(), obstacle);
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      double best = 1e9;
      for (int oy = -1; oy <= m.height(); ++oy) {
        for (int ox = -1; ox <= m.width(); ++ox) {
          const bool wall = ox < 0 || oy < 0 || ox >= m.width() || oy >= m.height() ||
                            !m.is_free(Cell{ox, oy});
          if (wall) best = std::min(best, std::hypot(ox - x, oy - y));
        }
      }
      const std::size_t i = m.index(Cell{x, y});
      ASSERT_NEAR(dt.clearance[i], best, 1e-12) << x << "," << y;
      const Cell s = dt.site[i];
      EXPECT_NEAR(std::hypot(s.x - x, s.y - y), best, 1e-12) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace magex::seg::detail
