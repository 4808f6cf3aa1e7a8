// SPDX-License-Identifier: MIT
#include "magex/map/floorplan.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/map/map_ops.hpp"

namespace magex::map {
namespace {

using ::testing::HasSubstr;

/// For every free cell, the shorter of the horizontal and vertical runs of free cells through it.
/// Doors are the narrowest passages of a plan without clutter.
std::vector<int> narrowest_runs(const GridMap& map) {
  const int w = map.width();
  const int h = map.height();
  std::vector<int> horizontal(map.size(), 0);
  std::vector<int> vertical(map.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w;) {
      if (!map.is_free(Cell{x, y})) {
        ++x;
        continue;
      }
      int end = x;
      while (end < w && map.is_free(Cell{end, y}))
        ++end;
      for (int i = x; i < end; ++i)
        horizontal[map.index(Cell{i, y})] = end - x;
      x = end;
    }
  }
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h;) {
      if (!map.is_free(Cell{x, y})) {
        ++y;
        continue;
      }
      int end = y;
      while (end < h && map.is_free(Cell{x, end}))
        ++end;
      for (int i = y; i < end; ++i)
        vertical[map.index(Cell{x, i})] = end - y;
      y = end;
    }
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.is_free(i))
      out.push_back(std::min(horizontal[i], vertical[i]));
  }
  return out;
}

/// FNV-1a of the map's ASCII picture: pins a map's every cell in one number.
std::uint64_t map_hash(const GridMap& map) {
  return hash_string(map.to_ascii());
}

TEST(Floorplan, DefaultMapsAreUnchanged) {
  // Committed results, tests and trained models use these maps: the defaults of every new field
  // must keep them cell for cell. The values were computed before the styles, shapes and
  // furniture fields existed.
  struct Pinned {
    FloorplanConfig config;
    std::uint64_t seed;
    std::uint64_t hash;
  };
  std::vector<Pinned> pinned;
  for (const std::uint64_t seed : {0ull, 1ull, 42ull})
    pinned.push_back({FloorplanConfig{}, seed, 0});
  for (const std::uint64_t seed : {3ull, 17ull})
    pinned.push_back({random_floorplan_config(seed, 50, 120), seed, 0});
  FloorplanConfig big;
  big.width_cells = 300;
  big.height_cells = 360;
  big.clutter_density = 0.08;
  pinned.push_back({big, 7, 0});
  FloorplanConfig small;
  small.width_cells = 40;
  small.height_cells = 40;
  small.min_room_side_cells = 20;
  small.max_room_side_cells = 20;
  small.door_width_cells = 6;
  small.corridor_width_cells = 10;
  pinned.push_back({small, 5, 0});
  const std::vector<std::uint64_t> expected = {16732846479288216139ull, 8770130143576958030ull,
                                               15958399256454609308ull, 5369292489314485017ull,
                                               7996730580392025059ull,  6321551579205784804ull,
                                               9788573384977984399ull};
  ASSERT_EQ(pinned.size(), expected.size());
  for (std::size_t i = 0; i < pinned.size(); ++i) {
    const GridMap map = generate_floorplan(pinned[i].config, pinned[i].seed);
    EXPECT_EQ(map_hash(map), expected[i])
        << "map " << i << " (" << pinned[i].config.width_cells << "x"
        << pinned[i].config.height_cells << ", seed " << pinned[i].seed << ")";
  }
}

TEST(Floorplan, SameSeedGivesTheSameMap) {
  const FloorplanConfig config;
  for (const std::uint64_t seed : {0ull, 1ull, 42ull, 0xFFFFFFFFFFFFFFFFull}) {
    EXPECT_EQ(generate_floorplan(config, seed), generate_floorplan(config, seed)) << seed;
  }
  EXPECT_NE(generate_floorplan(config, 1), generate_floorplan(config, 2));
}

TEST(Floorplan, HasTheRequestedSizeAndAClosedOuterWall) {
  for (const auto& [w, h] :
       std::vector<std::pair<int, int>>{{40, 40}, {400, 400}, {120, 100}, {40, 400}, {333, 57}}) {
    FloorplanConfig config;
    config.width_cells = w;
    config.height_cells = h;
    const GridMap map = generate_floorplan(config, 7);
    ASSERT_EQ(map.width(), w);
    ASSERT_EQ(map.height(), h);
    EXPECT_DOUBLE_EQ(map.resolution_m(), 0.3);
    for (int x = 0; x < w; ++x) {
      EXPECT_FALSE(map.is_free(Cell{x, 0}));
      EXPECT_FALSE(map.is_free(Cell{x, h - 1}));
    }
    for (int y = 0; y < h; ++y) {
      EXPECT_FALSE(map.is_free(Cell{0, y}));
      EXPECT_FALSE(map.is_free(Cell{w - 1, y}));
    }
    const double free_share = static_cast<double>(map.count_free()) / map.size();
    EXPECT_GT(free_share, 0.5) << w << "x" << h;
    EXPECT_LT(free_share, 0.95) << w << "x" << h;
  }
}

TEST(Floorplan, EveryFreeCellIsConnectedOverManySeeds) {
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    FloorplanConfig config = random_floorplan_config(seed, 40, 220);
    config.corridor_width_cells = 2 + static_cast<int>(seed % 5);
    config.door_width_cells = 2 + static_cast<int>(seed % 4);
    config.min_room_side_cells = 6 + static_cast<int>(seed % 5);
    config.max_room_side_cells = config.min_room_side_cells + static_cast<int>(seed % 25);
    config.clutter_density = 0.03 * static_cast<double>(seed % 7);
    const GridMap map = generate_floorplan(config, seed);
    ASSERT_GT(map.count_free(), 0u);
    ASSERT_EQ(count_components(map), 1) << "seed " << seed << "\n" << map.to_ascii();
  }
}

