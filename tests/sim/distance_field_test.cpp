// SPDX-License-Identifier: MIT
// DistanceField lives in the map module; its tests are here with the simulator that relies on it.
#include "magex/map/distance_field.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/map/motion_grid.hpp"
#include "reference_distance_field.hpp"
#include "sim_test_util.hpp"

namespace magex::map {
namespace {

using sim::testutil::kSqrt2;

TEST(DistanceField, OpenGridGivesOctileDistances) {
  const GridMap m(7, 5, Occupancy::kFree);
  const DistanceField f(m, {1, 1});
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      EXPECT_NEAR(f.distance(Cell{x, y}), octile_distance({1, 1}, {x, y}), 1e-12);
    }
  }
  EXPECT_EQ(f.distance(Cell{1, 1}), 0.0);
  EXPECT_EQ(f.distance(Cell{4, 4}), 3.0 * kSqrt2);
  EXPECT_EQ(f.source(), (Cell{1, 1}));
  EXPECT_EQ(f.width(), 7);
}

TEST(DistanceField, NoCornerCutting) {
  // (0,0) to (1,1): the diagonal passes beside the wall at (1,0), so it takes two straight steps.
  const GridMap m = GridMap::from_ascii(
      ".#\n"
      "..\n");
  const DistanceField f(m, {0, 0});
  EXPECT_EQ(f.distance(Cell{1, 1}), 2.0);
  EXPECT_THAT(f.path_to({1, 1}), ::testing::ElementsAre(Cell{0, 0}, Cell{0, 1}, Cell{1, 1}));
  // Two diagonal neighbours with both side cells blocked are not connected at all.
  const GridMap pinch = GridMap::from_ascii(
      ".#\n"
      "#.\n");
  const DistanceField g(pinch, {0, 0});
  EXPECT_FALSE(g.reachable({1, 1}));
  EXPECT_EQ(g.distance(Cell{1, 1}), kUnreachable);
  EXPECT_TRUE(g.path_to({1, 1}).empty());
  EXPECT_EQ(g.distance(Cell{1, 0}), kUnreachable);  // obstacle
}

TEST(DistanceField, PathAroundAWall) {
  const GridMap m = GridMap::from_ascii(
      ".....\n"
      ".###.\n"
      ".....\n");
  const DistanceField f(m, {2, 0});
  // No diagonal past the wall's ends: (1, 0) to (0, 1) would cut the corner of (1, 1).
  EXPECT_EQ(f.distance(Cell{2, 2}), 6.0);
  EXPECT_EQ(f.path_to({2, 2}).size(), 7u);
  EXPECT_THAT(f.path_to({2, 0}), ::testing::ElementsAre(Cell{2, 0}));
}

TEST(DistanceField, MatchesBellmanFordOnRandomMaps) {
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Rng rng(seed);
    const int w = static_cast<int>(rng.uniform_int(1, 18));
    const int h = static_cast<int>(rng.uniform_int(1, 18));
    const GridMap m = sim::testutil::random_map(w, h, rng.uniform(0.0, 0.5), seed);
    if (m.count_free() == 0)
      continue;
    const Cell s = sim::testutil::random_free_cell(m, seed);
    const DistanceField f(m, s);
    const std::vector<double> expected = sim::testutil::bellman_ford(m, s);
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (expected[i] == sim::testutil::kInf) {
        ASSERT_EQ(f.distance(i), kUnreachable) << sim::testutil::describe(m, seed);
      } else {
        ASSERT_NEAR(f.distance(i), expected[i], 1e-9) << sim::testutil::describe(m, seed);
      }
    }
  }
}

