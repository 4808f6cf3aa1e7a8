// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"

namespace magex::map {

/// Occupancy of one cell of the working map.
enum class Occupancy : std::uint8_t { kObstacle = 0, kFree = 1 };

/// A 2-D occupancy grid, row-major, free or obstacle per cell; value type.
/// Coordinates are cells: x the column, y the row, (0, 0) the top-left cell. `resolution_m` and
/// `origin_m` (world position of the bottom-left corner of cell (0, height-1), as in ROS) are
/// carried for the user's benefit; planning works in cells only.
class GridMap {
 public:
  GridMap() = default;
  /// A width x height map filled with `fill`. Width and height may be zero (an empty map).
  GridMap(int width, int height, Occupancy fill = Occupancy::kObstacle);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }

  bool in_bounds(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  /// Row-major index of an in-bounds cell.
  std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x);
  }
  Cell cell(std::size_t index) const {
    return {static_cast<int>(index % static_cast<std::size_t>(width_)),
            static_cast<int>(index / static_cast<std::size_t>(width_))};
  }

  /// True when the cell is on the map and free; false off the map.
  bool is_free(Cell c) const { return in_bounds(c) && cells_[index(c)] == Occupancy::kFree; }
  bool is_free(std::size_t index) const { return cells_[index] == Occupancy::kFree; }
  Occupancy at(Cell c) const { return cells_[index(c)]; }
  void set(Cell c, Occupancy value) { cells_[index(c)] = value; }
  void set(std::size_t index, Occupancy value) { cells_[index] = value; }

  /// The cells, row-major.
  const std::vector<Occupancy>& cells() const { return cells_; }

  /// Number of free cells. O(size).
  std::size_t count_free() const;
  /// All free cells in row-major order.
  std::vector<Cell> free_cells() const;

  double resolution_m() const { return resolution_m_; }
  void set_resolution_m(double value) { resolution_m_ = value; }
  double origin_x_m() const { return origin_x_m_; }
  double origin_y_m() const { return origin_y_m_; }
  void set_origin_m(double x, double y) {
    origin_x_m_ = x;
    origin_y_m_ = y;
  }

  /// ASCII picture, one row per line: '#' obstacle, '.' free. For tests and failure messages.
  std::string to_ascii() const;
  /// Parses the ASCII form ('#' obstacle, '.' free, '?' unknown read as obstacle); rows must have
  /// equal length. Throws magex::InputError("<ascii>", ...) otherwise.
  static GridMap from_ascii(const std::string& text);

  friend bool operator==(const GridMap& a, const GridMap& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.cells_ == b.cells_;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Occupancy> cells_;
  double resolution_m_ = 0.05;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
};

}  // namespace magex::map
