// SPDX-License-Identifier: MIT
#include "magex/sim/world.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "magex/core/check.hpp"

namespace magex::sim {

World::World(const map::GridMap& map, const Lidar& lidar, Cell start, int num_agents)
    : map_(&map),
      lidar_(&lidar),
      context_(MapContext::shared(map, lidar.range_cells())),
      start_(start),
      distances_(context_->distances()) {
  initialise(start, num_agents);
}

World::World(std::shared_ptr<const MapContext> context, Cell start, int num_agents)
    : map_(&context->map()),
      lidar_(&context->lidar()),
      context_(std::move(context)),
      start_(start),
      distances_(context_->distances()) {
  initialise(start, num_agents);
}

void World::initialise(Cell start, int num_agents) {
  MAGEX_CHECK(map_->is_free(start));
  MAGEX_CHECK(num_agents >= 1);
  agents_.resize(static_cast<std::size_t>(num_agents));
  for (AgentState& a : agents_)
    a.position = start;
  detected_.assign(map_->size(), 0);
  padded_detected_.assign(context_->motion().padded_size(), 0);
  first_detected_.assign(map_->size(), std::numeric_limits<double>::infinity());
  // Only the start's motion component counts: free cells elsewhere can never be reached, so
  // they are neither counted nor marked detected (they are obstacles in the written map.pgm).
  start_component_ = context_->component(map_->index(start));
  free_count_ = context_->component_size(start_component_);
  detection_log_.reserve(free_count_);
}

std::size_t World::sense_from(Cell p) {
  const std::size_t pi = map_->index(p);
  std::size_t added = 0;
  const auto detect = [&](std::size_t index) {
    if ((detected_[index] & kDetected) == 0) {
      detected_[index] |= kDetected;
      first_detected_[index] = time_;
      detection_log_.push_back(static_cast<std::uint32_t>(index));
      padded_detected_[context_->motion().padded(index)] = 1;
      ++added;
    }
  };
  if (is_reachable(pi)) {
    if ((detected_[pi] & kSensed) != 0)
      return 0;
    context_->for_each_visible(pi, detect);
    detected_[pi] |= kSensed;
  } else {
    // A cell off the start's component (only a test or benchmark puts an agent there): the
    // lidar's own walk, keeping the reachable cells.
    lidar_->for_each_visible(*map_, p, [&](std::size_t index) {
      if (is_reachable(index))
        detect(index);
    });
  }
  detected_count_ += added;
  return added;
}

}  // namespace magex::sim
