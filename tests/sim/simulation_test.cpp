// SPDX-License-Identifier: MIT
#include "magex/sim/simulation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/nearest_controller.hpp"
#include "sim_test_util.hpp"

namespace magex::sim {
namespace {

using ::testing::ElementsAre;

TEST(Simulation, StartsAtADecisionEventWithEveryAgentIdle) {
  const map::GridMap corridor(12, 1, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  Simulation s(corridor, {0, 0}, 3, config);
  EXPECT_FALSE(s.done());
  EXPECT_THAT(s.idle_agents(), ElementsAre(0, 1, 2));
  EXPECT_EQ(s.world().time(), 0.0);
  EXPECT_EQ(s.world().detected_count(), 1u);
}

TEST(Simulation, IsDoneAtOnceWhenTheStartSeesEverything) {
  const map::GridMap room(3, 3, map::Occupancy::kFree);
  Simulation s(room, {1, 1}, 2, SimConfig{});
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.status(), EpisodeStatus::kCovered);
  EXPECT_TRUE(s.idle_agents().empty());
  EXPECT_EQ(s.take_result().decisions, 0);
}

TEST(Simulation, StepRunsToTheNextEventAtWhichAnAgentIsIdle) {
  const map::GridMap corridor(12, 1, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  Simulation s(corridor, {0, 0}, 2, config);
  const std::vector<Assignment> first{{0, {2, 0}}, {1, {5, 0}}};
  s.step(first);
  // Agent 0 arrives at t = 2 while agent 1 walks on; only agent 0 is idle.
  ASSERT_FALSE(s.done());
  EXPECT_EQ(s.world().time(), 2.0);
  EXPECT_THAT(s.idle_agents(), ElementsAre(0));
  EXPECT_EQ(s.world().agent(1).position, (Cell{2, 0}));
  // Nobody is given anything more: agent 1 arrives at t = 5, then both wait and it stalls.
  s.step({});
  EXPECT_EQ(s.world().time(), 5.0);
  EXPECT_THAT(s.idle_agents(), ElementsAre(0, 1));
  s.step({});
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.status(), EpisodeStatus::kStalled);
  const EpisodeResult r = s.take_result();
  EXPECT_THAT(r.agent_distance, ElementsAre(2.0, 5.0));
  EXPECT_EQ(r.decisions, 2);
  EXPECT_EQ(r.steps, 7);
}

TEST(Simulation, DecisionCapEndsTheEpisodeAfterTheAllowedAssignments) {
  const map::GridMap corridor(12, 1, map::Occupancy::kFree);
  SimConfig config;
  config.sensor_range_cells = 0;
  config.max_decisions = 1;
  Simulation s(corridor, {0, 0}, 2, config);
  const std::vector<Assignment> two{{0, {2, 0}}, {1, {5, 0}}};
  s.step(two);
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.status(), EpisodeStatus::kStepCap);
  EXPECT_EQ(s.take_result().decisions, 1);
}

// Driving the simulation by hand with a controller gives run_episode's result exactly.
TEST(Simulation, SteppedByHandEqualsRunEpisode) {
  map::FloorplanConfig plan;
  plan.width_cells = 60;
  plan.height_cells = 45;
  const map::GridMap m = map::generate_floorplan(plan, 4);
  const Cell start = testutil::random_free_cell(m, 11);
  SimConfig config;
  NearestUndetectedController a;
  const EpisodeResult expected = run_episode(m, start, 4, a, config);

  NearestUndetectedController b;
  Simulation s(m, start, 4, config);
  std::vector<Assignment> out;
  int events = 0;
  while (!s.done()) {
    out.clear();
    b.decide(s.world(), s.idle_agents(), out);
    s.step(out, &b);
    ++events;
  }
  const EpisodeResult got = s.take_result();
  EXPECT_GT(events, 4);
  EXPECT_EQ(got.status, expected.status);
  EXPECT_EQ(got.agent_distance, expected.agent_distance);
  EXPECT_EQ(got.decisions, expected.decisions);
  EXPECT_EQ(got.steps, expected.steps);
  ASSERT_EQ(got.trace.size(), expected.trace.size());
  for (std::size_t k = 0; k < got.trace.size(); ++k) {
    EXPECT_EQ(got.trace[k].cell, expected.trace[k].cell) << k;
    EXPECT_EQ(got.trace[k].t, expected.trace[k].t) << k;
  }
  EXPECT_EQ(got.first_detected, expected.first_detected);
}

// A copy taken at a decision event is an independent episode from there: continued with the
// same controller it ends exactly as the original does, and the original is untouched by it.
TEST(Simulation, CopiesContinueIndependentlyAndExactly) {
  map::FloorplanConfig plan;
  plan.width_cells = 60;
  plan.height_cells = 45;
  const map::GridMap m = map::generate_floorplan(plan, 6);
  const Cell start = testutil::random_free_cell(m, 3);
  SimConfig config;
  NearestUndetectedController whole;
  const EpisodeResult expected = run_episode(m, start, 3, whole, config);

  NearestUndetectedController controller;
  Simulation s(m, start, 3, config);
  std::vector<Assignment> out;
  for (int event = 0; event < 10 && !s.done(); ++event) {
    out.clear();
    controller.decide(s.world(), s.idle_agents(), out);
    s.step(out, &controller);
  }
  ASSERT_FALSE(s.done());
  const double copied_at = s.world().time();
  Simulation copy = s;
  EXPECT_EQ(&copy.world().context(), &s.world().context());  // shared, not copied
  const auto finish = [&](Simulation& sim) {
    NearestUndetectedController c;
    while (!sim.done()) {
      out.clear();
      c.decide(sim.world(), sim.idle_agents(), out);
      sim.step(out, &c);
    }
    return sim.take_result();
  };
  const EpisodeResult from_copy = finish(copy);
  EXPECT_EQ(s.world().time(), copied_at);  // the original has not moved
  const EpisodeResult from_original = finish(s);
  for (const EpisodeResult* r : {&from_copy, &from_original}) {
    EXPECT_EQ(r->agent_distance, expected.agent_distance);
    EXPECT_EQ(r->decisions, expected.decisions);
    EXPECT_EQ(r->steps, expected.steps);
    EXPECT_EQ(r->first_detected, expected.first_detected);
    ASSERT_EQ(r->trace.size(), expected.trace.size());
  }
}

TEST(Simulation, ContextConstructorChecksTheSensorRange) {
  const map::GridMap room(6, 6, map::Occupancy::kFree);
  const auto context = std::make_shared<const MapContext>(room, 3);
  SimConfig config;
  config.sensor_range_cells = 4;
  try {
    Simulation s(context, {1, 1}, 2, config);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_range_cells"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(3)"), std::string::npos);
  }
  config.sensor_range_cells = 3;
  Simulation ok(context, {1, 1}, 2, config);
  EXPECT_EQ(&ok.world().map(), &context->map());
}

}  // namespace
}  // namespace magex::sim
