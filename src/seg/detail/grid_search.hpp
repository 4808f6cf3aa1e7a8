// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "magex/core/cell.hpp"

namespace magex::seg::detail {

/// A source of a multi-source search: a row-major cell index and the label it spreads.
struct Source {
  std::size_t index = 0;
  int label = 0;
};

/// Multi-source shortest paths on an 8-connected grid with the simulator's motion rule
/// (straight step 1, diagonal step sqrt(2), a diagonal needs both side cells passable), over the
/// cells whose `passable` byte is nonzero.
///
/// Label-setting with buckets of width 1 (Dial 1969; Dinitz 1978): since every step costs at
/// least 1, all cells in the lowest non-empty bucket [k, k+1) are final, so the distances are
/// exact without a heap. A cell takes the smallest label among its shortest-path predecessors
/// (ties within 1e-9), which does not depend on the processing order: ties are deterministic.
/// Cells not reached keep distance +inf and label -1. O(cells).
class GridSearch {
 public:
  GridSearch(int width, int height) : width_(width), height_(height) {}

  /// Runs the search; results in distance() and label(). Sources must be passable.
  void run(std::span<const std::uint8_t> passable, std::span<const Source> sources);

  const std::vector<double>& distance() const { return distance_; }
  const std::vector<int>& label() const { return label_; }

 private:
  int width_;
  int height_;
  std::vector<double> distance_;
  std::vector<int> label_;
  std::vector<std::uint8_t> settled_;
  std::vector<std::vector<std::uint32_t>> buckets_;
};

/// Exact Euclidean distance transform with its feature transform (Felzenszwalb and Huttenlocher
/// 2012, "Distance transforms of sampled functions"): for every cell, the distance between cell
/// centres to the nearest cell whose `is_obstacle` byte is nonzero, and that cell. Cells outside
/// the grid count as obstacles (the nearest one may have x = -1, y = -1, x = width or
/// y = height).
struct DistanceTransform {
  int width = 0;
  int height = 0;
  std::vector<double> clearance;  ///< cells; 0 on obstacles
  std::vector<Cell> site;         ///< the nearest obstacle cell
};
DistanceTransform distance_transform(int width, int height,
                                     std::span<const std::uint8_t> is_obstacle);

}  // namespace magex::seg::detail
