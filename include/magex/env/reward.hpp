// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace magex::env {

/// The reward of a transition (the paper gives none). With d the distance the agent walked
/// between its two decisions (in units of the map's mean region-graph edge length) and c the
/// newly detected cells (in units of the mean segment size):
enum class RewardKind {
  kTeam,      ///< "team": -d + beta c, c counting every agent's detections in that interval
  kAgent,     ///< "agent": -d + beta c, c counting only this agent's own detections
  kDistance,  ///< "distance": -d; only the terminal bonus rewards finishing
  /// "team-distance": -D, D the distance the whole team walked in that interval (in mean edge
  /// lengths): every agent is charged for the team's walking, the objective of all of them.
  kTeamDistance,
  /// "team-mean-distance": -D / n, the team's walking in that interval divided by the team size
  /// n: the objective's own unit (distance per agent), so returns have one scale at every team
  /// size.
  kTeamMeanDistance,
};
/// "team", "agent", "distance", "team-distance" or "team-mean-distance".
std::string to_string(RewardKind kind);
/// Parses a reward name; throws ConfigError naming the key 'reward' and the known names.
RewardKind parse_reward(const std::string& name);

/// The reward settings.
struct RewardConfig {
  RewardKind kind = RewardKind::kDistance;
  double coverage_weight = 1.0;  ///< beta, >= 0
  double terminal_bonus = 1.0;   ///< added to every agent's last transition when all is explored
  /// Throws ConfigError naming the first bad field.
  void validate() const;
};

/// Where one agent's transition stands at a moment: what its reward is measured between.
struct Progress {
  double distance = 0.0;       ///< this agent's distance walked so far, cells
  double team_distance = 0.0;  ///< the team's distance walked so far, summed in agent order
  double team_cells = 0.0;     ///< cells detected so far by the team
  double own_cells = 0.0;      ///< cells detected so far credited to this agent (DetectionCredit)
};

/// The reward function: the reward of one agent's transition from its Progress at the decision
/// that opened it to its Progress at the one that closed it, in the map's units. One per episode
/// (the units are the map's). A value type.
class RewardFunction {
 public:
  RewardFunction() = default;
  /// `distance_unit`: mean region-graph edge length, cells; `cell_unit`: mean segment size, cells
  /// (both >= 1); `team_size` >= 1.
  RewardFunction(const RewardConfig& config, double distance_unit, double cell_unit, int team_size)
      : config_(config),
        distance_unit_(distance_unit),
        cell_unit_(cell_unit),
        team_size_(team_size) {}
  /// -walked + beta x cells / cell unit + bonus (see RewardKind); `bonus` is the terminal
  /// bonus when the transition ends with every node explored, else 0.
  double operator()(const Progress& start, const Progress& end, double bonus) const;
  const RewardConfig& config() const { return config_; }

 private:
  RewardConfig config_;
  double distance_unit_ = 1.0;
  double cell_unit_ = 1.0;
  int team_size_ = 1;
};

}  // namespace magex::env
