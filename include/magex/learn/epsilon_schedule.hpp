// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

namespace magex::learn {

/// Linear interpolation over episodes: `start` at episode 0, `end` from episode `episodes` - 1
/// on (and for `episodes` <= 1). Shared by the epsilon and learning-rate schedules.
double linear_schedule(double start, double end, std::int64_t episodes, std::int64_t episode);

/// Linear exploration schedule: epsilon falls from `start` at episode 0 to `end` at episode
/// `episodes` - 1 and stays there (the paper: 0.95 to 0.05 over the training episodes).
struct EpsilonSchedule {
  double start = 0.95;
  double end = 0.05;
  std::int64_t episodes = 3000;  ///< length of the decay, in episodes
  /// Throws ConfigError for start or end outside [0, 1] or episodes < 1.
  void validate() const;
  /// Epsilon for a 0-based episode index; episodes past the decay get `end`.
  double value(std::int64_t episode) const;
};

}  // namespace magex::learn
