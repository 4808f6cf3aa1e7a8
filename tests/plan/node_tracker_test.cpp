// SPDX-License-Identifier: MIT
#include "magex/plan/node_tracker.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "magex/core/error.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/world.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

// Two rooms joined by a door at (5, 2); left room label 0, right room (and door) label 1.
const char* const kTwoRooms =
    "###########\n"
    "#....#....#\n"
    "#.........#\n"
    "#....#....#\n"
    "###########\n";

seg::RegionGraph two_room_graph(const map::GridMap& m) {
  std::vector<int> labels(m.size(), -1);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m.is_free(i))
      labels[i] = m.cell(i).x < 5 ? 0 : 1;
  }
  return testutil::graph_from_labels(m, labels);
}

TEST(NodeTracker, CentreRuleNeedsAVisit) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  const seg::RegionGraph g = two_room_graph(m);
  ASSERT_EQ(g.num_nodes(), 2);
  const sim::Lidar lidar(20);
  sim::World world(m, lidar, Cell{1, 1}, 1);
  world.sense_from(Cell{1, 1});
  NodeTracker t;
  t.reset(m, g, ExploredRule::kCentreVisited, 1.0);
  t.update(world);
  // The whole left room is seen, but its centre is not visited.
  EXPECT_EQ(t.detected_cells(0), t.segment_cells(0));
  EXPECT_FALSE(t.is_explored(0));
  EXPECT_EQ(t.num_unexplored(), 2);
  world.mutable_agent(0).position = g.nodes[0].centre;
  t.update(world);
  EXPECT_TRUE(t.is_centre_visited(0));
  EXPECT_TRUE(t.is_explored(0));
  EXPECT_EQ(t.unexplored_nodes(), (std::vector<int>{1}));
  EXPECT_EQ(t.node_at_centre(g.nodes[1].centre), 1);
  EXPECT_EQ(t.node_at_centre(Cell{0, 0}), -1);
}

TEST(NodeTracker, CellsRuleIgnoresCentreVisits) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  const seg::RegionGraph g = two_room_graph(m);
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{1, 1}, 1);
  NodeTracker segment;
  NodeTracker cells;
  segment.reset(m, g, ExploredRule::kSegmentDetected, 1.0);
  cells.reset(m, g, ExploredRule::kCellsDetected, 1.0);
  // Standing on the left centre with a one-cell lidar sees only part of the left room.
  world.mutable_agent(0).position = g.nodes[0].centre;
  world.sense_from(g.nodes[0].centre);
  segment.update(world);
  cells.update(world);
  ASSERT_LT(cells.detected_cells(0), cells.segment_cells(0));
  EXPECT_TRUE(segment.is_explored(0));  // the visit counts
  EXPECT_FALSE(cells.is_explored(0));   // the undetected cells keep it unexplored
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m.is_free(i) && m.cell(i).x < 5)
      world.sense_from(m.cell(i));
  }
  cells.update(world);
  EXPECT_EQ(cells.detected_cells(0), cells.segment_cells(0));
  EXPECT_TRUE(cells.is_explored(0));
}

TEST(NodeTracker, SegmentRuleCountsDetectedCells) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  const seg::RegionGraph g = two_room_graph(m);
  const sim::Lidar lidar(20);
  sim::World world(m, lidar, Cell{1, 1}, 1);
  world.sense_from(Cell{1, 1});
  NodeTracker t;
  t.reset(m, g, ExploredRule::kSegmentDetected, 1.0);
  t.update(world);
  EXPECT_EQ(t.segment_cells(0), 12);
  EXPECT_EQ(t.segment_cells(1), 13);
  EXPECT_TRUE(t.is_explored(0));
  EXPECT_FALSE(t.is_explored(1));
  // From (1, 1) the right room is seen only through the door row.
  EXPECT_GT(t.detected_cells(1), 0);
  EXPECT_LT(t.detected_cells(1), 13);
  EXPECT_FALSE(t.all_explored());
  // Stepping into the door sees the whole right room.
  world.mutable_agent(0).position = Cell{5, 2};
  world.sense_from(Cell{5, 2});
  t.update(world);
  EXPECT_EQ(t.detected_cells(1), 13);
  EXPECT_TRUE(t.all_explored());
}

TEST(NodeTracker, FractionLowersTheBar) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  const seg::RegionGraph g = two_room_graph(m);
  const sim::Lidar lidar(20);
  sim::World world(m, lidar, Cell{1, 1}, 1);
  world.sense_from(Cell{1, 1});
  NodeTracker strict;
  strict.reset(m, g, ExploredRule::kSegmentDetected, 1.0);
  strict.update(world);
  const double seen = static_cast<double>(strict.detected_cells(1)) / 13.0;
  NodeTracker lenient;
  lenient.reset(m, g, ExploredRule::kSegmentDetected, seen);
  lenient.update(world);
  EXPECT_FALSE(strict.is_explored(1));
  EXPECT_TRUE(lenient.is_explored(1));
}

TEST(NodeTracker, RecountsWhenStepsWereMissed) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  const seg::RegionGraph g = two_room_graph(m);
  const sim::Lidar lidar(2);
  sim::World world(m, lidar, Cell{1, 1}, 1);
  NodeTracker t;
  t.reset(m, g, ExploredRule::kSegmentDetected, 1.0);
  t.update(world);
  // Sensing from cells the tracker never saw the agent on.
  for (const Cell c : {Cell{3, 2}, Cell{6, 2}, Cell{9, 2}})
    world.sense_from(c);
  t.update(world);
  int sum = t.detected_cells(0) + t.detected_cells(1);
  EXPECT_EQ(static_cast<std::size_t>(sum), world.detected_count());
}

TEST(NodeTracker, UnusableCentresCountAsExplored) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  seg::RegionGraph g = two_room_graph(m);
  g.nodes[1].centre = Cell{5, 1};  // a wall
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{1, 1}, 1);
  NodeTracker t;
  t.reset(m, g, ExploredRule::kCentreVisited, 1.0);
  t.update(world);
  EXPECT_TRUE(t.is_explored(1));
  EXPECT_EQ(t.unexplored_nodes(), (std::vector<int>{0}));
}

TEST(NodeTracker, RejectsAGraphOfAnotherSize) {
  const map::GridMap m = map::GridMap::from_ascii(kTwoRooms);
  seg::RegionGraph g = two_room_graph(m);
  g.centre_distance.pop_back();
  NodeTracker t;
  EXPECT_THROW(t.reset(m, g, ExploredRule::kCentreVisited, 1.0), PlanningError);
}

}  // namespace
}  // namespace magex::plan
