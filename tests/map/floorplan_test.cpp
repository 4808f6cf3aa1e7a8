// SPDX-License-Identifier: MIT
#include "magex/map/floorplan.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/map/distance_field.hpp"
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
  std::vector<Case> cases(8);  // grown below for the fields of styles, shapes and furniture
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
  cases.resize(17);
  cases[8].config.style = static_cast<BuildingStyle>(3);
  cases[8].message = "'style' = 3: must be office, lab or mixed";
  cases[9].config.hall_share = 1.5;
  cases[9].message = "'hall_share' = 1.5: must be in [0, 1]";
  cases[10].config.pillar_spacing_cells = 5;
  cases[10].message = "'pillar_spacing_cells' = 5: must be 0 (no pillars) or in 6..40 cells";
  cases[11].config.pillar_spacing_cells = 41;
  cases[11].message = "'pillar_spacing_cells' = 41: must be 0 (no pillars) or in 6..40 cells";
  cases[12].config.irregular_room_share = -0.1;
  cases[12].message = "'irregular_room_share' = -0.1: must be in [0, 1]";
  cases[13].config.outline_cut_share = 0.7;
  cases[13].message = "'outline_cut_share' = 0.7: must be in [0, 0.6]";
  cases[14].config.wall_thickness_cells = 3;
  cases[14].message = "'wall_thickness_cells' = 3: must be 1 or 2 cells";
  cases[15].config.wall_thickness_cells = 2;
  cases[15].config.corridor_width_cells = 2;
  cases[15].message =
      "'corridor_width_cells' = 2: must be >= 3 with wall_thickness_cells = 2 (a corridor loses "
      "a cell)";
  cases[16].config.furniture_share = 0.005;
  cases[16].message = "'furniture_share' = 0.005: must be in [0.01, 0.3]";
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

// ---- styles, shapes, outline, walls and furniture ------------------------------------------

/// True when every border cell of the map is an obstacle.
bool closed_outer_wall(const GridMap& map) {
  for (int x = 0; x < map.width(); ++x) {
    if (map.is_free(Cell{x, 0}) || map.is_free(Cell{x, map.height() - 1}))
      return false;
  }
  for (int y = 0; y < map.height(); ++y) {
    if (map.is_free(Cell{0, y}) || map.is_free(Cell{map.width() - 1, y}))
      return false;
  }
  return true;
}

/// Number of free cells of `subset` that are not free in `superset`.
std::size_t free_outside(const GridMap& subset, const GridMap& superset) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < subset.size(); ++i) {
    if (subset.is_free(i) && !superset.is_free(i))
      ++n;
  }
  return n;
}

/// Obstacle components (8-connected) that touch neither the border nor a wall: pillars,
/// clutter, free-standing furniture.
int free_standing_obstacles(const GridMap& map) {
  GridMap inverted(map.width(), map.height());
  for (std::size_t i = 0; i < map.size(); ++i)
    inverted.set(i, map.is_free(i) ? Occupancy::kObstacle : Occupancy::kFree);
  std::vector<int> label(map.size(), -1);
  int count = 0;
  for (std::size_t start = 0; start < map.size(); ++start) {
    if (!inverted.is_free(start) || label[start] >= 0)
      continue;
    bool touches_border = false;
    std::size_t cells = 0;
    std::vector<std::size_t> stack{start};
    label[start] = 0;
    while (!stack.empty()) {
      const Cell c = map.cell(stack.back());
      stack.pop_back();
      ++cells;
      touches_border = touches_border || c.x == 0 || c.y == 0 || c.x == map.width() - 1 ||
                       c.y == map.height() - 1;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{c.x + dx, c.y + dy};
          if (inverted.is_free(n) && label[map.index(n)] < 0) {
            label[map.index(n)] = 0;
            stack.push_back(map.index(n));
          }
        }
      }
    }
    if (!touches_border && cells <= 8)
      ++count;
  }
  return count;
}

