// SPDX-License-Identifier: MIT
#include "magex/map/motion_grid.hpp"

#include <utility>

namespace magex::map {

MotionGrid::MotionGrid(const GridMap& map)
    : width_(map.width()), height_(map.height()), stride_(map.width() + 2) {
  const std::size_t padded_cells =
      static_cast<std::size_t>(width_ + 2) * static_cast<std::size_t>(height_ + 2);
  free_.assign(padded_cells, 0);
  moves_.assign(padded_cells, 0);
  for (int k = 0; k < 8; ++k)
    offsets_[static_cast<std::size_t>(k)] = kDx[k] + kDy[k] * stride_;
  auto rank = std::make_shared<std::vector<std::uint32_t>>(map.size(), kNotFree);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      if (map.is_free(Cell{x, y})) {
        free_[padded(Cell{x, y})] = 1;
        (*rank)[map.index(Cell{x, y})] = static_cast<std::uint32_t>(num_free_++);
      }
    }
  }
  rank_ = std::move(rank);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const std::uint32_t p = padded(Cell{x, y});
      if (free_[p] == 0)
        continue;
      std::uint8_t bits = 0;
      for (int k = 0; k < 4; ++k) {
        if (free_[p + static_cast<std::uint32_t>(offsets_[static_cast<std::size_t>(k)])] != 0) {
          bits = static_cast<std::uint8_t>(bits | (1u << k));
        }
      }
      // A diagonal passes beside the two straight moves with its x and its y part.
      for (int k = 4; k < 8; ++k) {
        const int side_x = kDx[k] > 0 ? 0 : 1;  // E or W
        const int side_y = kDy[k] > 0 ? 2 : 3;  // S or N
        const bool sides = (bits & (1u << side_x)) != 0 && (bits & (1u << side_y)) != 0;
        if (sides &&
            free_[p + static_cast<std::uint32_t>(offsets_[static_cast<std::size_t>(k)])] != 0) {
          bits = static_cast<std::uint8_t>(bits | (1u << k));
        }
      }
      moves_[p] = bits;
    }
  }
}

const MotionGrid& cached_motion_grid(const GridMap& map) {
  struct Cache {
    int width = -1;
    int height = -1;
    std::vector<Occupancy> cells;
    MotionGrid grid;
  };
  thread_local Cache cache;
  if (cache.width != map.width() || cache.height != map.height() || cache.cells != map.cells()) {
    cache.width = map.width();
    cache.height = map.height();
    cache.cells = map.cells();
    cache.grid = MotionGrid(map);
  }
  return cache.grid;
}

}  // namespace magex::map
