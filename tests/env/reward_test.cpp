// SPDX-License-Identifier: MIT
#include "magex/env/reward.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "magex/core/error.hpp"

namespace magex::env {
namespace {

using ::testing::HasSubstr;

// A transition of agent 1 in a team of 4, with a distance unit of 2 cells and a cell unit of 5:
// it walked 6 cells (3 units), the team 20 (10 units); the team detected 30 cells (6 units), the
// agent 10 of them (2 units).
const Progress kStart{10.0, 40.0, 100.0, 7.0};
const Progress kEnd{16.0, 60.0, 130.0, 17.0};

double reward(RewardKind kind, double bonus = 0.0, double beta = 0.5) {
  RewardConfig c;
  c.kind = kind;
  c.coverage_weight = beta;
  return RewardFunction(c, 2.0, 5.0, 4)(kStart, kEnd, bonus);
}

TEST(RewardFunction, EachKindMeasuresItsShareOfTheTransition) {
  EXPECT_DOUBLE_EQ(reward(RewardKind::kTeam), -3.0 + 0.5 * 6.0);
  EXPECT_DOUBLE_EQ(reward(RewardKind::kAgent), -3.0 + 0.5 * 2.0);
  EXPECT_DOUBLE_EQ(reward(RewardKind::kDistance), -3.0);
  EXPECT_DOUBLE_EQ(reward(RewardKind::kTeamDistance), -10.0);
  EXPECT_DOUBLE_EQ(reward(RewardKind::kTeamMeanDistance), -10.0 / 4.0);
  // The bonus is added as it is; beta scales the cells only.
  EXPECT_DOUBLE_EQ(reward(RewardKind::kTeam, 1.5, 2.0), -3.0 + 2.0 * 6.0 + 1.5);
  EXPECT_DOUBLE_EQ(reward(RewardKind::kTeamDistance, 1.5, 2.0), -10.0 + 1.5);
}

TEST(RewardConfig, NamesRoundTripAndBadValuesAreConfigErrors) {
  for (RewardKind k : {RewardKind::kTeam, RewardKind::kAgent, RewardKind::kDistance,
                       RewardKind::kTeamDistance, RewardKind::kTeamMeanDistance})
    EXPECT_EQ(parse_reward(to_string(k)), k);
  EXPECT_THAT([] { parse_reward("tem"); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("must be one of team, agent, distance, team-distance, "
                            "team-mean-distance")));
  RewardConfig c;
  c.coverage_weight = -1.0;
  EXPECT_THAT([&] { c.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("coverage_weight")));
  c = RewardConfig{};
  c.terminal_bonus = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { c.validate(); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("terminal_bonus")));
}

}  // namespace
}  // namespace magex::env
