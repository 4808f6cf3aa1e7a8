// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/sim/episode.hpp"

namespace magex::sim {

/// The simple built-in planner: each idle agent, in index order, heads for the nearest (path
/// distance) undetected cell that no other agent is heading for; it replans when its target is
/// detected on the way. Deterministic.
class NearestUndetectedController final : public Controller {
 public:
  void decide(const World& world, std::span<const int> idle_agents,
              std::vector<Assignment>& out) override;
  bool should_replan(const World& world, int agent) override;

 private:
  std::vector<std::uint8_t> claimed_;  // per cell, reused from decision to decision
  std::vector<int> order_;
};

}  // namespace magex::sim
