// SPDX-License-Identifier: MIT
#include "magex/core/cell.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace magex {

double octile_distance(Cell a, Cell b) {
  const int dx = std::abs(a.x - b.x);
  const int dy = std::abs(a.y - b.y);
  return static_cast<double>(std::max(dx, dy) - std::min(dx, dy)) +
         std::sqrt(2.0) * static_cast<double>(std::min(dx, dy));
}

double euclidean_distance(Cell a, Cell b) {
  return std::hypot(static_cast<double>(a.x - b.x), static_cast<double>(a.y - b.y));
}

}  // namespace magex
