// SPDX-License-Identifier: MIT
#include "magex/sim/world.hpp"

#include <algorithm>
#include <limits>

#include "magex/core/check.hpp"

namespace magex::sim {
namespace {

// Distance fields cost 12 bytes a cell; keep the cache under about 64 MiB whatever the map size,
// but never below a handful of fields.
std::size_t cache_capacity(const map::GridMap& map) {
  constexpr std::size_t kBudgetBytes = std::size_t{64} << 20;
  const std::size_t per_field = std::max<std::size_t>(map.size() * 12, 1);
  return std::clamp<std::size_t>(kBudgetBytes / per_field, 8, 256);
}

}  // namespace

World::World(const map::GridMap& map, const Lidar& lidar, Cell start, int num_agents)
    : map_(&map),
      lidar_(&lidar),
      start_(start),
      agents_(static_cast<std::size_t>(std::max(num_agents, 0))),
      detected_(map.size(), 0),
      first_detected_(map.size(), std::numeric_limits<double>::infinity()),
      distances_(map, cache_capacity(map)) {
  MAGEX_CHECK(map.is_free(start));
  MAGEX_CHECK(num_agents >= 1);
  for (AgentState& a : agents_)
    a.position = start;
  // Only the start's motion component counts: free cells elsewhere can never be reached, so
  // they are neither counted nor marked detected (they are obstacles in the written map.pgm).
  const map::DistanceField& field = distances_.field(start);
  reachable_.assign(map.size(), 0);
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (field.distance(i) < map::kUnreachable) {
      reachable_[i] = 1;
      ++free_count_;
    }
  }
}

std::size_t World::sense_from(Cell p) {
  std::size_t added = 0;
  lidar_->for_each_visible(*map_, p, [&](std::size_t index) {
    if (detected_[index] == 0 && reachable_[index] != 0) {
      detected_[index] = 1;
      first_detected_[index] = time_;
      ++added;
    }
  });
  detected_count_ += added;
  return added;
}

}  // namespace magex::sim