TEST(Floorplan, TrainingPlansAreConnectedClosedAndInBoundsOverManySeeds) {
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    FloorplanConfig config = random_training_floorplan(seed, 60, 240);
    ASSERT_NO_THROW(config.validate()) << "seed " << seed;
    for (const bool furnished : {false, true}) {
      config.furnished = furnished;
      const GridMap map = generate_floorplan(config, seed);
      ASSERT_EQ(map.width(), config.width_cells);
      ASSERT_EQ(map.height(), config.height_cells);
      ASSERT_GE(map.width(), 60);
      ASSERT_LE(map.width(), 240);
      ASSERT_GE(map.height(), 60);
      ASSERT_LE(map.height(), 240);
      ASSERT_GT(map.count_free(), 100u) << "seed " << seed;
      ASSERT_TRUE(closed_outer_wall(map)) << "seed " << seed << "\n" << map.to_ascii();
      ASSERT_EQ(count_components(map), 1)
          << "seed " << seed << (furnished ? " furnished" : " empty") << "\n"
          << map.to_ascii();
    }
  }
}

TEST(Floorplan, EveryFeatureAtItsLimitKeepsOneComponent) {
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    FloorplanConfig config;
    config.width_cells = 40 + static_cast<int>(seed * 37 % 200);
    config.height_cells = 40 + static_cast<int>(seed * 53 % 200);
    config.style = static_cast<BuildingStyle>(seed % 3);
    config.hall_share = seed % 2 == 0 ? 1.0 : 0.5;
    config.pillar_spacing_cells = seed % 4 == 0 ? 0 : 6 + static_cast<int>(seed % 35);
    config.irregular_room_share = 1.0;
    config.outline_cut_share = 0.6;
    config.wall_thickness_cells = 1 + static_cast<int>(seed % 2);
    config.corridor_width_cells = 3 + static_cast<int>(seed % 3);
    config.door_width_cells = 2 + static_cast<int>(seed % 3);
    config.clutter_density = 0.05;
    config.furnished = true;
    config.furniture_share = 0.3;
    const GridMap map = generate_floorplan(config, seed);
    ASSERT_TRUE(closed_outer_wall(map)) << "seed " << seed;
    ASSERT_EQ(count_components(map), 1) << "seed " << seed << "\n" << map.to_ascii();
  }
}

TEST(Floorplan, FurnishedPlanIsTheEmptyOneWithFurnitureAdded) {
  std::vector<double> losses;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    FloorplanConfig config = random_training_floorplan(seed);
    config.furnished = false;
    const GridMap empty = generate_floorplan(config, seed);
    config.furnished = true;
    const GridMap furnished = generate_floorplan(config, seed);
    ASSERT_EQ(free_outside(furnished, empty), 0u) << "seed " << seed;
    const double loss = 1.0 - static_cast<double>(furnished.count_free()) / empty.count_free();
    EXPECT_GT(loss, 0.02) << "seed " << seed;
    EXPECT_LT(loss, 0.25) << "seed " << seed;
    losses.push_back(loss);
  }
  std::sort(losses.begin(), losses.end());
  // The dataset's furnished maps lose 10 to 15 % of their free cells at 0.3 m (docs/map.md).
  EXPECT_GT(losses[losses.size() / 2], 0.07);
  EXPECT_LT(losses[losses.size() / 2], 0.16);
}

TEST(Floorplan, FurnitureNeverForcesLongDetours) {
  // Doors and passages stay clear: the walk between two cells of the furnished plan is never
  // much longer than in the empty plan (a cabinet or a table is walked round, not a building).
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    FloorplanConfig config = random_training_floorplan(seed);
    config.furnished = false;
    const GridMap empty = generate_floorplan(config, seed);
    config.furnished = true;
    const GridMap furnished = generate_floorplan(config, seed);
    const std::vector<Cell> cells = furnished.free_cells();
    const Cell source = cells[cells.size() / 2];
    const DistanceField before(empty, source);
    const DistanceField after(furnished, source);
    double sum = 0.0;
    double worst = 0.0;
    int n = 0;
    for (const Cell c : cells) {
      if (before.distance(c) < 20.0)
        continue;
      const double ratio = after.distance(c) / before.distance(c);
      sum += ratio;
      worst = std::max(worst, ratio);
      ++n;
    }
    ASSERT_GT(n, 0);
    EXPECT_LT(sum / n, 1.15) << "seed " << seed;
    EXPECT_LT(worst, 2.0) << "seed " << seed;
  }
}

