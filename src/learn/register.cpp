// SPDX-License-Identifier: MIT
#include "magex/learn/register.hpp"

#include <memory>

#include "magex/core/error.hpp"
#include "magex/plan/planner.hpp"

namespace magex::learn {

void register_planners() {
  plan::PlannerRegistry::instance().add(
      "magdqn", "MAG-DQN: graph-convolutional DQN policy over the region graph (needs --model)",
      [](const plan::PlannerConfig&) -> std::unique_ptr<plan::Planner> {
        throw PlanningError("magdqn: the planner is not built yet");
      });
}

}  // namespace magex::learn
