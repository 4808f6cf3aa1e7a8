// SPDX-License-Identifier: MIT
#include "magex/learn/epsilon_schedule.hpp"

#include <algorithm>
#include <string>

#include "magex/core/error.hpp"

namespace magex::learn {

void EpsilonSchedule::validate() const {
  if (!(start >= 0.0 && start <= 1.0)) {
    throw ConfigError("epsilon_start", std::to_string(start), "must be in [0, 1]");
  }
  if (!(end >= 0.0 && end <= 1.0)) {
    throw ConfigError("epsilon_end", std::to_string(end), "must be in [0, 1]");
  }
  if (episodes < 1) {
    throw ConfigError("epsilon_episodes", std::to_string(episodes), "must be >= 1");
  }
}

double linear_schedule(double start, double end, std::int64_t episodes, std::int64_t episode) {
  if (episodes <= 1 || episode >= episodes - 1) return end;
  if (episode <= 0) return start;
  const double t = static_cast<double>(episode) / static_cast<double>(episodes - 1);
  return start + (end - start) * std::clamp(t, 0.0, 1.0);
}

double EpsilonSchedule::value(std::int64_t episode) const {
  return linear_schedule(start, end, episodes, episode);
}

}  // namespace magex::learn
