// SPDX-License-Identifier: MIT
#include "magex/viz/episode_timeline.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "magex/core/error.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/nearest_controller.hpp"

namespace magex::viz {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt2 = std::sqrt(2.0);

const char* const kOpen = R"(
  #######
  #.....#
  #.....#
  #.....#
  #######
)";

// Agent 0 walks right from (1, 1) to (3, 1), waits there until t = 4, steps diagonally to (4, 2)
// and waits again; it set off on one more step at t = 6 and is 0.2 cells into it at the end
// (t = 6.2). Agent 1 stays at the start.
sim::EpisodeResult hand_episode(const map::GridMap& map) {
  sim::EpisodeResult e;
  e.trace = {{0, 0.0, {1, 1}},
             {1, 0.0, {1, 1}},
             {0, 1.0, {2, 1}},
             {0, 2.0, {3, 1}},
             {0, 4.0 + kSqrt2, {4, 2}}};
  e.end_time = 6.2;
  e.agent_distance = {2.0 + kSqrt2 + 0.2, 0.0};
  e.decision_log = {{0.0, 0, {3, 1}}, {0.0, 1, {1, 1}}, {4.0, 0, {5, 3}}};
  e.first_detected.assign(map.size(), kInf);
  e.first_detected[static_cast<std::size_t>(map.index({1, 1}))] = 0.0;
  e.first_detected[static_cast<std::size_t>(map.index({2, 1}))] = 0.0;
  e.first_detected[static_cast<std::size_t>(map.index({3, 1}))] = 1.0;
  e.first_detected[static_cast<std::size_t>(map.index({4, 2}))] = 4.0 + kSqrt2;
  return e;
}

class EpisodeTimelineTest : public ::testing::Test {
 protected:
  map::GridMap map_ = map::GridMap::from_ascii(kOpen);
  sim::EpisodeResult episode_ = hand_episode(map_);
  EpisodeTimeline timeline_{map_, episode_, 2};
};

TEST_F(EpisodeTimelineTest, AnAgentMovesAtOneCellPerUnitOfTime) {
  const AgentPose start = timeline_.pose(0, 0.0);
  EXPECT_EQ(start.cell, (Cell{1, 1}));
  EXPECT_FALSE(start.is_moving);
  const AgentPose half = timeline_.pose(0, 0.5);
  EXPECT_TRUE(half.is_moving);
  EXPECT_DOUBLE_EQ(half.position.x, 1.5);
  EXPECT_DOUBLE_EQ(half.position.y, 1.0);
  EXPECT_EQ(half.cell, (Cell{1, 1}));
  EXPECT_EQ(timeline_.pose(0, 1.0).cell, (Cell{2, 1}));
  EXPECT_DOUBLE_EQ(timeline_.pose(0, 1.75).position.x, 2.75);
}