TEST(Floorplan, DoorsHaveTheConfiguredWidth) {
  for (int door = 2; door <= 6; ++door) {
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      FloorplanConfig config;
      config.width_cells = 150;
      config.height_cells = 110;
      config.corridor_width_cells = 7;  // wider than any door, so doors are the narrowest gaps
      config.door_width_cells = door;
      config.clutter_density = 0.0;
      const std::vector<int> runs = narrowest_runs(generate_floorplan(config, seed));
      const auto narrowest = *std::min_element(runs.begin(), runs.end());
      EXPECT_EQ(narrowest, door) << "seed " << seed;
      const auto doors = std::count(runs.begin(), runs.end(), door);
      EXPECT_GE(doors, 10 * door) << "expected at least ten doors, seed " << seed;
    }
  }
}

TEST(Floorplan, HasRoomsOfVariedSize) {
  // Removing doors and corridors is hard to do from the outside; instead count the distinct
  // widths of free runs of room size: a plan of equal rooms would show very few.
  FloorplanConfig config;
  config.clutter_density = 0.0;
  const GridMap map = generate_floorplan(config, 3);
  std::set<int> widths;
  for (int y = 0; y < map.height(); ++y) {
    int run = 0;
    for (int x = 0; x < map.width(); ++x) {
      if (map.is_free(Cell{x, y})) {
        ++run;
      } else {
        if (run >= config.min_room_side_cells && run <= config.max_room_side_cells) {
          widths.insert(run);
        }
        run = 0;
      }
    }
  }
  EXPECT_GE(widths.size(), 5u);
}

TEST(Floorplan, ClutterAddsObstaclesButKeepsConnectivity) {
  FloorplanConfig config;
  config.width_cells = 160;
  config.height_cells = 140;
  config.clutter_density = 0.0;
  const GridMap clean = generate_floorplan(config, 11);
  config.clutter_density = 0.1;
  const GridMap cluttered = generate_floorplan(config, 11);
  EXPECT_LT(cluttered.count_free(), clean.count_free());
  // Roughly the requested share of room cells is covered (rooms are most of the free space).
  const double covered = 1.0 - static_cast<double>(cluttered.count_free()) / clean.count_free();
  EXPECT_GT(covered, 0.04);
  EXPECT_LT(covered, 0.12);
  EXPECT_EQ(count_components(cluttered), 1);
}

TEST(Floorplan, RandomConfigDrawsSidesInRange) {
  std::set<int> widths;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const FloorplanConfig config = random_floorplan_config(seed);
    EXPECT_GE(config.width_cells, 50);
    EXPECT_LE(config.width_cells, 200);
    EXPECT_GE(config.height_cells, 50);
    EXPECT_LE(config.height_cells, 200);
    EXPECT_NO_THROW(config.validate());
    widths.insert(config.width_cells);
  }
  EXPECT_GT(widths.size(), 50u);
  EXPECT_EQ(random_floorplan_config(5).width_cells, random_floorplan_config(5).width_cells);
  const FloorplanConfig fixed = random_floorplan_config(9, 77, 77);
  EXPECT_EQ(fixed.width_cells, 77);
  EXPECT_EQ(fixed.height_cells, 77);
  EXPECT_THROW(random_floorplan_config(1, 30, 100), ConfigError);
  EXPECT_THROW(random_floorplan_config(1, 100, 500), ConfigError);
  EXPECT_THROW(random_floorplan_config(1, 120, 100), ConfigError);
}

TEST(Floorplan, ValidateNamesTheFieldValueAndRange) {
  struct Case {
    FloorplanConfig config;
    std::string message;
  };
  std::vector<Case> cases(8);
  cases[0].config.width_cells = 39;
  cases[0].message = "'width_cells' = 39: must be in 40..400 cells";
  cases[1].config.height_cells = 401;
  cases[1].message = "'height_cells' = 401: must be in 40..400 cells";
  cases[2].config.corridor_width_cells = 1;
  cases[2].message = "'corridor_width_cells' = 1: must be in 2..10";
  cases[3].config.min_room_side_cells = 60;
  cases[3].message = "'min_room_side_cells' = 60: must be in 4..50";
  cases[4].config.max_room_side_cells = 5;
  cases[4].message = "'max_room_side_cells' = 5: must be >= min_room_side_cells (8)";
  cases[5].config.door_width_cells = 7;
  cases[5].message = "'door_width_cells' = 7: must be in 2..6";
  cases[6].config.min_room_side_cells = 4;
  cases[6].config.door_width_cells = 5;
  cases[6].message = "'door_width_cells' = 5: must be <= min_room_side_cells (4)";
  cases[7].config.clutter_density = 0.5;
  cases[7].message = "'clutter_density' = 0.5: must be in [0, 0.2]";
  for (const Case& c : cases) {
    try {
      c.config.validate();
      FAIL() << "expected a ConfigError: " << c.message;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message));
    }
    EXPECT_THROW(generate_floorplan(c.config, 0), ConfigError);
  }
}

TEST(Floorplan, SmallestMapWithLargeRoomsStillWorks) {
  FloorplanConfig config;
  config.width_cells = 40;
  config.height_cells = 40;
  config.min_room_side_cells = 20;
  config.max_room_side_cells = 20;
  config.door_width_cells = 6;
  config.corridor_width_cells = 10;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const GridMap map = generate_floorplan(config, seed);
    EXPECT_EQ(count_components(map), 1) << map.to_ascii();
    EXPECT_GT(map.count_free(), 20u * 20u);
  }
}

}  // namespace
}  // namespace magex::map
