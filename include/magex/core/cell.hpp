// SPDX-License-Identifier: MIT
#pragma once

#include <compare>
#include <cstdint>
#include <functional>

namespace magex {

/// A grid cell: x is the column, y the row, (0, 0) the top-left cell of the working map.
struct Cell {
  int x = 0;
  int y = 0;
  friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
};

/// A continuous position in cell units (cell (x, y) has its centre at (x, y)). Distinct from
/// `Cell` so that a centroid and a cell cannot be mixed up.
struct Point {
  double x = 0.0;
  double y = 0.0;
  friend constexpr bool operator==(const Point&, const Point&) = default;
};

/// Octile distance between two cells: the 8-connected path length on an empty grid.
double octile_distance(Cell a, Cell b);

/// Euclidean distance between cell centres.
double euclidean_distance(Cell a, Cell b);

}  // namespace magex

template <>
struct std::hash<magex::Cell> {
  std::size_t operator()(const magex::Cell& c) const noexcept {
    return std::hash<std::uint64_t>{}((static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x))
                                       << 32) |
                                      static_cast<std::uint32_t>(c.y));
  }
};
