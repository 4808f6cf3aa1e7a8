// SPDX-License-Identifier: MIT
#include "magex/sim/nearest_controller.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "magex/map/grid_map.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/world.hpp"
#include "sim_test_util.hpp"

namespace magex::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::Field;

std::vector<Cell> targets(const std::vector<Assignment>& out) {
  std::vector<Cell> cells;
  for (const Assignment& a : out)
    cells.push_back(a.target);
  return cells;
}

TEST(NearestUndetectedController, PicksNearestUnclaimedCellsWithRowMajorTies) {
  const map::GridMap open(5, 5, map::Occupancy::kFree);
  const Lidar lidar(0);
  World world(open, lidar, {2, 2}, 5);
  world.sense_from({2, 2});
  NearestUndetectedController c;
  std::vector<Assignment> out;
  const std::vector<int> idle{0, 1, 2, 3, 4};
  c.decide(world, idle, out);
  EXPECT_THAT(targets(out),
              ElementsAre(Cell{2, 1}, Cell{1, 2}, Cell{3, 2}, Cell{2, 3}, Cell{1, 1}));
  EXPECT_THAT(out, ElementsAre(Field(&Assignment::agent, 0), Field(&Assignment::agent, 1),
                               Field(&Assignment::agent, 2), Field(&Assignment::agent, 3),
                               Field(&Assignment::agent, 4)));
}

TEST(NearestUndetectedController, SkipsTargetsOfBusyAgentsAndUsesPathDistance) {
  // (3, 0) behind the wall is 2 cells away as the crow flies, like (1, 2), and comes first in
  // row-major order, but it is far along a path.
  const map::GridMap m = map::GridMap::from_ascii(
      "..#......\n"
      "..#......\n"
      "..#......\n"
      ".........\n");
  const Lidar lidar(1);
  World world(m, lidar, {1, 0}, 2);
  world.sense_from({1, 0});
  NearestUndetectedController c;
  std::vector<Assignment> out;
  const std::vector<int> first{0};
  c.decide(world, first, out);
  ASSERT_THAT(targets(out), ElementsAre(Cell{0, 1}));  // sqrt(2), the nearest
  world.mutable_agent(0).target = out[0].target;
  out.clear();
  const std::vector<int> second{1};
  c.decide(world, second, out);
  EXPECT_THAT(targets(out), ElementsAre(Cell{1, 2}));
}

TEST(NearestUndetectedController, LeavesAgentsIdleWhenNothingIsLeft) {
  const map::GridMap m(3, 3, map::Occupancy::kFree);
  const Lidar lidar(5);
  World world(m, lidar, {1, 1}, 2);
  world.sense_from({1, 1});
  NearestUndetectedController c;
  std::vector<Assignment> out;
  const std::vector<int> idle{0, 1};
  c.decide(world, idle, out);
  EXPECT_TRUE(out.empty());
}

TEST(NearestUndetectedController, ReplansWhenItsTargetIsDetected) {
  const map::GridMap m(10, 1, map::Occupancy::kFree);
  const Lidar lidar(1);
  World world(m, lidar, {0, 0}, 1);
  world.sense_from({0, 0});
  NearestUndetectedController c;
  EXPECT_FALSE(c.should_replan(world, 0));  // idle: nothing to replan
  world.mutable_agent(0).target = Cell{3, 0};
  EXPECT_FALSE(c.should_replan(world, 0));
  world.set_time(1.0);
  world.sense_from({2, 0});
  EXPECT_TRUE(c.should_replan(world, 0));
}

// Checks every assignment against the rules planners must follow, then passes it on.
class CheckingController final : public Controller {
 public:
  void decide(const World& world, std::span<const int> idle,
              std::vector<Assignment>& out) override {
    const std::size_t before = out.size();
    inner_.decide(world, idle, out);
    std::vector<Cell> taken;
    for (const AgentState& a : world.agents()) {
      if (a.target)
        taken.push_back(*a.target);
    }
    for (std::size_t k = before; k < out.size(); ++k) {
      const Cell t = out[k].target;
      const std::size_t i = world.map().index(t);
      EXPECT_TRUE(world.map().is_free(t));
      EXPECT_TRUE(world.is_reachable(i));
      EXPECT_FALSE(world.is_detected(i));
      EXPECT_EQ(std::count(taken.begin(), taken.end(), t), 0);
      taken.push_back(t);
      ++assignments;
    }
  }
  bool should_replan(const World& world, int agent) override {
    return inner_.should_replan(world, agent);
  }
  int assignments = 0;

 private:
  NearestUndetectedController inner_;
};

TEST(NearestUndetectedController, NeverTargetsObstaclesUnreachableDetectedOrTakenCells) {
  for (std::uint64_t seed = 50; seed < 65; ++seed) {
    const map::GridMap m = testutil::random_map(25, 20, 0.3, seed);
    const Cell start = testutil::random_free_cell(m, seed);
    CheckingController c;
    SimConfig config;
    config.sensor_range_cells = 3;
    const EpisodeResult r = run_episode(m, start, 4, c, config);
    EXPECT_EQ(r.status, EpisodeStatus::kCovered) << testutil::describe(m, seed);
    EXPECT_EQ(c.assignments, r.decisions);
  }
}

}  // namespace
}  // namespace magex::sim
