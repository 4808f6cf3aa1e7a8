// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <span>
#include <string>

#include "magex/plan/planner.hpp"
#include "magex/sim/nearest_controller.hpp"

namespace magex::plan {

/// The simulator's built-in grid rule as a Planner (a greedy nearest-frontier reference in the
/// spirit of Yamauchi 1998, "Frontier-based exploration using multiple robots", Agents): each
/// idle agent in index order heads for the nearest undetected cell no other agent heads for, and
/// replans when that cell is detected. Forwards to sim::NearestUndetectedController.
class NearestPlanner final : public Planner {
 public:
  NearestPlanner() = default;
  std::string name() const override { return "nearest"; }
  Capabilities capabilities() const override { return {}; }
  void reset(const Problem& /*problem*/) override { controller_.reset(); }
  /// kNoFrontier when no agent got a target.
  PlanResult plan(const sim::World& world, std::span<const int> idle_agents) override;
  bool on_agent_step(const sim::World& world, int agent) override;
  /// A fresh planner: the rule keeps no per-episode state.
  std::unique_ptr<Planner> clone() const override { return std::make_unique<NearestPlanner>(); }

 private:
  sim::NearestUndetectedController controller_;
};

}  // namespace magex::plan