TEST(DistanceField, PathsAreLegalShortestAndBothWays) {
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    const GridMap m = sim::testutil::random_map(20, 15, 0.3, seed);
    if (m.count_free() == 0)
      continue;
    const Cell s = sim::testutil::random_free_cell(m, seed);
    const DistanceField f(m, s);
    for (const Cell t : m.free_cells()) {
      const std::vector<Cell> path = f.path_to(t);
      if (!f.reachable(t)) {
        ASSERT_TRUE(path.empty());
        continue;
      }
      ASSERT_FALSE(path.empty());
      ASSERT_EQ(path.front(), s);
      ASSERT_EQ(path.back(), t);
      double length = 0.0;
      for (std::size_t k = 1; k < path.size(); ++k) {
        ASSERT_TRUE(sim::testutil::is_legal_step(m, path[k - 1], path[k]))
            << sim::testutil::describe(m, seed);
        length += sim::testutil::step_cost(path[k - 1], path[k]);
      }
      ASSERT_NEAR(length, f.distance(t), 1e-9);
      std::vector<Cell> back = f.path_from(t);
      std::reverse(back.begin(), back.end());
      ASSERT_EQ(back, path);
    }
  }
}

TEST(DistanceField, DistancesAreExactlySymmetricAndDeterministic) {
  const GridMap m = sim::testutil::random_map(30, 30, 0.25, 7);
  const std::vector<Cell> free = m.free_cells();
  Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    const Cell a = free[rng.uniform_index(free.size())];
    const Cell b = free[rng.uniform_index(free.size())];
    const DistanceField fa(m, a);
    const DistanceField fb(m, b);
    // Bit-identical both ways: distances are rebuilt from exact step counts.
    EXPECT_EQ(fa.distance(b), fb.distance(a));
    const DistanceField again(m, a);
    EXPECT_EQ(again.distances(), fa.distances());
    EXPECT_EQ(again.path_to(b), fa.path_to(b));
  }
}

// Maps on which the compact field and its derived paths are checked against the reference
// Dijkstra with explicit parents: random clutter of several densities (narrow passages, pinches,
// isolated pockets) and generated floor plans (rooms, doors, long corridors).
std::vector<GridMap> reference_maps() {
  std::vector<GridMap> maps;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    Rng rng(seed + 500);
    const int w = static_cast<int>(rng.uniform_int(1, 40));
    const int h = static_cast<int>(rng.uniform_int(1, 30));
    maps.push_back(sim::testutil::random_map(w, h, rng.uniform(0.0, 0.45), seed));
  }
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    FloorplanConfig fc;
    fc.width_cells = 50;
    fc.height_cells = 40;
    maps.push_back(generate_floorplan(fc, seed));
  }
  return maps;
}

TEST(DistanceField, EqualsTheReferenceDijkstraBitForBitAndPathForPath) {
  std::uint64_t seed = 0;
  for (const GridMap& m : reference_maps()) {
    ++seed;
    const std::vector<Cell> free = m.free_cells();
    if (free.empty())
      continue;
    Rng rng(seed);
    for (int trial = 0; trial < 3; ++trial) {
      const Cell s = free[rng.uniform_index(free.size())];
      const DistanceField f(m, s);
      const testing::ReferenceField r = testing::reference_field(m, s);
      for (std::size_t i = 0; i < m.size(); ++i) {
        // Bit-identical: the same doubles, not merely close ones.
        ASSERT_EQ(f.distance(i), r.distance[i]) << "cell " << i << ", " << m.to_ascii();
      }
      for (const Cell t : free)
        ASSERT_EQ(f.path_to(t), r.path_to(t)) << "to (" << t.x << ", " << t.y << ")";
    }
  }
}

TEST(DistanceField, PathToSourceEqualsTheFieldFromTheOtherEnd) {
  std::uint64_t seed = 0;
  for (const GridMap& m : reference_maps()) {
    ++seed;
    const std::vector<Cell> free = m.free_cells();
    if (free.empty())
      continue;
    Rng rng(seed + 77);
    const Cell t = free[rng.uniform_index(free.size())];
    const DistanceField to_t(m, t);
    for (int k = 0; k < 12; ++k) {
      const Cell from = free[rng.uniform_index(free.size())];
      // The path as the field from `from` would give it, recovered from the field to t.
      ASSERT_EQ(to_t.path_to_source(from), testing::reference_field(m, from).path_to(t))
          << "from (" << from.x << ", " << from.y << ") to (" << t.x << ", " << t.y << ")\n"
          << m.to_ascii();
    }
  }
}

