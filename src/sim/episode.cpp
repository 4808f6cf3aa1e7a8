// SPDX-License-Identifier: MIT
#include "magex/sim/episode.hpp"

#include <memory>
#include <string>
#include <utility>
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

namespace {

EpisodeResult run(Simulation& simulation, Controller& controller) {
  std::vector<Assignment> out;
  while (!simulation.done()) {
    out.clear();
    controller.decide(simulation.world(), simulation.idle_agents(), out);
    simulation.step(out, &controller);
  }
  controller.on_episode_end(simulation.world());
  return simulation.take_result();
}

}  // namespace

EpisodeResult run_episode(const map::GridMap& map, Cell start, int num_agents,
                          Controller& controller, const SimConfig& config) {
  Simulation simulation(map, start, num_agents, config);
  return run(simulation, controller);
}

EpisodeResult run_episode(std::shared_ptr<const MapContext> context, Cell start, int num_agents,
                          Controller& controller, const SimConfig& config) {
  Simulation simulation(std::move(context), start, num_agents, config);
  return run(simulation, controller);
}

}  // namespace magex::sim
