// SPDX-License-Identifier: MIT
#include "magex/env/reward.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "magex/core/error.hpp"

namespace magex::env {
namespace {

constexpr std::pair<const char*, RewardKind> kRewards[] = {
    {"team", RewardKind::kTeam},
    {"agent", RewardKind::kAgent},
    {"distance", RewardKind::kDistance},
    {"team-distance", RewardKind::kTeamDistance},
    {"team-mean-distance", RewardKind::kTeamMeanDistance}};

}  // namespace

std::string to_string(RewardKind kind) {
  for (const auto& [name, value] : kRewards) {
    if (value == kind)
      return name;
  }
  return "?";
}

RewardKind parse_reward(const std::string& name) {
  std::string known;
  for (const auto& [text, value] : kRewards) {
    if (name == text)
      return value;
    known += (known.empty() ? "" : ", ") + std::string(text);
  }
  throw ConfigError("reward", name, "must be one of " + known);
}

void RewardConfig::validate() const {
  if (!(coverage_weight >= 0.0) || !std::isfinite(coverage_weight)) {
    throw ConfigError("coverage_weight", std::to_string(coverage_weight), "must be >= 0");
  }
  if (!std::isfinite(terminal_bonus)) {
    throw ConfigError("terminal_bonus", std::to_string(terminal_bonus), "must be finite");
  }
}

double RewardFunction::operator()(const Progress& start, const Progress& end, double bonus) const {
  const RewardKind kind = config_.kind;
  const bool team_walk = kind == RewardKind::kTeamDistance || kind == RewardKind::kTeamMeanDistance;
  double walked = team_walk ? (end.team_distance - start.team_distance) / distance_unit_
                            : (end.distance - start.distance) / distance_unit_;
  if (kind == RewardKind::kTeamMeanDistance)
    walked /= static_cast<double>(team_size_);
  double cells = 0.0;
  if (kind == RewardKind::kTeam)
    cells = end.team_cells - start.team_cells;
  if (kind == RewardKind::kAgent)
    cells = end.own_cells - start.own_cells;
  return -walked + config_.coverage_weight * cells / cell_unit_ + bonus;
}

}  // namespace magex::env
