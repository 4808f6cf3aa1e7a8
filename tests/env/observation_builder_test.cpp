// SPDX-License-Identifier: MIT
#include "magex/env/observation_builder.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "env_test_util.hpp"
#include "magex/plan/node_tracker.hpp"
#include "magex/sim/lidar.hpp"
#include "magex/sim/world.hpp"

namespace magex::env {
namespace {

using testutil::Corridor;

// Agent 0 stands in B (cell 4), agent 1 at cell 9 of D; a range-1 lidar has detected cells 3-5
// and 8-10, so the undetected cells are 0-2 (A), 6-7 (C) and 11-12 (D).
struct TwoAgents {
  Corridor corridor;
  sim::Lidar lidar{1};
  sim::World world{corridor.map, lidar, Cell{4, 0}, 2};
  plan::NodeTracker tracker;
  TwoAgents() {
    world.mutable_agent(1).position = Cell{9, 0};
    world.sense_from(Cell{4, 0});
    world.sense_from(Cell{9, 0});
    tracker.reset(corridor.map, corridor.graph, plan::ExploredRule::kSegmentDetected, 1.0);
    tracker.update(world);
  }
  std::vector<float> observe(FeatureSet set, int agent, std::vector<int> targets,
                             std::vector<int> pending = {}) {
    ObservationBuilder builder(set);
    builder.reset(corridor.graph);
    std::vector<float> x(static_cast<std::size_t>(4 * builder.width()));
    builder.build(world, tracker, targets, agent, pending, x);
    return x;
  }
};

// Columns 6 and 7 of paper+territory+frontier: the grid path distance from this agent, and
// from the nearest other agent, to the nearest undetected cell of each segment.
TEST(ObservationBuilder, FrontierColumnsAreDistancesToEachSegmentsNearestUndetectedCell) {
  TwoAgents s;
  const double scale = 1.0 / (kTerritoryUnits * 10.0 / 3.0);  // mean edge length 10/3 cells
  const auto cap = static_cast<float>(kTerritoryCap);
  const auto expect_columns = [&](int agent, const std::vector<double>& mine,
                                  const std::vector<double>& theirs) {
    SCOPED_TRACE(agent);
    const std::vector<float> x = s.observe(FeatureSet::kPaperTerritoryFrontier, agent, {-1, -1});
    ASSERT_EQ(x.size(), 32u);
    for (int v = 0; v < 4; ++v) {
      const auto k = static_cast<std::size_t>(v);
      EXPECT_FLOAT_EQ(x[k * 8 + 6], v == 1 ? cap : static_cast<float>(mine[k] * scale)) << v;
      EXPECT_FLOAT_EQ(x[k * 8 + 7], v == 1 ? cap : static_cast<float>(theirs[k] * scale)) << v;
    }
  };
  // B has nothing undetected: capped. Agent 0 to cells 2, 6, 11; agent 1 to cells 2, 7, 11.
  expect_columns(0, {2, 0, 2, 7}, {7, 0, 2, 2});
  expect_columns(1, {7, 0, 2, 2}, {2, 0, 2, 7});
}

// The one-hot: this agent's node, the nodes the others stand in, their targets as given and the
// pending choices count as "another agent"; B is explored (all its cells are detected).
TEST(ObservationBuilder, OneHotMarksOwnNodeOthersTheirTargetsAndPendingChoices) {
  TwoAgents s;
  const auto row = [](const std::vector<float>& x, int v) {
    return std::vector<float>(x.begin() + v * 4, x.begin() + v * 4 + 4);
  };
  using Row = std::vector<float>;
  const std::vector<float> plain = s.observe(FeatureSet::kPaper, 0, {-1, -1});
  EXPECT_EQ(row(plain, 0), (Row{1, 0, 0, 0}));  // A: unexplored
  EXPECT_EQ(row(plain, 1), (Row{0, 0, 0, 1}));  // B: agent 0's own node
  EXPECT_EQ(row(plain, 2), (Row{1, 0, 0, 0}));
  EXPECT_EQ(row(plain, 3), (Row{0, 0, 1, 0}));  // D: agent 1 stands in it
  const std::vector<float> marked = s.observe(FeatureSet::kPaper, 0, {-1, 0}, {2});
  EXPECT_EQ(row(marked, 0), (Row{0, 0, 1, 0}));  // agent 1's target
  EXPECT_EQ(row(marked, 2), (Row{0, 0, 1, 0}));  // a choice earlier in this event
  // Agent 1 sees agent 0 in B and itself in D.
  const std::vector<float> other = s.observe(FeatureSet::kPaper, 1, {-1, -1});
  EXPECT_EQ(row(other, 1), (Row{0, 0, 1, 0}));
  EXPECT_EQ(row(other, 3), (Row{0, 0, 0, 1}));
}

TEST(ObservationBuilder, MeanEdgeLengthIsTheDistanceUnitAtLeastOneCell) {
  const Corridor corridor;
  EXPECT_DOUBLE_EQ(mean_edge_length(corridor.graph), 10.0 / 3.0);
  seg::RegionGraph single = corridor.graph;
  single.edges.clear();
  EXPECT_DOUBLE_EQ(mean_edge_length(single), 1.0);
}

}  // namespace
}  // namespace magex::env
