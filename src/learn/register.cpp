// SPDX-License-Identifier: MIT
#include "magex/learn/register.hpp"

#include <memory>

#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/product_model.hpp"
#include "magex/plan/planner.hpp"

namespace magex::learn {

void register_planners() {
  plan::PlannerRegistry::instance().add(
      "magdqn",
      "MAG-DQN (Luo et al. 2019): greedy policy of a trained Chebyshev-GCN Q-network over the "
      "region graph; --model, or the product model models/magdqn.json",
      [](const plan::PlannerConfig& config) -> std::unique_ptr<plan::Planner> {
        if (!config.model_path.empty())
          return std::make_unique<MagDqnPlanner>(config);
        plan::PlannerConfig with_model = config;
        with_model.model_path = product_model_path().string();
        return std::make_unique<MagDqnPlanner>(with_model);
      });
}

}  // namespace magex::learn
