// SPDX-License-Identifier: MIT
#include "magex/learn/register.hpp"

#include <memory>

#include "magex/learn/magdqn_planner.hpp"
#include "magex/plan/planner.hpp"

namespace magex::learn {

void register_planners() {
  plan::PlannerRegistry::instance().add(
      "magdqn",
      "MAG-DQN (Luo et al. 2019): greedy policy of a trained Chebyshev-GCN Q-network over the "
      "region graph; needs --model",
      [](const plan::PlannerConfig& config) -> std::unique_ptr<plan::Planner> {
        return std::make_unique<MagDqnPlanner>(config);
      });
}

}  // namespace magex::learn
