// SPDX-License-Identifier: MIT
#include "magex/plan/planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/sim/lidar.hpp"
#include "plan_test_util.hpp"

namespace magex::plan {
namespace {

using ::testing::HasSubstr;

template <typename F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected ConfigError";
  return {};
}

TEST(ExploredRule, RoundTripsThroughItsName) {
  EXPECT_EQ(to_string(ExploredRule::kCentreVisited), "centre");
  EXPECT_EQ(to_string(ExploredRule::kSegmentDetected), "segment");
  EXPECT_EQ(parse_explored_rule("centre"), ExploredRule::kCentreVisited);
  EXPECT_EQ(parse_explored_rule("segment"), ExploredRule::kSegmentDetected);
}

TEST(ExploredRule, ParseRejectsUnknownNames) {
  const std::string msg = config_error([] { parse_explored_rule("center"); });
  EXPECT_THAT(msg, HasSubstr("explored_rule"));
  EXPECT_THAT(msg, HasSubstr("'center'"));
  EXPECT_THAT(msg, HasSubstr("'centre', 'segment' or 'cells'"));
}

TEST(PlannerConfig, DefaultsAreValid) {
  EXPECT_NO_THROW(PlannerConfig{}.validate());
}

TEST(PlannerConfig, RejectsExploredFractionOutsideUnitInterval) {
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    PlannerConfig c;
    c.explored_fraction = bad;
    const std::string msg = config_error([&] { c.validate(); });
    EXPECT_THAT(msg, HasSubstr("'explored_fraction'"));
    EXPECT_THAT(msg, HasSubstr("must be in (0, 1]"));
  }
  PlannerConfig ok;
  ok.explored_fraction = 1.0;
  EXPECT_NO_THROW(ok.validate());
}

