// SPDX-License-Identifier: MIT
#include "magex/seg/door_detector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "magex/core/error.hpp"

namespace magex::seg {
namespace {

// Two 9x9 rooms joined by a 3-cell doorway in a 1-cell wall at column 10.
const char* kTwoRooms =
    "#####################\n"
    "#.........#.........#\n"
    "#.........#.........#\n"
    "#.........#.........#\n"
    "#...................#\n"
    "#...................#\n"
    "#...................#\n"
    "#.........#.........#\n"
    "#.........#.........#\n"
    "#.........#.........#\n"
    "#####################\n";

TEST(DetectDoors, FindsAHandDrawnDoorway) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  const DoorMap doors = detect_doors(m);
  ASSERT_FALSE(doors.doors.empty());
  // Every door cell lies in the doorway (column 10, rows 4..6), and the doorway is closed.
  for (int y = 0; y < m.height(); ++y) {
    for (int x = 0; x < m.width(); ++x) {
      if (doors.is_door(Cell{x, y})) {
        EXPECT_EQ(x, 10) << y;
        EXPECT_GE(y, 4);
        EXPECT_LE(y, 6);
      }
    }
  }
  EXPECT_TRUE(doors.is_door(Cell{10, 4}));
  EXPECT_TRUE(doors.is_door(Cell{10, 5}));
  EXPECT_TRUE(doors.is_door(Cell{10, 6}));
  EXPECT_NEAR(doors.doors.front().width_cells, 3.0, 1e-9);
}

TEST(DetectDoors, AStraightCorridorHasNoDoor) {
  const map::GridMap m = map::GridMap::from_ascii(
      "######################\n"
      "#....................#\n"
      "#....................#\n"
      "#....................#\n"
      "######################\n");
  EXPECT_EQ(detect_doors(m).count(), 0u);
}

TEST(DetectDoors, AnOpenRoomHasNoDoor) {
  const map::GridMap m(15, 12, map::Occupancy::kFree);
  EXPECT_EQ(detect_doors(m).count(), 0u);
}

TEST(DetectDoors, WiderThanTheLimitIsNoDoor) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  DoorConfig config;
  config.max_door_width_cells = 2;
  EXPECT_EQ(detect_doors(m, config).count(), 0u);
  config.enabled = false;
  config.max_door_width_cells = 4;
  EXPECT_EQ(detect_doors(m, config).count(), 0u);
}

TEST(DoorConfig, RejectsOutOfRangeValues) {
  DoorConfig c;
  c.max_door_width_cells = 0;
  try {
    c.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'door.max_door_width_cells' = 0: must be >= 1"));
  }
  c = DoorConfig{};
  c.min_site_angle_deg = 200;
  EXPECT_THROW(c.validate(), ConfigError);
  c = DoorConfig{};
  c.min_widening_cells = 0;
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace magex::seg
