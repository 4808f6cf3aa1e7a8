// SPDX-License-Identifier: MIT
// Property tests over seeded maps: every planner finishes with full coverage, never targets an
// obstacle or an unreachable cell, never beats the lower bound, and is deterministic.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "magex/map/distance_field.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/plan/lower_bound.hpp"
#include "magex/plan/planner.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"
#include "magex/sim/lidar.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

const std::vector<std::string> kPlanners = {"frontier", "frontier-paper", "graph-frontier",
                                            "hungarian", "mtsp", "nearest"};

struct Scenario {
  std::string kind;
  map::GridMap map;
  seg::RegionGraph graph;
  std::uint64_t seed = 0;
};

Scenario random_scenario(std::uint64_t seed) {
  Rng rng(mix_seed(11, {seed}));
  const int w = static_cast<int>(rng.uniform_int(8, 30));
  const int h = static_cast<int>(rng.uniform_int(6, 22));
  Scenario s{
      "random", testutil::random_connected_map(w, h, rng.uniform(0.0, 0.35), seed), {}, seed};
  s.graph = testutil::tile_region_graph(s.map, static_cast<int>(rng.uniform_int(3, 9)));
  return s;
}

Scenario floorplan_scenario(std::uint64_t seed) {
  map::FloorplanConfig fc;
  Rng rng(mix_seed(12, {seed}));
  fc.width_cells = static_cast<int>(rng.uniform_int(40, 70));
  fc.height_cells = static_cast<int>(rng.uniform_int(40, 60));
  Scenario s{"floorplan", map::generate_floorplan(fc, seed), {}, seed};
  s.graph = testutil::tile_region_graph(s.map, 10);
  return s;
}

// Runs every planner on the scenario and checks the properties; `agents` and the config vary.
void check_scenario(const Scenario& s, int agents, const PlannerConfig& config, int range) {
  if (s.map.count_free() == 0)
    return;
  const Cell start = testutil::random_free_cell(s.map, mix_seed(s.seed, {13}));
  const std::string where = s.kind + " " + to_string(config.explored_rule) + " fraction " +
                            std::to_string(config.explored_fraction) + " range " +
                            std::to_string(range) + ", " +
                            testutil::describe(s.seed, s.map, start, agents);
  sim::SimConfig sc;
  sc.sensor_range_cells = range;
  const sim::Lidar lidar(range);
  const double lb = makespan_lower_bound(s.map, lidar, start);
  const map::DistanceField reach(s.map, start);
  std::vector<std::pair<std::string, PlannerConfig>> runs;
  for (const std::string& name : kPlanners)
    runs.emplace_back(name, config);
  PlannerConfig idle_only = config;
  idle_only.hungarian_reassign_all = false;
  runs.emplace_back("hungarian", idle_only);
  for (const auto& [name, run_config] : runs) {
    SCOPED_TRACE(name + (run_config.hungarian_reassign_all ? "" : " (idle agents only)") + " on " +
                 where);
    const sim::EpisodeResult r =
        testutil::run_trial(name, run_config, s.map, &s.graph, start, agents, s.seed, sc);
    ASSERT_EQ(r.status, sim::EpisodeStatus::kCovered);
    EXPECT_DOUBLE_EQ(r.coverage, 1.0);
    for (const sim::DecisionRecord& d : r.decision_log) {
      ASSERT_TRUE(s.map.is_free(d.target))
          << "agent " << d.agent << " sent to (" << d.target.x << ", " << d.target.y << ")";
      ASSERT_TRUE(reach.reachable(d.target))
          << "agent " << d.agent << " sent to (" << d.target.x << ", " << d.target.y << ")";
    }
    EXPECT_LE(lb, r.makespan + 1e-9);
  }
}

TEST(PlannerProperties, FinishRandomMapsWithFullCoverage) {
  PlannerConfig config;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    const Scenario s = random_scenario(seed);
    const int agents = 1 + static_cast<int>(seed % 6);
    config.explored_rule =
        seed % 2 == 0 ? ExploredRule::kSegmentDetected : ExploredRule::kCentreVisited;
    check_scenario(s, agents, config, 2 + static_cast<int>(seed % 9));
  }
}

TEST(PlannerProperties, FrontierTargetsFinishRandomMapsAndFloorPlans) {
  // Both re-decide rules, both explored rules, a fraction below 1 (clean-up) now and then.
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    PlannerConfig config;
    config.graph_target = GraphTarget::kFrontier;
    config.graph_redecide = seed % 2 == 0 ? GraphRedecide::kSeen : GraphRedecide::kExplored;
    config.explored_rule =
        (seed / 2) % 2 == 0 ? ExploredRule::kSegmentDetected : ExploredRule::kCentreVisited;
    if (seed % 5 == 4)
      config.explored_fraction = 0.6;
    check_scenario(random_scenario(200 + seed), 1 + static_cast<int>(seed % 6), config,
                   2 + static_cast<int>(seed % 9));
  }
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    PlannerConfig config;
    config.graph_target = GraphTarget::kFrontier;
    config.graph_redecide = seed == 1 ? GraphRedecide::kExplored : GraphRedecide::kSeen;
    for (int agents : {1, 5, 10})
      check_scenario(floorplan_scenario(seed), agents, config, 10);
  }
}

