// SPDX-License-Identifier: MIT
#include "magex/sim/sim_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "magex/core/error.hpp"

namespace magex::sim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string validation_message(const SimConfig& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, DefaultsAreValid) {
  const SimConfig config;
  EXPECT_NO_THROW(config.validate());
  EXPECT_EQ(config.sensor_range_cells, 10);
  EXPECT_EQ(config.coverage_target, 1.0);
}

TEST(SimConfig, RejectsNegativeSensorRange) {
  SimConfig config;
  config.sensor_range_cells = -3;
  EXPECT_THAT(validation_message(config),
              AllOf(HasSubstr("sensor_range_cells"), HasSubstr("-3"), HasSubstr(">= 0")));
  config.sensor_range_cells = 0;
  EXPECT_NO_THROW(config.validate());
}

TEST(SimConfig, RejectsCoverageTargetOutsideZeroToOne) {
  SimConfig config;
  for (double bad : {0.0, -0.5, 1.5}) {
    config.coverage_target = bad;
    EXPECT_THAT(validation_message(config),
                AllOf(HasSubstr("coverage_target"), HasSubstr("(0, 1]")))
        << bad;
  }
  config.coverage_target = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(validation_message(config), HasSubstr("coverage_target"));
  config.coverage_target = 0.95;
  EXPECT_NO_THROW(config.validate());
}

TEST(SimConfig, RejectsNegativeCaps) {
  SimConfig config;
  config.max_steps = -1;
  EXPECT_THAT(validation_message(config), AllOf(HasSubstr("max_steps"), HasSubstr("-1")));
  config.max_steps = 0;
  config.max_decisions = -2;
  EXPECT_THAT(validation_message(config), AllOf(HasSubstr("max_decisions"), HasSubstr("-2")));
}

}  // namespace
}  // namespace magex::sim
