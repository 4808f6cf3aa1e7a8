// SPDX-License-Identifier: MIT
#include "magex/env/decision_rule.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "magex/core/error.hpp"

namespace magex::env {
namespace {

using ::testing::HasSubstr;
using Assigned = std::vector<std::pair<int, int>>;
using Valid = std::vector<std::uint8_t>;

// Four agents, five nodes. Agent 1 heads for node 4, agent 3 for node 0; agents 0 and 2 are
// idle. Unexplored: 0, 1, 3, 4; available (no busy agent targets them): 1, 3.
struct Event {
  std::vector<int> idle{0, 2};
  std::vector<int> available{1, 3};
  std::vector<int> unexplored{0, 1, 3, 4};
  std::vector<int> targets{-1, 4, -1, 0};
  DecisionTurns begin(DecisionRule rule) const {
    DecisionTurns t;
    t.begin(rule, idle, available, unexplored, targets, 5);
    return t;
  }
};

TEST(DecisionTurns, SequentialAsksEachIdleAgentInTurnWithoutTheNodesChosenBefore) {
  DecisionTurns t = Event{}.begin(DecisionRule::kSequential);
  Assigned assigned;
  ASSERT_TRUE(t.next());
  EXPECT_EQ(t.turn().agents, std::vector<int>{0});
  EXPECT_EQ(t.turn().idle, std::vector<int>{0});
  EXPECT_EQ(t.turn().valid, (Valid{0, 1, 0, 1, 0}));
  EXPECT_FALSE(t.turn().distinct);
  EXPECT_TRUE(t.turn().pending.empty());
  t.take(std::vector<int>{3}, assigned);
  ASSERT_TRUE(t.next());
  EXPECT_EQ(t.turn().agents, std::vector<int>{2});
  EXPECT_EQ(t.turn().valid, (Valid{0, 1, 0, 0, 0}));  // 3 went to agent 0
  EXPECT_EQ(t.turn().pending, std::vector<int>{3});
  t.take(std::vector<int>{1}, assigned);
  EXPECT_FALSE(t.next());
  EXPECT_EQ(assigned, (Assigned{{0, 3}, {2, 1}}));
}

TEST(DecisionTurns, SequentialSkipsAnAgentWithNoNodeLeft) {
  Event e;
  e.available = {1};
  DecisionTurns t = e.begin(DecisionRule::kSequential);
  Assigned assigned;
  ASSERT_TRUE(t.next());
  t.take(std::vector<int>{1}, assigned);
  EXPECT_FALSE(t.next());  // agent 2 waits
  EXPECT_EQ(assigned, (Assigned{{0, 1}}));
}

TEST(DecisionTurns, JointDecidesTheIdleAgentsTogetherOverTheAvailableNodes) {
  DecisionTurns t = Event{}.begin(DecisionRule::kJoint);
  ASSERT_TRUE(t.next());
  EXPECT_EQ(t.turn().agents, (std::vector<int>{0, 2}));
  EXPECT_EQ(t.turn().idle, (std::vector<int>{0, 2}));
  EXPECT_EQ(t.turn().valid, (Valid{0, 1, 0, 1, 0}));
  EXPECT_TRUE(t.turn().distinct);
  Assigned assigned;
  t.take(std::vector<int>{3, -1}, assigned);  // agent 2 gets no node and waits
  EXPECT_EQ(assigned, (Assigned{{0, 3}}));
  EXPECT_FALSE(t.next());
}

TEST(DecisionTurns, TeamReassignsEveryAgentOverEveryUnexploredNode) {
  DecisionTurns t = Event{}.begin(DecisionRule::kTeam);
  ASSERT_TRUE(t.next());
  EXPECT_EQ(t.turn().agents, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(t.turn().idle, (std::vector<int>{0, 2}));
  EXPECT_EQ(t.turn().valid, (Valid{1, 1, 0, 1, 1}));
  Assigned assigned;
  // Agent 1 keeps node 4 (no new target), agent 3 is sent to 1, agents 0 and 2 to 0 and 3.
  t.take(std::vector<int>{0, 4, 3, 1}, assigned);
  EXPECT_EQ(assigned, (Assigned{{0, 0}, {2, 3}, {3, 1}}));
  EXPECT_FALSE(t.next());
}

TEST(DecisionTurns, AnEventWithoutNodesOrAgentsHasNoTurn) {
  Event e;
  e.available.clear();
  EXPECT_FALSE(e.begin(DecisionRule::kJoint).next());
  EXPECT_FALSE(e.begin(DecisionRule::kSequential).next());
  e.idle.clear();
  e.available = {1, 3};
  EXPECT_FALSE(e.begin(DecisionRule::kJoint).next());
  EXPECT_TRUE(e.begin(DecisionRule::kTeam).next());  // the busy agents are re-decided
}

TEST(DecisionTurns, ChoicesTheTurnDoesNotAllowArePlanningErrorsNamingTheAgent) {
  Assigned assigned;
  DecisionTurns t = Event{}.begin(DecisionRule::kJoint);
  ASSERT_TRUE(t.next());
  EXPECT_THAT(
      [&] {
        t.take(std::vector<int>{0, 1}, assigned);
      },
      ::testing::ThrowsMessage<PlanningError>(
          HasSubstr("agent 0 chose node 0, which this turn does not offer")));
  EXPECT_THAT(
      [&] {
        t.take(std::vector<int>{3, 3}, assigned);
      },
      ::testing::ThrowsMessage<PlanningError>(
          HasSubstr("agents 0 and 2 both chose node 3, expected distinct nodes")));
  EXPECT_THAT([&] { t.take(std::vector<int>{3}, assigned); },
              ::testing::ThrowsMessage<PlanningError>(
                  HasSubstr("a turn of 2 agent(s) was given 1 choice(s)")));
  EXPECT_THAT(
      [&] {
        t.take(std::vector<int>{9, -1}, assigned);
      },
      ::testing::ThrowsMessage<PlanningError>(HasSubstr("chose node 9")));
  EXPECT_TRUE(assigned.empty());
}

TEST(DecisionTurns, SharedChoicesMaySendTwoAgentsToOneNodeButStillOnlyToValidOnes) {
  // A planner's answer as the simulator takes it (rollout sends two agents to one node).
  Assigned assigned;
  DecisionTurns t = Event{}.begin(DecisionRule::kJoint);
  ASSERT_TRUE(t.next());
  t.take(std::vector<int>{3, 3}, assigned, /*shared=*/true);
  EXPECT_EQ(assigned, (Assigned{{0, 3}, {2, 3}}));
  assigned.clear();
  EXPECT_THAT(
      [&] {
        t.take(std::vector<int>{0, 3}, assigned, /*shared=*/true);
      },
      ::testing::ThrowsMessage<PlanningError>(HasSubstr("agent 0 chose node 0")));
}

TEST(DecisionRule, NamesRoundTripAndAnUnknownOneIsAConfigErrorNamingTheKey) {
  for (DecisionRule r : {DecisionRule::kSequential, DecisionRule::kJoint, DecisionRule::kTeam})
    EXPECT_EQ(parse_decision_rule(to_string(r)), r);
  EXPECT_EQ(to_string(DecisionRule::kJoint), "joint");
  EXPECT_THAT([] { parse_decision_rule("greedy", "train_decision"); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("'train_decision' = greedy: must be 'sequential', 'joint' or 'team'")));
}

}  // namespace
}  // namespace magex::env