TEST(PlannerProperties, FinishWhenNodesCountExploredEarly) {
  // A fraction below 1 marks nodes explored with cells undetected: the clean-up must finish.
  PlannerConfig config;
  config.explored_rule = ExploredRule::kSegmentDetected;
  config.explored_fraction = 0.5;
  for (std::uint64_t seed = 100; seed < 112; ++seed) {
    check_scenario(random_scenario(seed), 1 + static_cast<int>(seed % 4), config, 3);
  }
}

TEST(PlannerProperties, FinishGeneratedFloorPlansWithFullCoverage) {
  PlannerConfig config;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const Scenario s = floorplan_scenario(seed);
    for (int agents : {1, 4, 10}) {
      config.explored_rule = (seed + static_cast<std::uint64_t>(agents)) % 2 == 0
                                 ? ExploredRule::kSegmentDetected
                                 : ExploredRule::kCentreVisited;
      check_scenario(s, agents, config, 10);
    }
  }
}

TEST(PlannerProperties, FinishFloorPlansSegmentedByAlgorithmOne) {
  // The same properties with the region graph of the real segmenter (seg module, "art").
  const auto segmenter = seg::make_segmenter("art", seg::SegmenterConfig{});
  PlannerConfig config;
  for (std::uint64_t seed = 20; seed < 23; ++seed) {
    Scenario s = floorplan_scenario(seed);
    s.kind = "floorplan (art segments)";
    s.graph = seg::build_region_graph(s.map, segmenter->segment(s.map));
    check_scenario(s, 3 + static_cast<int>(seed % 5), config, 10);
  }
}

TEST(PlannerProperties, HandleTinyMaps) {
  PlannerConfig config;
  for (const char* ascii : {".\n", "..\n", "#.#\n", ".#.\n...\n"}) {
    Scenario s{"tiny", map::GridMap::from_ascii(ascii), {}, 0};
    s.graph = testutil::tile_region_graph(s.map, 1);
    for (int range : {0, 1})
      check_scenario(s, 3, config, range);
  }
}

TEST(PlannerProperties, SameSeedGivesTheSameTrace) {
  const Scenario s = floorplan_scenario(3);
  const Cell start = testutil::random_free_cell(s.map, 5);
  for (const std::string& name : kPlanners) {
    SCOPED_TRACE(name + ", " + testutil::describe(s.seed, s.map, start, 5));
    const sim::EpisodeResult a =
        testutil::run_trial(name, PlannerConfig{}, s.map, &s.graph, start, 5, 42);
    const sim::EpisodeResult b =
        testutil::run_trial(name, PlannerConfig{}, s.map, &s.graph, start, 5, 42);
    ASSERT_EQ(a.trace.size(), b.trace.size());
    for (std::size_t k = 0; k < a.trace.size(); ++k) {
      ASSERT_EQ(a.trace[k].agent, b.trace[k].agent) << k;
      ASSERT_EQ(a.trace[k].cell, b.trace[k].cell) << k;
      ASSERT_EQ(a.trace[k].t, b.trace[k].t) << k;
    }
    ASSERT_EQ(a.decision_log.size(), b.decision_log.size());
    EXPECT_EQ(a.makespan, b.makespan);
    EXPECT_EQ(a.mean_distance, b.mean_distance);
  }
}

TEST(PlannerProperties, LowerBoundHoldsAcrossManySeededTrials) {
  // Many starts on a few maps, all planners: the bound is never above a makespan (and not vacuous:
  // a start never sees a whole floor plan, so it is positive).
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const Scenario s = floorplan_scenario(10 + seed);
    for (std::uint64_t trial = 0; trial < 4; ++trial) {
      const Cell start = testutil::random_free_cell(s.map, mix_seed(seed, {trial}));
      const int agents = 1 + static_cast<int>((seed * 4 + trial) % 10);
      const double lb = makespan_lower_bound(s.map, sim::Lidar(10), start);
      SCOPED_TRACE("lower bound " + std::to_string(lb) + ", " +
                   testutil::describe(s.seed, s.map, start, agents));
      EXPECT_GT(lb, 0.0);
      for (const std::string& name : kPlanners) {
        const sim::EpisodeResult r =
            testutil::run_trial(name, PlannerConfig{}, s.map, &s.graph, start, agents, trial);
        EXPECT_LE(lb, r.makespan + 1e-9) << name;
      }
    }
  }
}

}  // namespace
}  // namespace magex::plan
