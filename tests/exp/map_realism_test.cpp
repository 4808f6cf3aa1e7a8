// SPDX-License-Identifier: MIT
#include "magex/exp/map_realism.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/floorplan.hpp"

namespace magex::exp {
namespace {

using ::testing::HasSubstr;

/// A room of `inner` x `inner` free cells inside a one-cell wall.
map::GridMap room(int inner) {
  map::GridMap m(inner + 2, inner + 2);
  for (int y = 1; y <= inner; ++y) {
    for (int x = 1; x <= inner; ++x)
      m.set(Cell{x, y}, map::Occupancy::kFree);
  }
  return m;
}

TEST(MapRealism, EmptyRoomByHand) {
  const MapRealism r = measure_realism(room(10), RealismConfig{});
  EXPECT_EQ(r.width_cells, 12);
  EXPECT_EQ(r.height_cells, 12);
  EXPECT_EQ(r.free_cells, 100u);
  EXPECT_DOUBLE_EQ(r.free_share, 100.0 / 144.0);
  // A convex room: every free cell in range is seen, from anywhere.
  EXPECT_DOUBLE_EQ(r.isovist_share, 1.0);
  EXPECT_DOUBLE_EQ(r.centre_visible_share, 1.0);
  // Chessboard rings of 36, 28, 20, 12 and 4 cells at distances 1..5 from the wall.
  EXPECT_DOUBLE_EQ(r.clearance_cells, (36 * 1 + 28 * 2 + 20 * 3 + 12 * 4 + 4 * 5) / 100.0);
  EXPECT_GE(r.segments, 1);
  EXPECT_DOUBLE_EQ(r.segments_per_1000_free, 1000.0 * r.segments / 100.0);
}

TEST(MapRealism, FurnitureBlocksTheViewAndTheClearance) {
  const map::GridMap empty = room(20);
  map::GridMap furnished = empty;
  for (int y = 4; y <= 17; y += 3) {
    for (int x = 4; x <= 17; x += 3)
      furnished.set(Cell{x, y}, map::Occupancy::kObstacle);
  }
  RealismConfig config;
  const MapRealism before = measure_realism(empty, config);
  const MapRealism after = measure_realism(furnished, config);
  EXPECT_LT(after.isovist_share, before.isovist_share);
  EXPECT_LT(after.clearance_cells, before.clearance_cells);
  EXPECT_LT(after.free_share, before.free_share);
  EXPECT_DOUBLE_EQ(furniture_loss(empty, furnished), 25.0 / 400.0);
  EXPECT_DOUBLE_EQ(furniture_loss(empty, empty), 0.0);
}

TEST(MapRealism, IsDeterministicAndUsesTheSeedOnlyForTheSample) {
  map::FloorplanConfig plan;
  plan.width_cells = 90;
  plan.height_cells = 70;
  const map::GridMap m = map::generate_floorplan(plan, 4);
  RealismConfig config;
  config.isovist_samples = 50;
  const MapRealism a = measure_realism(m, config);
  const MapRealism b = measure_realism(m, config);
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_DOUBLE_EQ(a.isovist_share, b.isovist_share);
  config.seed = 9;
  const MapRealism c = measure_realism(m, config);
  EXPECT_EQ(c.segments, a.segments);
  EXPECT_DOUBLE_EQ(c.clearance_cells, a.clearance_cells);
  EXPECT_NE(c.isovist_share, a.isovist_share);
}

TEST(MapRealism, RefusesBadConfigsAndMapsWithoutFreeCells) {
  RealismConfig config;
  config.sensor_range_cells = 0;
  try {
    (void)measure_realism(room(4), config);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'sensor_range_cells' = 0: must be >= 1"));
  }
  config = RealismConfig{};
  config.isovist_samples = 0;
  EXPECT_THROW((void)measure_realism(room(4), config), ConfigError);
  config = RealismConfig{};
  config.segmentation.segmenter = "nope";
  EXPECT_THROW((void)measure_realism(room(4), config), ConfigError);
  try {
    (void)measure_realism(map::GridMap(5, 4), RealismConfig{});
    FAIL() << "expected a PlanningError";
  } catch (const PlanningError& e) {
    EXPECT_THAT(e.what(), HasSubstr("map of 5 x 4 cells has no free cell"));
  }
}

TEST(MapRealism, Quartiles) {
  const Quartiles q = quartiles({5.0, 1.0, 3.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(q.p25, 2.0);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.p75, 4.0);
  const Quartiles even = quartiles({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(even.median, 2.5);
  EXPECT_DOUBLE_EQ(even.p25, 1.75);
  const Quartiles one = quartiles({7.0});
  EXPECT_DOUBLE_EQ(one.p25, 7.0);
  EXPECT_DOUBLE_EQ(one.p75, 7.0);
  EXPECT_DOUBLE_EQ(quartiles({}).median, 0.0);
}

TEST(MapRealism, GeneratedFurnishedPlansLookFurnished) {
  // The realism table's claim in small: over a few training seeds, the furnished variant sees
  // less and has less clearance than the empty one, as the dataset's pairs do.
  int fewer_views = 0;
  int less_clearance = 0;
  RealismConfig config;
  config.isovist_samples = 100;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    map::FloorplanConfig plan = map::random_training_floorplan(seed, 60, 140);
    plan.furnished = false;
    const MapRealism empty = measure_realism(map::generate_floorplan(plan, seed), config);
    plan.furnished = true;
    const MapRealism furnished = measure_realism(map::generate_floorplan(plan, seed), config);
    fewer_views += furnished.isovist_share < empty.isovist_share ? 1 : 0;
    less_clearance += furnished.clearance_cells < empty.clearance_cells ? 1 : 0;
  }
  EXPECT_EQ(fewer_views, 6);
  EXPECT_EQ(less_clearance, 6);
}

}  // namespace
}  // namespace magex::exp
