// SPDX-License-Identifier: MIT
#pragma once

#include <utility>

#include "magex/core/cell.hpp"

namespace magex {

/// Calls visit(cell) for every cell of the integer Bresenham line from a to b, both included, in
/// the all-octant form FORMATS.md fixes (dx = |x1-x0|, dy = -|y1-y0|, err = dx + dy; e2 = 2 err;
/// if e2 >= dy step x; if e2 <= dx step y). Stops early and returns false as soon as visit
/// returns false; returns true when the whole line was visited. The one implementation of the
/// line: the lidar (sim) and the segmenters' line-of-sight tests (seg) both use it.
template <typename Visit>
bool walk_bresenham_line(Cell a, Cell b, Visit&& visit) {
  const int dx = a.x < b.x ? b.x - a.x : a.x - b.x;
  const int dy = -(a.y < b.y ? b.y - a.y : a.y - b.y);
  const int sx = a.x < b.x ? 1 : -1;
  const int sy = a.y < b.y ? 1 : -1;
  int err = dx + dy;
  int x = a.x;
  int y = a.y;
  while (true) {
    if (!visit(Cell{x, y})) return false;
    if (x == b.x && y == b.y) return true;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

}  // namespace magex