TEST_F(EpisodeTimelineTest, AnIdleAgentWaitsUntilItsNextStepBegins) {
  // In (3, 1) from t = 2; the diagonal step into (4, 2) at 4 + sqrt 2 began at t = 4.
  for (double t : {2.0, 3.5, 4.0}) {
    const AgentPose p = timeline_.pose(0, t);
    EXPECT_FALSE(p.is_moving) << t;
    EXPECT_DOUBLE_EQ(p.position.x, 3.0) << t;
    EXPECT_DOUBLE_EQ(p.position.y, 1.0) << t;
  }
  const AgentPose mid = timeline_.pose(0, 4.0 + kSqrt2 / 2.0);
  EXPECT_NEAR(mid.position.x, 3.5, 1e-12);
  EXPECT_NEAR(mid.position.y, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(timeline_.distance(0, 3.5), 2.0);
  EXPECT_NEAR(timeline_.distance(0, 4.0 + kSqrt2 / 2.0), 2.0 + kSqrt2 / 2.0, 1e-12);
}

TEST_F(EpisodeTimelineTest, AfterTheLastCellTheAgentStaysButItsDistanceGrowsToTheResult) {
  const double t_last = 4.0 + kSqrt2;
  EXPECT_EQ(timeline_.pose(0, 6.2).cell, (Cell{4, 2}));
  EXPECT_FALSE(timeline_.pose(0, 6.2).is_moving);
  // The final 0.2 cells of a step in progress are counted from t = 6.0 on.
  EXPECT_NEAR(timeline_.distance(0, t_last), 2.0 + kSqrt2, 1e-12);
  EXPECT_NEAR(timeline_.distance(0, 6.0), 2.0 + kSqrt2, 1e-12);
  EXPECT_NEAR(timeline_.distance(0, 6.1), 2.0 + kSqrt2 + 0.1, 1e-12);
  EXPECT_NEAR(timeline_.distance(0, 6.2), episode_.agent_distance[0], 1e-12);
  EXPECT_NEAR(timeline_.distance(0, 100.0), episode_.agent_distance[0], 1e-12);
  EXPECT_DOUBLE_EQ(timeline_.distance(1, 6.2), 0.0);
  EXPECT_DOUBLE_EQ(timeline_.end_time(), 6.2);
}

TEST_F(EpisodeTimelineTest, TargetsShowFromTheDecisionUntilReachedOrReplaced) {
  EXPECT_EQ(timeline_.target(0, 0.0), (Cell{3, 1}));
  EXPECT_EQ(timeline_.target(0, 1.9), (Cell{3, 1}));
  EXPECT_EQ(timeline_.target(0, 2.0), std::nullopt);  // entered at t = 2
  EXPECT_EQ(timeline_.target(0, 3.9), std::nullopt);
  EXPECT_EQ(timeline_.target(0, 4.0), (Cell{5, 3}));
  EXPECT_EQ(timeline_.target(0, 1e9), (Cell{5, 3}));  // never reached
  // Agent 1 was sent where it stood: never shown.
  EXPECT_EQ(timeline_.target(1, 0.0), std::nullopt);
  ASSERT_EQ(timeline_.targets(0).size(), 2u);
  EXPECT_DOUBLE_EQ(timeline_.targets(0)[0].until, 2.0);
  EXPECT_EQ(timeline_.targets(0)[1].until, kInf);
}

TEST_F(EpisodeTimelineTest, CoverageCountsTheFreeCellsDetectedSoFar) {
  const double free = static_cast<double>(map_.count_free());
  EXPECT_DOUBLE_EQ(timeline_.coverage(0.0), 2.0 / free);
  EXPECT_DOUBLE_EQ(timeline_.coverage(0.99), 2.0 / free);
  EXPECT_DOUBLE_EQ(timeline_.coverage(1.0), 3.0 / free);
  EXPECT_DOUBLE_EQ(timeline_.coverage(10.0), 4.0 / free);
}

TEST_F(EpisodeTimelineTest, EntriesAreSortedPerAgent) {
  ASSERT_EQ(timeline_.path(0).size(), 4u);
  EXPECT_EQ(timeline_.path(0)[3].cell, (Cell{4, 2}));
  EXPECT_EQ(timeline_.entered_count(0, 1.99), 2u);
  EXPECT_EQ(timeline_.entered_count(0, 2.0), 3u);
  EXPECT_EQ(timeline_.path(1).size(), 1u);
}

TEST(EpisodeTimeline, MatchesARealEpisodeAtItsEnd) {
  const map::GridMap map = map::GridMap::from_ascii(R"(
    ############
    #....#.....#
    #....#.....#
    #..........#
    #....#.....#
    ############
  )");
  sim::NearestUndetectedController controller;
  sim::SimConfig config;
  config.sensor_range_cells = 2;
  const sim::EpisodeResult e = sim::run_episode(map, {1, 1}, 3, controller, config);
  ASSERT_EQ(e.status, sim::EpisodeStatus::kCovered);
  const EpisodeTimeline timeline(map, e, 3);
  EXPECT_DOUBLE_EQ(timeline.end_time(), e.end_time);
  EXPECT_NEAR(timeline.coverage(e.end_time), e.coverage, 1e-12);
  EXPECT_LT(timeline.coverage(e.end_time / 2.0), e.coverage);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(timeline.distance(a, e.end_time), e.agent_distance[static_cast<std::size_t>(a)],
                1e-9)
        << "agent " << a;
    // At every entry time the agent is in the entered cell.
    for (const sim::TraceEntry& entry : timeline.path(a)) {
      const AgentPose p = timeline.pose(a, entry.t);
      EXPECT_EQ(p.cell, entry.cell);
      EXPECT_DOUBLE_EQ(p.position.x, entry.cell.x);
      EXPECT_DOUBLE_EQ(p.position.y, entry.cell.y);
    }
  }
}

TEST(EpisodeTimeline, RejectsTracesThatDoNotFit) {
  const map::GridMap map = map::GridMap::from_ascii(kOpen);
  sim::EpisodeResult e;
  e.trace = {{0, 0.0, {1, 1}}, {0, 1.0, {3, 1}}};
  try {
    EpisodeTimeline(map, e, 1);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("(1, 1) and (3, 1)"));
    EXPECT_THAT(error.what(), HasSubstr("not 8-neighbours"));
  }
  e.trace = {{0, 1.0, {1, 1}}};
  EXPECT_THROW(EpisodeTimeline(map, e, 1), ConfigError);
  e.trace = {{0, 0.0, {1, 1}}, {2, 0.0, {1, 1}}};
  try {
    EpisodeTimeline(map, e, 2);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("agent 2 is outside [0, 2)"));
  }
  e.trace = {{0, 0.0, {40, 1}}};
  EXPECT_THROW(EpisodeTimeline(map, e, 1), ConfigError);
  e.trace = {{0, 0.0, {1, 1}}};
  e.first_detected = {0.0};
  EXPECT_THROW(EpisodeTimeline(map, e, 1), ConfigError);
}

}  // namespace
}  // namespace magex::viz