TEST(DistanceField, StoresLongDistancesWide) {
  // A serpentine corridor longer than 65535 steps needs 32-bit counts.
  const int w = 257;
  const int h = 513;
  GridMap m(w, h, Occupancy::kObstacle);
  for (int y = 0; y < h; y += 2) {
    for (int x = 0; x < w; ++x)
      m.set(Cell{x, y}, Occupancy::kFree);
    if (y + 1 < h)
      m.set(Cell{(y / 2) % 2 == 0 ? w - 1 : 0, y + 1}, Occupancy::kFree);
  }
  const DistanceField f(m, {0, 0});
  std::size_t far_index = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (f.reachable(i) && f.distance(i) > f.distance(far_index))
      far_index = i;
  }
  const Cell far = m.cell(far_index);
  EXPECT_GT(f.distance(far), 65535.0);
  EXPECT_EQ(f.distance(far), testing::reference_field(m, {0, 0}).distance[m.index(far)]);
  EXPECT_EQ(f.memory_bytes(), 8 * m.count_free());
  EXPECT_EQ(f.path_to(far).size(), static_cast<std::size_t>(f.distance(far)) + 1);
  const DistanceField near(GridMap(5, 5, Occupancy::kFree), {2, 2});
  EXPECT_EQ(near.memory_bytes(), 4u * 25u);
}

TEST(ShortestPath, EqualsTheFieldsPathForEveryTarget) {
  for (std::uint64_t seed = 200; seed < 230; ++seed) {
    const GridMap m = sim::testutil::random_map(22, 17, 0.3, seed);
    if (m.count_free() == 0)
      continue;
    const Cell s = sim::testutil::random_free_cell(m, seed);
    const DistanceField f(m, s);
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) {
        ASSERT_EQ(shortest_path(m, s, {x, y}), f.path_to({x, y}))
            << "to (" << x << ", " << y << "), " << sim::testutil::describe(m, seed);
      }
    }
  }
}

TEST(NearestPath, FindsTheNearestAcceptedCellWithRowMajorTies) {
  for (std::uint64_t seed = 300; seed < 340; ++seed) {
    const GridMap m = sim::testutil::random_map(25, 20, 0.25, seed);
    if (m.count_free() == 0)
      continue;
    const Cell s = sim::testutil::random_free_cell(m, seed);
    const DistanceField f(m, s);
    Rng rng(seed);
    std::vector<std::uint8_t> wanted(m.size(), 0);
    for (std::size_t i = 0; i < m.size(); ++i)
      wanted[i] = rng.bernoulli(0.02) ? 1 : 0;
    std::size_t best = m.size();
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (wanted[i] && f.distance(i) < kUnreachable &&
          (best == m.size() || f.distance(i) < f.distance(best))) {
        best = i;
      }
    }
    const std::vector<Cell> path =
        nearest_path(m, s, [&](std::size_t i) { return wanted[i] != 0; });
    if (best == m.size()) {
      ASSERT_TRUE(path.empty()) << sim::testutil::describe(m, seed);
    } else {
      ASSERT_EQ(path, f.path_to(m.cell(best))) << sim::testutil::describe(m, seed);
    }
  }
  const GridMap one(1, 1, Occupancy::kFree);
  EXPECT_THAT(nearest_path(one, {0, 0}, [](std::size_t) { return true; }),
              ::testing::ElementsAre(Cell{0, 0}));
  EXPECT_TRUE(nearest_path(one, {0, 0}, [](std::size_t) { return false; }).empty());
}

