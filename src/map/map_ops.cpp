// SPDX-License-Identifier: MIT
#include "magex/map/map_ops.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::map {
namespace {

/// Labels the motion-connected free components (8-connected; a diagonal step needs both side
/// cells free) in order of their first row-major cell: labels 0, 1, ...; -1 for obstacles.
/// Returns the size of each component.
std::vector<std::size_t> label_components(const GridMap& map, std::vector<std::int32_t>& labels) {
  labels.assign(map.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<Cell> stack;
  for (std::size_t start = 0; start < map.size(); ++start) {
    if (!map.is_free(start) || labels[start] >= 0)
      continue;
    const auto label = static_cast<std::int32_t>(sizes.size());
    std::size_t size = 0;
    labels[start] = label;
    stack.push_back(map.cell(start));
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      ++size;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0)
            continue;
          const Cell n{c.x + dx, c.y + dy};
          if (!map.is_free(n))
            continue;
          if (dx != 0 && dy != 0 &&
              (!map.is_free(Cell{c.x + dx, c.y}) || !map.is_free(Cell{c.x, c.y + dy}))) {
            continue;
          }
          const std::size_t ni = map.index(n);
          if (labels[ni] >= 0)
            continue;
          labels[ni] = label;
          stack.push_back(n);
        }
      }
    }
    sizes.push_back(size);
  }
  return sizes;
}

GridMap keep_label(const GridMap& map, const std::vector<std::int32_t>& labels,
                   std::int32_t label) {
  GridMap out = map;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.is_free(i) && labels[i] != label)
      out.set(i, Occupancy::kObstacle);
  }
  return out;
}

}  // namespace

GridMap downsample_min_pool(const GridMap& map, int factor) {
  if (factor < 1) {
    throw ConfigError("downsample", std::to_string(factor), "must be an integer >= 1");
  }
  if (factor == 1)
    return map;
  const int width = (map.width() + factor - 1) / factor;
  const int height = (map.height() + factor - 1) / factor;
  GridMap out(width, height, Occupancy::kFree);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (!map.is_free(map.index(Cell{x, y})))
        out.set(Cell{x / factor, y / factor}, Occupancy::kObstacle);
    }
  }
  const double resolution = map.resolution_m() * factor;
  out.set_resolution_m(resolution);
  // The origin is the bottom-left corner; a partial bottom row of blocks reaches below the old one.
  const int extra_rows = height * factor - map.height();
  out.set_origin_m(map.origin_x_m(), map.origin_y_m() - extra_rows * map.resolution_m());
  return out;
}

Box content_box(const GridMap& map, int margin_cells) {
  MAGEX_CHECK(margin_cells >= 0);
  int x0 = map.width();
  int y0 = map.height();
  int x1 = -1;
  int y1 = -1;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (!map.is_free(map.index(Cell{x, y})))
        continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  }
  if (x1 < 0)
    return Box{};
  x0 = std::max(0, x0 - margin_cells);
  y0 = std::max(0, y0 - margin_cells);
  x1 = std::min(map.width() - 1, x1 + margin_cells);
  y1 = std::min(map.height() - 1, y1 + margin_cells);
  return Box{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

GridMap crop(const GridMap& map, const Box& box) {
  const int x0 = std::clamp(box.x0, 0, map.width());
  const int y0 = std::clamp(box.y0, 0, map.height());
  const int x1 = std::clamp(box.x0 + std::max(box.width, 0), x0, map.width());
  const int y1 = std::clamp(box.y0 + std::max(box.height, 0), y0, map.height());
  GridMap out(x1 - x0, y1 - y0, Occupancy::kObstacle);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x)
      out.set(Cell{x - x0, y - y0}, map.at(Cell{x, y}));
  }
  out.set_resolution_m(map.resolution_m());
  out.set_origin_m(map.origin_x_m() + x0 * map.resolution_m(),
                   map.origin_y_m() + (map.height() - y1) * map.resolution_m());
  return out;
}

GridMap keep_component(const GridMap& map, Cell seed) {
  MAGEX_CHECK(map.is_free(seed));
  std::vector<std::int32_t> labels;
  label_components(map, labels);
  return keep_label(map, labels, labels[map.index(seed)]);
}

GridMap keep_largest_component(const GridMap& map) {
  std::vector<std::int32_t> labels;
  const std::vector<std::size_t> sizes = label_components(map, labels);
  if (sizes.size() <= 1)
    return map;
  std::int32_t best = 0;
  for (std::size_t i = 1; i < sizes.size(); ++i) {
    if (sizes[i] > sizes[static_cast<std::size_t>(best)])
      best = static_cast<std::int32_t>(i);
  }
  return keep_label(map, labels, best);
}

int count_components(const GridMap& map) {
  std::vector<std::int32_t> labels;
  return static_cast<int>(label_components(map, labels).size());
}

void MapPrepareConfig::validate() const {
  if (downsample < 1) {
    throw ConfigError("downsample", std::to_string(downsample), "must be an integer >= 1");
  }
  if (crop_margin_cells < 0) {
    throw ConfigError("crop_margin_cells", std::to_string(crop_margin_cells), "must be >= 0");
  }
}

GridMap prepare_map(const GridMap& raw, const MapPrepareConfig& config, const std::string& source) {
  config.validate();
  const auto size_text = [](const GridMap& m) {
    return std::to_string(m.width()) + " x " + std::to_string(m.height());
  };
  if (raw.count_free() == 0) {
    throw PlanningError(source + ": map of " + size_text(raw) +
                        " cells has no free cell, expected at least one");
  }
  GridMap map = raw;
  if (config.crop)
    map = crop(map, content_box(map, config.crop_margin_cells));
  map = downsample_min_pool(map, config.downsample);
  map = keep_largest_component(map);
  if (map.count_free() == 0) {
    throw PlanningError(source + ": no free cell left after downsampling by " +
                        std::to_string(config.downsample) + " (" + size_text(map) +
                        " cells), expected at least one; try a smaller factor");
  }
  return map;
}

}  // namespace magex::map
