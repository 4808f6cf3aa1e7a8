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
  /// Forgets what it kept about the last episode (called by planners that reuse a controller);
  /// it keeps only scratch space, so this does nothing today.
  void reset();

 private:
  std::vector<std::uint8_t> claimed_;         // per cell; all 0 between decisions
  std::vector<std::uint8_t> padded_claimed_;  // the same on the padded layout
  std::vector<std::uint32_t> claimed_list_;   // the cells set in claimed_
  std::vector<std::uint32_t> few_;            // the candidates, when they are few
  std::vector<int> order_;
};

}  // namespace magex::sim
