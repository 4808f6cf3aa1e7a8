// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "magex/plan/planner.hpp"

namespace magex::plan {

/// Coordinated frontier exploration on the grid: Burgard, Moors, Stachniss and Schneider 2005,
/// "Coordinated multi-robot exploration", IEEE Transactions on Robotics 21(3), 376-386.
///
/// Frontier cells are undetected reachable free cells 8-adjacent to a detected free cell. Every
/// frontier cell starts with utility U = 1. The targets of busy agents, and then each target
/// chosen in this round, reduce the utility of every frontier cell t' within the discount radius
/// R of the target t by P(d) = 1 - d / R, d the Euclidean distance (Burgard's linear visibility
/// estimate; R = frontier_discount_radius_cells, by default the sensor radius). Each idle agent in
/// turn (index order, as Burgard's sequential greedy assignment) takes the frontier cell
/// maximising U(t) - beta V(t) / V_max, where V(t) is the agent's path distance to t and V_max the
/// largest V over all frontier cells for that agent, so the cost term lies in [0, beta] like the
/// utility (Burgard normalise cost and utility to comparable ranges; this per-agent normalisation
/// is our reading). Ties go to the first cell in row-major order. An agent replans as soon as its
/// target is detected. Deviations: the map is known, so "explored" means "detected by the lidar"
/// rather than built from scans; the MAG-DQN paper prints the cost squared (beta V^2), which we do
/// not follow (Burgard's own rule is linear).
///
/// Variant kPaper ("frontier-paper") is the baseline as the MAG-DQN paper describes it (Section
/// III-C): the cost term squared, beta (V / V_max)^2, and each agent "moves to that target", i.e.
/// it keeps its frontier cell until it reaches it instead of replanning when the cell is seen.
///
/// The frontier is kept incrementally from the World's detection log (each newly detected cell
/// leaves it and adds its undetected reachable neighbours), so a decision costs the agents'
/// distance fields and a pass over the frontier, not a scan of the map.
class FrontierPlanner final : public Planner {
 public:
  enum class Variant { kBurgard, kPaper };
  explicit FrontierPlanner(const PlannerConfig& config, Variant variant = Variant::kBurgard)
      : config_(config), variant_(variant) {}
  std::string name() const override {
    return variant_ == Variant::kPaper ? "frontier-paper" : "frontier";
  }
  Capabilities capabilities() const override { return {}; }
  void reset(const Problem& problem) override;
  PlanResult plan(const sim::World& world, std::span<const int> idle_agents) override;
  bool on_agent_step(const sim::World& world, int agent) override;
  std::unique_ptr<Planner> clone() const override {
    return std::unique_ptr<Planner>(new FrontierPlanner(*this));
  }

 private:
  FrontierPlanner(const FrontierPlanner&) = default;
  /// Brings the frontier up to date with the world's detections.
  void sync(const sim::World& world);
  void add(std::uint32_t cell);
  void remove(std::uint32_t cell);

  PlannerConfig config_;
  Variant variant_;
  std::size_t log_cursor_ = 0;           // detection-log entries taken in
  std::vector<std::int32_t> slot_;       // per cell: its position in frontier_, or -1
  std::vector<std::uint32_t> frontier_;  // frontier cells, in no particular order
  std::vector<double> utility_;
  std::vector<char> is_idle_;
  std::vector<int> order_;
};

}  // namespace magex::plan
