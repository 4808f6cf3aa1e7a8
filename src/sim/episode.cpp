// SPDX-License-Identifier: MIT
#include "magex/sim/episode.hpp"

#include <string>
#include <vector>

#include "magex/sim/simulation.hpp"

namespace magex::sim {

std::string to_string(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::kCovered:
      return "ok";
    case EpisodeStatus::kStepCap:
      return "step_cap";
    case EpisodeStatus::kStalled:
      return "stalled";
  }
  return "unknown";
}

EpisodeResult run_episode(const map::GridMap& map, Cell start, int num_agents,
                          Controller& controller, const SimConfig& config) {
  Simulation simulation(map, start, num_agents, config);
  std::vector<Assignment> out;
  while (!simulation.done()) {
    out.clear();
    controller.decide(simulation.world(), simulation.idle_agents(), out);
    simulation.step(out, &controller);
  }
  controller.on_episode_end(simulation.world());
  return simulation.take_result();
}

}  // namespace magex::sim