TEST(NearestUnmarkedPath, EqualsTheReferenceDijkstraOnRandomMapsAndMarks) {
  // The nearest cell unmarked in both masks, its distance and its path, against the reference
  // Dijkstra's field: the first such cell in (distance, row-major index) order. Mark densities
  // from sparse to nearly full (long searches, many equal distances), several searches on one
  // thread's scratch in a row (each must leave it clean for the next, on any map size).
  std::uint64_t seed = 0;
  int found = 0;
  for (const GridMap& m : reference_maps()) {
    ++seed;
    const std::vector<Cell> free = m.free_cells();
    if (free.empty())
      continue;
    const MotionGrid grid(m);
    Rng rng(seed + 900);
    for (int trial = 0; trial < 6; ++trial) {
      const Cell s = free[rng.uniform_index(free.size())];
      const testing::ReferenceField r = testing::reference_field(m, s);
      const double density = std::array{0.0, 0.5, 0.9, 0.97, 0.995, 1.0}[trial];
      std::vector<std::uint8_t> a(grid.padded_size(), 0);
      std::vector<std::uint8_t> b(grid.padded_size(), 0);
      for (std::size_t i = 0; i < m.size(); ++i) {
        (rng.bernoulli(0.5) ? a : b)[grid.padded(i)] = rng.bernoulli(density) ? 1 : 0;
      }
      std::size_t best = m.size();
      for (std::size_t i = 0; i < m.size(); ++i) {
        const std::uint32_t p = grid.padded(i);
        if (a[p] == 0 && b[p] == 0 && r.distance[i] < kUnreachable &&
            (best == m.size() || r.distance[i] < r.distance[best])) {
          best = i;  // row-major ties: the first index of the least distance
        }
      }
      const std::vector<Cell> path = nearest_unmarked_path(grid, s, a, b);
      if (best == m.size()) {
        ASSERT_TRUE(path.empty()) << "from (" << s.x << ", " << s.y << ")\n" << m.to_ascii();
        continue;
      }
      ++found;
      ASSERT_EQ(path, r.path_to(m.cell(best)))
          << "from (" << s.x << ", " << s.y << "), density " << density << "\n"
          << m.to_ascii();
      // A whole field between two searches shares the scratch too.
      if (trial == 2) {
        const DistanceField f(grid, s);
        ASSERT_EQ(f.distance(best), r.distance[best]);
      }
    }
  }
  EXPECT_GT(found, 100);
}

TEST(DistanceCache, FindNeverComputes) {
  const GridMap m(6, 6, Occupancy::kFree);
  DistanceCache cache(m, 4);
  EXPECT_EQ(cache.find({1, 1}), nullptr);
  EXPECT_EQ(cache.computed(), 0u);
  const DistanceField& f = cache.field({1, 1});
  EXPECT_EQ(cache.find({1, 1}), &f);
  EXPECT_EQ(cache.computed(), 1u);
}

TEST(DistanceCache, ComputesOnceAndEvictsLeastRecentlyUsed) {
  const GridMap m(10, 10, Occupancy::kFree);
  DistanceCache cache(m, 2);
  EXPECT_EQ(&cache.map(), &m);
  const Cell a{0, 0};
  const Cell b{5, 5};
  const Cell c{9, 9};
  EXPECT_EQ(cache.field(a).source(), a);
  EXPECT_EQ(cache.field(a).source(), a);
  EXPECT_EQ(cache.computed(), 1u);
  cache.field(b);
  EXPECT_EQ(cache.computed(), 2u);
  cache.field(a);  // a is now the most recent; b is evicted next
  cache.field(c);
  EXPECT_EQ(cache.computed(), 3u);
  cache.field(a);
  EXPECT_EQ(cache.computed(), 3u);
  cache.field(b);
  EXPECT_EQ(cache.computed(), 4u);
}

TEST(DistanceCache, DistanceReusesEitherEndAndSharedFieldsOutliveEviction) {
  const GridMap m = sim::testutil::random_map(25, 25, 0.2, 5);
  const std::vector<Cell> free = m.free_cells();
  const Cell a = free.front();
  const Cell b = free.back();
  DistanceCache cache(m, 1);
  const std::shared_ptr<const DistanceField> fa = cache.shared_field(a);
  EXPECT_EQ(cache.distance(b, a), fa->distance(b));  // served by a's field
  EXPECT_EQ(cache.computed(), 1u);
  EXPECT_EQ(cache.distance(b, a), DistanceField(m, b).distance(a));
  cache.field(b);  // evicts a
  EXPECT_EQ(cache.computed(), 2u);
  EXPECT_EQ(fa->source(), a);  // still alive through the shared pointer
  EXPECT_EQ(cache.distance(a, b), cache.distance(b, a));
}

}  // namespace
}  // namespace magex::map
