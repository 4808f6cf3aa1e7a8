// SPDX-License-Identifier: MIT
#include "magex/sim/map_context.hpp"

#include <algorithm>
#include <mutex>

#include "magex/core/check.hpp"

namespace magex::sim {
namespace {

// Motion components: a diagonal step is legal only when both cells it passes beside are free,
// so it never connects what straight steps do not; the components are the 4-connected ones.
std::vector<std::int32_t> label_components(const map::GridMap& map,
                                           std::vector<std::size_t>& sizes) {
  std::vector<std::int32_t> label(map.size(), -1);
  const int w = map.width();
  const int h = map.height();
  std::vector<std::size_t> stack;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!map.is_free(i) || label[i] >= 0)
      continue;
    const auto id = static_cast<std::int32_t>(sizes.size());
    std::size_t count = 0;
    label[i] = id;
    stack.push_back(i);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      ++count;
      const int x = static_cast<int>(c % static_cast<std::size_t>(w));
      const int y = static_cast<int>(c / static_cast<std::size_t>(w));
      const auto visit = [&](int nx, int ny) {
        if (nx < 0 || ny < 0 || nx >= w || ny >= h)
          return;
        const std::size_t n = map.index(Cell{nx, ny});
        if (map.is_free(n) && label[n] < 0) {
          label[n] = id;
          stack.push_back(n);
        }
      };
      visit(x + 1, y);
      visit(x - 1, y);
      visit(x, y + 1);
      visit(x, y - 1);
    }
    sizes.push_back(count);
  }
  return label;
}

}  // namespace

MapContext::MapContext(const map::GridMap& map, int sensor_range_cells,
                       std::size_t distance_budget_bytes)
    : map_(map), lidar_(sensor_range_cells) {
  component_ = label_components(map_, component_size_);
  const std::size_t rays = lidar_.num_rays();
  words_per_cell_ = (rays + 63) / 64;
  ray_delta_.resize(rays);
  for (std::size_t r = 0; r < rays; ++r) {
    const Cell o = lidar_.ray_offset(r);
    ray_delta_[r] = static_cast<std::ptrdiff_t>(o.y) * map_.width() + o.x;
  }
  visible_.assign(map_.size() * words_per_cell_, 0);
  for (std::size_t i = 0; i < map_.size(); ++i) {
    if (!map_.is_free(i))
      continue;
    std::uint64_t* words = &visible_[i * words_per_cell_];
    const std::int32_t own = component_[i];
    lidar_.for_each_visible_ray(map_, map_.cell(i), [&](std::size_t r, std::size_t c) {
      if (component_[c] == own)
        words[r / 64] |= std::uint64_t{1} << (r % 64);
    });
  }
  distances_ = std::make_shared<const map::DistanceStore>(map_, distance_budget_bytes);
}

std::size_t MapContext::visible_count(std::size_t index) const {
  std::size_t n = 0;
  for (std::size_t w = 0; w < words_per_cell_; ++w)
    n += static_cast<std::size_t>(std::popcount(visible_[index * words_per_cell_ + w]));
  return n;
}

std::size_t MapContext::memory_bytes() const {
  return map_.size() + visible_.size() * sizeof(std::uint64_t) +
         component_.size() * sizeof(std::int32_t) + motion().padded_size() * 2 +
         distances_->stored_bytes();
}

std::shared_ptr<const MapContext> MapContext::shared(const map::GridMap& map,
                                                     int sensor_range_cells) {
  // A handful of contexts, most recent first: a sweep or a training run works on a few maps at a
  // time, and tests on many small ones.
  constexpr std::size_t kKept = 8;
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const MapContext>> kept;
  const auto matches = [&](const std::shared_ptr<const MapContext>& c) {
    return c->sensor_range_cells() == sensor_range_cells && c->map() == map;
  };
  {
    std::lock_guard lock(mutex);
    const auto it = std::find_if(kept.begin(), kept.end(), matches);
    if (it != kept.end()) {
      std::rotate(kept.begin(), it, it + 1);
      return kept.front();
    }
  }
  auto built = std::make_shared<const MapContext>(map, sensor_range_cells);
  std::lock_guard lock(mutex);
  const auto it = std::find_if(kept.begin(), kept.end(), matches);
  if (it != kept.end()) {  // another thread built it meanwhile
    std::rotate(kept.begin(), it, it + 1);
    return kept.front();
  }
  kept.insert(kept.begin(), built);
  if (kept.size() > kKept)
    kept.pop_back();
  return built;
}

}  // namespace magex::sim
