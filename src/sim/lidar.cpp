// SPDX-License-Identifier: MIT
#include "magex/sim/lidar.hpp"

#include <algorithm>
#include <cstdlib>

#include "magex/core/bresenham.hpp"
#include "magex/core/check.hpp"

namespace magex::sim {

std::vector<Cell> bresenham_line(Cell a, Cell b) {
  std::vector<Cell> line;
  line.reserve(static_cast<std::size_t>(std::max(std::abs(b.x - a.x), std::abs(b.y - a.y))) + 1);
  walk_bresenham_line(a, b, [&line](Cell c) {
    line.push_back(c);
    return true;
  });
  return line;
}

bool is_visible(const map::GridMap& map, Cell p, Cell c, int range_cells) {
  const long long dx = c.x - p.x;
  const long long dy = c.y - p.y;
  const long long r = range_cells;
  if (range_cells < 0 || dx * dx + dy * dy > r * r)
    return false;
  for (const Cell& cell : bresenham_line(p, c)) {
    if (!map.is_free(cell))
      return false;
  }
  return true;
}

Lidar::Lidar(int range_cells) : range_(range_cells) {
  MAGEX_CHECK(range_cells >= 0);
  // Rays in row-major order of offsets, so visible cells come out in row-major order.
  for (int dy = -range_cells; dy <= range_cells; ++dy) {
    for (int dx = -range_cells; dx <= range_cells; ++dx) {
      if (dx * dx + dy * dy > range_cells * range_cells)
        continue;
      const std::vector<Cell> line = bresenham_line({0, 0}, {dx, dy});
      Ray ray{dx, dy, static_cast<std::uint32_t>(line_cells_.size()), 0};
      // Test the target first (walls are the common reason to reject a ray), then the line from
      // the agent outwards (cells near the agent shadow many rays), and the agent's own cell last
      // (free by precondition, kept so the table is the whole line).
      line_cells_.push_back({dx, dy});
      for (std::size_t k = 1; k + 1 < line.size(); ++k)
        line_cells_.push_back({line[k].x, line[k].y});
      if (line.size() > 1)
        line_cells_.push_back({0, 0});
      ray.end = static_cast<std::uint32_t>(line_cells_.size());
      rays_.push_back(ray);
    }
  }
}

std::vector<Cell> Lidar::visible_cells(const map::GridMap& map, Cell p) const {
  std::vector<Cell> out;
  for_each_visible(map, p, [&](std::size_t index) { out.push_back(map.cell(index)); });
  return out;
}

}  // namespace magex::sim
