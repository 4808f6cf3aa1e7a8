// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::sim {

/// The integer Bresenham line from a to b, both included, in the all-octant form FORMATS.md fixes
/// (dx = |x1-x0|, dy = -|y1-y0|, err = dx + dy; e2 = 2 err; if e2 >= dy step x; if e2 <= dx step y).
std::vector<Cell> bresenham_line(Cell a, Cell b);

/// Reference rule: free cell c is detected from p when the distance between cell centres is at
/// most r and every cell of bresenham_line(p, c) is free. Slow; for tests.
bool is_visible(const map::GridMap& map, Cell p, Cell c, int range_cells);

/// A 360-degree lidar of radius r cells, blocked by obstacles, implementing `is_visible` fast:
/// the Bresenham line of every offset within r is precomputed once (a line depends only on the
/// offset), so sensing is a table walk. Immutable after construction; thread-safe to share.
class Lidar {
 public:
  /// Precondition: range_cells >= 0 (validated by SimConfig).
  explicit Lidar(int range_cells);
  int range_cells() const { return range_; }

  /// Calls visit(index) with the row-major index of every free cell visible from p (p included).
  /// Precondition: p is a free cell of `map`.
  template <typename Visit>
  void for_each_visible(const map::GridMap& map, Cell p, Visit&& visit) const {
    const int w = map.width();
    const int h = map.height();
    for (const Ray& ray : rays_) {
      const int tx = p.x + ray.dx;
      const int ty = p.y + ray.dy;
      if (tx < 0 || ty < 0 || tx >= w || ty >= h) continue;
      bool clear = true;
      for (std::uint32_t k = ray.begin; k < ray.end; ++k) {
        const Offset& o = line_cells_[k];
        if (!map.is_free(static_cast<std::size_t>(p.y + o.dy) * static_cast<std::size_t>(w) +
                         static_cast<std::size_t>(p.x + o.dx))) {
          clear = false;
          break;
        }
      }
      if (clear) visit(static_cast<std::size_t>(ty) * static_cast<std::size_t>(w) +
                       static_cast<std::size_t>(tx));
    }
  }
  /// As for_each_visible, but calls visit(ray, index) with the ray's position in ray order
  /// (row-major order of offsets, 0 to num_rays() - 1) as well.
  template <typename Visit>
  void for_each_visible_ray(const map::GridMap& map, Cell p, Visit&& visit) const {
    const int w = map.width();
    const int h = map.height();
    for (std::size_t r = 0; r < rays_.size(); ++r) {
      const Ray& ray = rays_[r];
      const int tx = p.x + ray.dx;
      const int ty = p.y + ray.dy;
      if (tx < 0 || ty < 0 || tx >= w || ty >= h)
        continue;
      bool clear = true;
      for (std::uint32_t k = ray.begin; k < ray.end; ++k) {
        const Offset& o = line_cells_[k];
        if (!map.is_free(static_cast<std::size_t>(p.y + o.dy) * static_cast<std::size_t>(w) +
                         static_cast<std::size_t>(p.x + o.dx))) {
          clear = false;
          break;
        }
      }
      if (clear)
        visit(r, static_cast<std::size_t>(ty) * static_cast<std::size_t>(w) +
                     static_cast<std::size_t>(tx));
    }
  }
  /// The offset (target minus sensing cell) of ray `ray`.
  Cell ray_offset(std::size_t ray) const { return {rays_[ray].dx, rays_[ray].dy}; }
  /// The visible cells as a list (row-major order of offsets); convenience for tests and tools.
  std::vector<Cell> visible_cells(const map::GridMap& map, Cell p) const;
  /// Number of offsets within range (cells a sweep tests).
  std::size_t num_rays() const { return rays_.size(); }

 private:
  struct Offset {
    int dx;
    int dy;
  };
  struct Ray {
    int dx;
    int dy;
    std::uint32_t begin;  // range of line_cells_ to test (the line, p and target included)
    std::uint32_t end;
  };
  int range_;
  std::vector<Ray> rays_;
  std::vector<Offset> line_cells_;
};

}  // namespace magex::sim
