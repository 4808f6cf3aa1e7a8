// SPDX-License-Identifier: MIT
#include "magex/sim/map_context.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/lidar.hpp"
#include "sim_test_util.hpp"

namespace magex::sim {
namespace {

std::vector<map::GridMap> context_maps() {
  std::vector<map::GridMap> maps;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    Rng rng(seed + 900);
    maps.push_back(testutil::random_map(static_cast<int>(rng.uniform_int(1, 35)),
                                        static_cast<int>(rng.uniform_int(1, 30)),
                                        rng.uniform(0.0, 0.5), seed));
  }
  map::FloorplanConfig fc;
  fc.width_cells = 60;
  fc.height_cells = 45;
  maps.push_back(map::generate_floorplan(fc, 2));
  return maps;
}

TEST(MapContext, VisibleSetsAreTheBresenhamRuleWithinTheComponent) {
  for (const int range : {0, 1, 4, 10}) {
    for (const map::GridMap& m : context_maps()) {
      const MapContext context(m, range);
      const Lidar lidar(range);
      for (const Cell p : m.free_cells()) {
        const std::vector<std::uint8_t> same = testutil::reachable_bfs(m, p);
        std::vector<std::size_t> expected;
        for (const Cell c : m.free_cells()) {
          if (same[m.index(c)] && is_visible(m, p, c, range))
            expected.push_back(m.index(c));
        }
        std::vector<std::size_t> got;
        context.for_each_visible(m.index(p), [&](std::size_t i) { got.push_back(i); });
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got, expected) << "range " << range << " from (" << p.x << ", " << p.y << ")\n"
                                 << m.to_ascii();
        ASSERT_EQ(context.visible_count(m.index(p)), expected.size());
      }
    }
  }
}

TEST(MapContext, ComponentsAreTheMotionComponents) {
  for (const map::GridMap& m : context_maps()) {
    const MapContext context(m, 3);
    for (const Cell p : m.free_cells()) {
      const std::vector<std::uint8_t> same = testutil::reachable_bfs(m, p);
      std::size_t count = 0;
      for (std::size_t i = 0; i < m.size(); ++i) {
        ASSERT_EQ(same[i] != 0, context.component(i) == context.component(m.index(p)))
            << m.to_ascii();
        count += same[i];
      }
      ASSERT_EQ(context.component_size(context.component(m.index(p))), count);
    }
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (!m.is_free(i)) {
        ASSERT_EQ(context.component(i), -1);
      }
    }
  }
}

TEST(MapContext, SharedContextsAreReusedForEqualMapsOnly) {
  const map::GridMap a(9, 7, map::Occupancy::kFree);
  map::GridMap b = a;  // a copy: the same context
  EXPECT_EQ(MapContext::shared(a, 4).get(), MapContext::shared(b, 4).get());
  EXPECT_NE(MapContext::shared(a, 4).get(), MapContext::shared(a, 5).get());
  b.set(Cell{3, 3}, map::Occupancy::kObstacle);
  const auto changed = MapContext::shared(b, 4);
  EXPECT_NE(changed.get(), MapContext::shared(a, 4).get());
  EXPECT_EQ(changed->map(), b);
  EXPECT_EQ(changed->component(b.index(Cell{3, 3})), -1);
}

}  // namespace
}  // namespace magex::sim