TEST(Floorplan, StylesAndFurnitureAreDeterministicForASeed) {
  for (const std::uint64_t seed : {0ull, 7ull, 99ull}) {
    const FloorplanConfig config = random_training_floorplan(seed);
    const FloorplanConfig again = random_training_floorplan(seed);
    EXPECT_EQ(config.width_cells, again.width_cells);
    EXPECT_EQ(config.style, again.style);
    EXPECT_EQ(config.furnished, again.furnished);
    EXPECT_EQ(config.furniture_share, again.furniture_share);
    EXPECT_EQ(generate_floorplan(config, seed), generate_floorplan(again, seed));
  }
  FloorplanConfig config = random_training_floorplan(3);
  config.furnished = true;
  EXPECT_NE(generate_floorplan(config, 3), generate_floorplan(config, 4));
}

TEST(Floorplan, ThickWallsOnlyTakeCellsFromTheThinPlan) {
  // Thickness draws nothing from the generator, so before clutter (whose placement depends on
  // the cells it finds free) the thick plan is the thin one with walls grown: a subset of its
  // free cells, up to a third fewer.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    FloorplanConfig config = random_training_floorplan(seed);
    config.furnished = false;
    config.clutter_density = 0.0;
    config.wall_thickness_cells = 1;
    const GridMap thin = generate_floorplan(config, seed);
    config.wall_thickness_cells = 2;
    const GridMap thick = generate_floorplan(config, seed);
    EXPECT_EQ(free_outside(thick, thin), 0u) << "seed " << seed;
    const double kept = static_cast<double>(thick.count_free()) / thin.count_free();
    EXPECT_GT(kept, 0.65) << "seed " << seed;
    EXPECT_LT(kept, 0.97) << "seed " << seed;
  }
}

TEST(Floorplan, EachFeatureChangesThePlanTheWayItSays) {
  FloorplanConfig base;
  base.width_cells = 180;
  base.height_cells = 150;
  base.clutter_density = 0.0;
  std::size_t plain_free = 0;
  std::size_t cut_free = 0;
  int plain_obstacles = 0;
  int pillar_obstacles = 0;
  std::size_t office_free = 0;
  std::size_t hall_free = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const GridMap plain = generate_floorplan(base, seed);
    plain_free += plain.count_free();
    plain_obstacles += free_standing_obstacles(plain);

    FloorplanConfig cut = base;
    cut.outline_cut_share = 0.5;
    cut_free += generate_floorplan(cut, seed).count_free();

    FloorplanConfig halls = base;
    halls.style = BuildingStyle::kLab;
    halls.hall_share = 1.0;
    office_free += generate_floorplan(base, seed).count_free();
    hall_free += generate_floorplan(halls, seed).count_free();
    halls.pillar_spacing_cells = 8;
    pillar_obstacles += free_standing_obstacles(generate_floorplan(halls, seed));
  }
  // Cutting up to half of the area leaves clearly less free space.
  EXPECT_LT(static_cast<double>(cut_free), 0.85 * static_cast<double>(plain_free));
  // Halls replace room walls with open floor.
  EXPECT_GT(hall_free, office_free);
  // Pillars stand free in the halls (a default plan has only short wall pieces between doors).
  EXPECT_GT(pillar_obstacles, plain_obstacles + 10 * 50);
}