TEST(PlannerConfig, RejectsNegativeOrNonFiniteBeta) {
  for (double bad : {-1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    PlannerConfig c;
    c.frontier_beta = bad;
    const std::string msg = config_error([&] { c.validate(); });
    EXPECT_THAT(msg, HasSubstr("'frontier_beta'"));
    EXPECT_THAT(msg, HasSubstr(">= 0"));
  }
  PlannerConfig zero;
  zero.frontier_beta = 0.0;
  EXPECT_NO_THROW(zero.validate());
}

TEST(PlannerConfig, RejectsNonPositiveDiscountRadius) {
  PlannerConfig c;
  c.frontier_discount_radius_cells = 0.0;
  const std::string msg = config_error([&] { c.validate(); });
  EXPECT_EQ(msg, "option 'frontier_discount_radius_cells' = 0: must be finite and > 0");
}

TEST(PlannerConfig, RejectsNegativeMtspIterations) {
  PlannerConfig c;
  c.mtsp_iterations = -3;
  EXPECT_EQ(config_error([&] { c.validate(); }), "option 'mtsp_iterations' = -3: must be >= 0");
}

TEST(PlannerRegistry, ListsTheBuiltInPlannersSorted) {
  EXPECT_EQ(PlannerRegistry::instance().names(),
            (std::vector<std::string>{"frontier", "frontier-paper", "graph-frontier", "hungarian",
                                      "mtsp", "nearest", "rollout"}));
}

TEST(PlannerRegistry, UnknownNameListsTheKnownOnes) {
  const std::string msg =
      config_error([] { (void)PlannerRegistry::instance().create("hungarain", PlannerConfig{}); });
  EXPECT_EQ(msg,
            "unknown planner 'hungarain'; known: frontier, frontier-paper, graph-frontier, "
            "hungarian, mtsp, nearest, rollout");
}

TEST(PlannerRegistry, CreatesEachPlannerUnderItsOwnName) {
  PlannerRegistry& registry = PlannerRegistry::instance();
  for (const std::string& name : registry.names()) {
    auto planner = registry.create(name, PlannerConfig{});
    ASSERT_NE(planner, nullptr);
    EXPECT_EQ(planner->name(), name);
    EXPECT_FALSE(registry.description(name).empty()) << name;
    EXPECT_TRUE(registry.contains(name));
    const bool graph = name != "frontier" && name != "frontier-paper" && name != "nearest";
    EXPECT_EQ(planner->capabilities().needs_region_graph, graph) << name;
    EXPECT_FALSE(planner->capabilities().learned) << name;
  }
  EXPECT_FALSE(registry.contains("hungarain"));
}

TEST(PlannerRegistry, CreateValidatesTheConfig) {
  PlannerConfig c;
  c.explored_fraction = 2.0;
  EXPECT_THAT(config_error([&] { (void)PlannerRegistry::instance().create("hungarian", c); }),
              HasSubstr("'explored_fraction'"));
}

// A planner that hands agent 0 a fixed target and reports a fixed status.
class FixedPlanner final : public Planner {
 public:
  FixedPlanner(PlanStatus status, Cell target) : status_(status), target_(target) {}
  std::string name() const override { return "fixed"; }
  Capabilities capabilities() const override { return {}; }
  void reset(const Problem&) override {}
  PlanResult plan(const sim::World&, std::span<const int> idle) override {
    PlanResult r;
    r.status = status_;
    if (!idle.empty())
      r.assignments.push_back({idle[0], target_});
    ++calls;
    return r;
  }
  bool on_agent_step(const sim::World&, int agent) override {
    stepped.push_back(agent);
    return false;
  }
  int calls = 0;
  std::vector<int> stepped;

 private:
  PlanStatus status_;
  Cell target_;
};

TEST(PlannerRegistry, AddReplacesAndExtends) {
  PlannerRegistry& registry = PlannerRegistry::instance();
  registry.add("zz-test", "first", [](const PlannerConfig&) {
    return std::make_unique<FixedPlanner>(PlanStatus::kOk, Cell{0, 0});
  });
  registry.add("zz-test", "second", [](const PlannerConfig&) {
    return std::make_unique<FixedPlanner>(PlanStatus::kOk, Cell{0, 0});
  });
  EXPECT_EQ(registry.description("zz-test"), "second");
  EXPECT_EQ(registry.names().back(), "zz-test");
  EXPECT_EQ(registry.create("zz-test", PlannerConfig{})->name(), "fixed");
  EXPECT_TRUE(registry.remove("zz-test"));
  EXPECT_FALSE(registry.remove("zz-test"));
  EXPECT_FALSE(registry.contains("zz-test"));
}

TEST(PlannerController, ForwardsAssignmentsAndRecordsTheStatus) {
  const map::GridMap m = map::GridMap::from_ascii(".....\n");
  const sim::Lidar lidar(1);
  sim::World world(m, lidar, Cell{0, 0}, 2);
  FixedPlanner planner(PlanStatus::kNoFrontier, Cell{4, 0});
  PlannerController controller(planner);
  EXPECT_EQ(controller.last_status(), PlanStatus::kOk);
  std::vector<sim::Assignment> out = {{1, Cell{2, 0}}};
  const std::vector<int> idle = {0};
  controller.decide(world, idle, out);
  ASSERT_EQ(out.size(), 2u);  // appended, what was there is kept
  EXPECT_EQ(out[1].agent, 0);
  EXPECT_EQ(out[1].target, (Cell{4, 0}));
  EXPECT_EQ(controller.last_status(), PlanStatus::kNoFrontier);
  EXPECT_FALSE(controller.should_replan(world, 1));
  EXPECT_EQ(planner.stepped, (std::vector<int>{1}));
}

TEST(PlannerController, RunsAWholeEpisode) {
  const map::GridMap m = map::GridMap::from_ascii("..........\n");
  FixedPlanner planner(PlanStatus::kOk, Cell{9, 0});
  PlannerController controller(planner);
  sim::SimConfig sc;
  sc.sensor_range_cells = 2;
  const sim::EpisodeResult r = sim::run_episode(m, Cell{0, 0}, 1, controller, sc);
  EXPECT_EQ(r.status, sim::EpisodeStatus::kCovered);
  EXPECT_DOUBLE_EQ(r.makespan, 7.0);  // cell 9 is seen from cell 7
  EXPECT_EQ(planner.calls, 1);
  EXPECT_EQ(planner.stepped.size(), 6u);  // steps 1..6; the covering step ends the episode
}

TEST(PlanResult, ConvertsToTrueOnlyWhenOk) {
  PlanResult r;
  EXPECT_TRUE(static_cast<bool>(r));
  r.status = PlanStatus::kNoFrontier;
  EXPECT_FALSE(static_cast<bool>(r));
  r.status = PlanStatus::kTimeout;
  EXPECT_FALSE(static_cast<bool>(r));
}

TEST(GraphPlanners, ResetWithoutAGraphNamesThePlanner) {
  const map::GridMap m = map::GridMap::from_ascii("...\n");
  for (const char* name : {"graph-frontier", "hungarian", "mtsp"}) {
    auto planner = PlannerRegistry::instance().create(name, PlannerConfig{});
    Problem p;
    p.map = &m;
    try {
      planner->reset(p);
      ADD_FAILURE() << name << ": expected PlanningError";
    } catch (const PlanningError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("planner '") + name + "'"));
      EXPECT_THAT(e.what(), HasSubstr("region graph"));
    }
  }
}

TEST(GraphPlanners, ResetRejectsAGraphOfAnotherSize) {
  const map::GridMap m = map::GridMap::from_ascii("...\n...\n");
  const map::GridMap other = map::GridMap::from_ascii("....\n");
  const seg::RegionGraph g = testutil::tile_region_graph(other, 2);
  auto planner = PlannerRegistry::instance().create("hungarian", PlannerConfig{});
  Problem p;
  p.map = &m;
  p.graph = &g;
  try {
    planner->reset(p);
    ADD_FAILURE() << "expected PlanningError";
  } catch (const PlanningError& e) {
    EXPECT_THAT(e.what(), HasSubstr("region graph is 4 x 1 cells, expected the map's 3 x 2"));
  }
}

}  // namespace
}  // namespace magex::plan
