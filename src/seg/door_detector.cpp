// SPDX-License-Identifier: MIT
#include "magex/seg/door_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "magex/core/bresenham.hpp"
#include "magex/core/error.hpp"
#include "seg/detail/assign.hpp"
#include "seg/detail/grid_search.hpp"

namespace magex::seg {

void DoorConfig::validate() const {
  if (max_door_width_cells < 1) {
    throw ConfigError("door.max_door_width_cells", std::to_string(max_door_width_cells),
                      "must be >= 1");
  }
  if (!(min_widening_cells > 0.0) || !std::isfinite(min_widening_cells)) {
    throw ConfigError("door.min_widening_cells", std::to_string(min_widening_cells),
                      "must be > 0");
  }
  if (widening_search_cells < 1) {
    throw ConfigError("door.widening_search_cells", std::to_string(widening_search_cells),
                      "must be >= 1");
  }
  if (neighbourhood_cells < 1) {
    throw ConfigError("door.neighbourhood_cells", std::to_string(neighbourhood_cells),
                      "must be >= 1");
  }
  if (!(min_site_angle_deg > 0.0 && min_site_angle_deg <= 180.0)) {
    throw ConfigError("door.min_site_angle_deg", std::to_string(min_site_angle_deg),
                      "must be in (0, 180]");
  }
}

std::size_t DoorMap::count() const {
  return static_cast<std::size_t>(std::count(mask.begin(), mask.end(), std::uint8_t{1}));
}

namespace {

double dist(Cell a, Cell b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Marks the free cells of a 4-connected line from a to b: the Bresenham line with a side cell
// added at every diagonal step, so that no straight line or diagonal move slips through.
void mark_line(const map::GridMap& map, Cell a, Cell b, std::vector<std::uint8_t>& mask) {
  Cell previous = a;
  bool first = true;
  auto mark = [&](Cell c) {
    if (map.is_free(c)) mask[map.index(c)] = 1;
  };
  walk_bresenham_line(a, b, [&](Cell c) {
    if (!first && c.x != previous.x && c.y != previous.y) mark(Cell{c.x, previous.y});
    mark(c);
    previous = c;
    first = false;
    return true;
  });
}

}  // namespace

DoorMap detect_doors(const map::GridMap& map, const DoorConfig& config) {
  config.validate();
  const int w = map.width();
  const int h = map.height();
  const std::size_t n = map.size();
  DoorMap out;
  out.width = w;
  out.height = h;
  out.mask.assign(n, 0);
  if (!config.enabled || n == 0) return out;

  std::vector<std::uint8_t> obstacle(n);
  for (std::size_t i = 0; i < n; ++i) obstacle[i] = map.is_free(i) ? 0 : 1;
  const detail::DistanceTransform dt = detail::distance_transform(w, h, obstacle);
  const double cos_min = std::cos(config.min_site_angle_deg * std::numbers::pi / 180.0);

  // Skeleton cells, each with the second obstacle cell that makes it one.
  std::vector<std::uint8_t> skeleton(n, 0);
  std::vector<Cell> partner(n, Cell{});
  for (std::size_t i = 0; i < n; ++i) {
    if (obstacle[i] != 0) continue;
    const Cell c = map.cell(i);
    const Cell s = dt.site[i];
    const double d = dt.clearance[i];
    double best_cos = 2.0;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Cell nc{c.x + dx, c.y + dy};
        if (!map.is_free(nc)) continue;
        const Cell t = dt.site[map.index(nc)];
        if (std::abs(t.x - s.x) <= 1 && std::abs(t.y - s.y) <= 1) continue;
        const double dt_c = dist(c, t);
        if (dt_c - d > 1.0) continue;
        const double cosang =
            ((s.x - c.x) * (t.x - c.x) + (s.y - c.y) * (t.y - c.y)) / (d * dt_c);
        if (cosang <= cos_min && cosang < best_cos) {
          best_cos = cosang;
          partner[i] = t;
        }
      }
    }
    if (best_cos <= 1.0) skeleton[i] = 1;
  }

  // Critical points.
  std::vector<std::size_t> seen;
  std::vector<int> depth(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (skeleton[i] == 0) continue;
    const Cell c = map.cell(i);
    const Cell a = dt.site[i];
    const Cell b = partner[i];
    const double width = dist(a, b) - 1.0;
    if (width > config.max_door_width_cells + 1e-9) continue;
    const double d = dt.clearance[i];
    // Local minimum of clearance along the skeleton (breadth-first, 8-connected).
    bool is_minimum = true;
    seen.assign(1, i);
    depth[i] = 0;
    for (std::size_t q = 0; q < seen.size() && is_minimum; ++q) {
      const std::size_t u = seen[q];
      if (depth[u] >= config.neighbourhood_cells) continue;
      const Cell uc = map.cell(u);
      for (int dy = -1; dy <= 1 && is_minimum; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell v{uc.x + dx, uc.y + dy};
          if (v.x < 0 || v.y < 0 || v.x >= w || v.y >= h) continue;
          const std::size_t vi = map.index(v);
          if (skeleton[vi] == 0 || depth[vi] >= 0) continue;
          if (dt.clearance[vi] < d - 1e-9) {
            is_minimum = false;
            break;
          }
          depth[vi] = depth[u] + 1;
          seen.push_back(vi);
        }
      }
    }
    for (std::size_t u : seen) depth[u] = -1;
    if (!is_minimum) continue;
    // The space must widen on both sides along the passage (perpendicular to the critical line).
    const double lx = b.x - a.x;
    const double ly = b.y - a.y;
    const double len = std::hypot(lx, ly);
    const double tx = -ly / len;
    const double ty = lx / len;
    bool widens[2] = {false, false};
    for (int side = 0; side < 2; ++side) {
      const double sgn = side == 0 ? 1.0 : -1.0;
      for (int k = 1; k <= config.widening_search_cells; ++k) {
        const Cell p{static_cast<int>(std::lround(c.x + sgn * k * tx)),
                     static_cast<int>(std::lround(c.y + sgn * k * ty))};
        if (!map.is_free(p)) break;
        if (dt.clearance[map.index(p)] >= d + config.min_widening_cells - 1e-9) {
          widens[side] = true;
          break;
        }
      }
    }
    if (!widens[0] || !widens[1]) continue;
    out.doors.push_back({c, a, b, width});
    mark_line(map, a, b, out.mask);
  }
  return out;
}

}  // namespace magex::seg