TEST(Floorplan, IrregularRoomsAreMergedOrCut) {
  // A cut corner is a solid block: obstacle cells with no free cell among their eight
  // neighbours, which one-cell walls never have. A merge removes a wall between two rooms:
  // fewer wall cells with free cells on both sides.
  const auto count = [](const GridMap& map, int& solid, int& thin_wall) {
    for (int y = 1; y + 1 < map.height(); ++y) {
      for (int x = 1; x + 1 < map.width(); ++x) {
        if (map.is_free(Cell{x, y}))
          continue;
        int free = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx)
            free += map.is_free(Cell{x + dx, y + dy}) ? 1 : 0;
        }
        solid += free == 0 ? 1 : 0;
        const bool across_x = map.is_free(Cell{x - 1, y}) && map.is_free(Cell{x + 1, y});
        const bool across_y = map.is_free(Cell{x, y - 1}) && map.is_free(Cell{x, y + 1});
        thin_wall += across_x || across_y ? 1 : 0;
      }
    }
  };
  FloorplanConfig base;
  base.width_cells = 160;
  base.height_cells = 140;
  base.clutter_density = 0.0;
  FloorplanConfig irregular = base;
  irregular.irregular_room_share = 1.0;
  int plain_solid = 0;
  int plain_walls = 0;
  int shaped_solid = 0;
  int shaped_walls = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    count(generate_floorplan(base, seed), plain_solid, plain_walls);
    count(generate_floorplan(irregular, seed), shaped_solid, shaped_walls);
  }
  EXPECT_EQ(plain_solid, 0);
  EXPECT_GT(shaped_solid, 10 * 20) << "expected corner cuts";
  EXPECT_LT(shaped_walls, plain_walls * 9 / 10) << "expected merged rooms";
}

TEST(Floorplan, TrainingDistributionMatchesItsDocumentation) {
  std::map<BuildingStyle, int> styles;
  int furnished = 0;
  int common = 0;
  int thick = 0;
  const int n = 1000;
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(n); ++seed) {
    const FloorplanConfig c = random_training_floorplan(seed);
    ASSERT_NO_THROW(c.validate()) << "seed " << seed;
    EXPECT_GE(std::min(c.width_cells, c.height_cells), 60);
    EXPECT_LE(std::max(c.width_cells, c.height_cells), 360);
    EXPECT_LE(2 * std::max(c.width_cells, c.height_cells),
              7 * std::min(c.width_cells, c.height_cells))
        << "aspect ratio above 3.5, seed " << seed;
    ++styles[c.style];
    furnished += c.furnished ? 1 : 0;
    thick += c.wall_thickness_cells == 2 ? 1 : 0;
    common += c.width_cells >= 80 && c.width_cells <= 200 ? 1 : 0;
    EXPECT_GE(c.furniture_share, 0.12);
    EXPECT_LE(c.furniture_share, 0.26);
  }
  // Binomial standard deviations at n = 1000 are below 1.6 %; allow about four.
  EXPECT_NEAR(styles[BuildingStyle::kOffice] / double(n), 0.45, 0.06);
  EXPECT_NEAR(styles[BuildingStyle::kLab] / double(n), 0.30, 0.06);
  EXPECT_NEAR(styles[BuildingStyle::kMixed] / double(n), 0.25, 0.06);
  EXPECT_NEAR(furnished / double(n), 0.5, 0.06);
  EXPECT_NEAR(thick / double(n), 0.6, 0.06);
  // 80 % drawn from [80, 200] plus the part of the wide draws that lands there (40 %).
  EXPECT_NEAR(common / double(n), 0.8 + 0.2 * 121.0 / 301.0, 0.06);

  const FloorplanConfig narrow = random_training_floorplan(5, 90, 90);
  EXPECT_EQ(narrow.width_cells, 90);
  EXPECT_EQ(narrow.height_cells, 90);
  EXPECT_THROW(random_training_floorplan(1, 39, 100), ConfigError);
  EXPECT_THROW(random_training_floorplan(1, 100, 401), ConfigError);
  try {
    (void)random_training_floorplan(1, 200, 100);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'min_side' = 200: must be <= max_side (100)"));
  }
}

TEST(Floorplan, StyleNames) {
  EXPECT_STREQ(building_style_name(BuildingStyle::kOffice), "office");
  EXPECT_STREQ(building_style_name(BuildingStyle::kLab), "lab");
  EXPECT_STREQ(building_style_name(BuildingStyle::kMixed), "mixed");
}

}  // namespace
}  // namespace magex::map
