// SPDX-License-Identifier: MIT
#include "magex/seg/distance_segmenter.hpp"

#include <algorithm>
#include <string>

#include "magex/core/error.hpp"
#include "seg/detail/assign.hpp"
#include "seg/detail/grid_search.hpp"

namespace magex::seg {

namespace {

// 8-connected components of the cells with clearance > threshold (OpenCV's contour
// connectivity in the original). Returns the component of each cell (-1 outside) and the sizes.
int threshold_components(const map::GridMap& map, const std::vector<double>& clearance,
                         double threshold, std::vector<int>& component, std::vector<int>& sizes,
                         std::vector<std::size_t>& stack) {
  const int w = map.width();
  const int h = map.height();
  component.assign(clearance.size(), -1);
  sizes.clear();
  for (std::size_t i = 0; i < clearance.size(); ++i) {
    if (component[i] >= 0 || !map.is_free(i) || clearance[i] <= threshold) continue;
    const int id = static_cast<int>(sizes.size());
    int size = 0;
    component[i] = id;
    stack.assign(1, i);
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      ++size;
      const Cell c = map.cell(u);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell v{c.x + dx, c.y + dy};
          if (v.x < 0 || v.y < 0 || v.x >= w || v.y >= h) continue;
          const std::size_t vi = map.index(v);
          if (component[vi] >= 0 || !map.is_free(vi) || clearance[vi] <= threshold) continue;
          component[vi] = id;
          stack.push_back(vi);
        }
      }
    }
    sizes.push_back(size);
  }
  return static_cast<int>(sizes.size());
}

}  // namespace

DistanceSegmenter::DistanceSegmenter(const SegmenterConfig& config) : config_(config) {
  config_.validate();
}

Segmentation DistanceSegmenter::segment(const map::GridMap& map) const {
  if (map.count_free() == 0) {
    throw PlanningError("segmenter 'distance': the map (" + std::to_string(map.width()) + " x " +
                        std::to_string(map.height()) +
                        " cells) has no free cell; at least one is needed for a segment");
  }
  std::vector<std::uint8_t> obstacle(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) obstacle[i] = map.is_free(i) ? 0 : 1;
  const detail::DistanceTransform dt = detail::distance_transform(map.width(), map.height(), obstacle);
  const double max_clearance = *std::max_element(dt.clearance.begin(), dt.clearance.end());

  std::vector<int> component;
  std::vector<int> sizes;
  std::vector<std::size_t> stack;
  double best_threshold = 0.0;
  int best_count = -1;
  for (int k = 0;; ++k) {
    const double t = k * config_.distance_step_cells;
    if (t >= max_clearance) break;
    threshold_components(map, dt.clearance, t, component, sizes, stack);
    int count = 0;
    for (int s : sizes) {
      if (s >= config_.room_min_area_cells && s <= config_.room_max_area_cells) ++count;
    }
    if (count > best_count) {
      best_count = count;
      best_threshold = t;
    }
  }
  threshold_components(map, dt.clearance, best_threshold, component, sizes, stack);
  // Seeds: every component at least room_min_area_cells large; labels in component order.
  std::vector<int> label_of(sizes.size(), -1);
  std::vector<Point> centroids;
  for (std::size_t c = 0; c < sizes.size(); ++c) {
    if (sizes[c] < config_.room_min_area_cells) continue;
    label_of[c] = static_cast<int>(centroids.size());
    centroids.push_back({});
  }
  std::vector<detail::Source> sources;
  for (std::size_t i = 0; i < component.size(); ++i) {
    if (component[i] >= 0 && label_of[static_cast<std::size_t>(component[i])] >= 0) {
      sources.push_back({i, label_of[static_cast<std::size_t>(component[i])]});
    }
  }
  return detail::assign_segments(map, std::move(sources), std::move(centroids), {}, true);
}

}  // namespace magex::seg
