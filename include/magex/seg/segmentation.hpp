// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "magex/core/cell.hpp"

namespace magex::seg {

/// The output of a segmenter: a segment id per cell and a centre per segment; value type.
/// Invariants (checked by the tests): every free cell of the map it came from has exactly one
/// label in 0..num_segments()-1, obstacles have -1, every segment is non-empty and its centre is
/// one of its own cells.
struct Segmentation {
  int width = 0;             ///< map width, cells
  int height = 0;            ///< map height, cells
  std::vector<int> labels;   ///< per row-major cell: segment id, or -1 (obstacle)
  std::vector<Cell> centres; ///< per segment: a free cell inside it

  int num_segments() const { return static_cast<int>(centres.size()); }
  int label(Cell c) const {
    return labels[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(c.x)];
  }
  /// Cells per segment. O(cells).
  std::vector<int> sizes() const;
};

}  // namespace magex::seg
