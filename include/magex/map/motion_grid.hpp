// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"

namespace magex::map {

/// The legal moves of a map under FORMATS.md's motion rule (8-connected; a diagonal step needs
/// both cells it passes beside free), precomputed once so that searches test one bit per move
/// and never test bounds. Cells live on a padded grid (a one-cell obstacle border around the
/// map), so a neighbour is a fixed index offset away. Immutable value type; thread-safe to share.
///
/// Move k (0-7) is, in this order, E, W, S, N (straight), then SE, SW, NE, NW (diagonal): the
/// fixed neighbour order every search and path rule of this module uses.
class MotionGrid {
 public:
  MotionGrid() = default;
  /// Builds the move table of `map`. O(cells).
  explicit MotionGrid(const GridMap& map);

  int width() const { return width_; }
  int height() const { return height_; }
  /// Cells of the padded grid: (width + 2) x (height + 2).
  std::size_t padded_size() const { return moves_.size(); }
  /// Row stride of the padded grid.
  int stride() const { return stride_; }
  /// Padded index of a map cell index.
  std::uint32_t padded(std::size_t index) const {
    const auto w = static_cast<std::size_t>(width_);
    return static_cast<std::uint32_t>((index / w + 1) * static_cast<std::size_t>(stride_) +
                                      index % w + 1);
  }
  std::uint32_t padded(Cell c) const {
    return static_cast<std::uint32_t>((c.y + 1) * stride_ + c.x + 1);
  }
  /// Map cell index of a padded index (which must not be on the border).
  std::size_t unpadded(std::uint32_t p) const {
    const std::uint32_t s = static_cast<std::uint32_t>(stride_);
    return static_cast<std::size_t>(p / s - 1) * static_cast<std::size_t>(width_) + p % s - 1;
  }
  Cell cell(std::uint32_t p) const {
    const std::uint32_t s = static_cast<std::uint32_t>(stride_);
    return {static_cast<int>(p % s) - 1, static_cast<int>(p / s) - 1};
  }
  /// Bit k set when move k is legal from padded cell p (0 for obstacles and the border).
  std::uint8_t moves(std::uint32_t p) const { return moves_[p]; }
  const std::uint8_t* moves_data() const { return moves_.data(); }
  /// Padded index offset of move k.
  std::int32_t offset(int k) const { return offsets_[static_cast<std::size_t>(k)]; }
  const std::array<std::int32_t, 8>& offsets() const { return offsets_; }
  bool is_free(std::uint32_t p) const { return free_[p] != 0; }
  /// Number of free cells of the map.
  std::size_t num_free() const { return num_free_; }
  /// Per map cell index: its rank among the free cells in row-major order, or kNotFree; shared
  /// with the compact distance fields built on this grid.
  const std::shared_ptr<const std::vector<std::uint32_t>>& free_rank() const { return rank_; }
  static constexpr std::uint32_t kNotFree = 0xFFFFFFFFu;

  /// Move k's displacement.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  /// The move that undoes move k.
  static constexpr int kReverse[8] = {1, 0, 3, 2, 7, 6, 5, 4};

 private:
  int width_ = 0;
  int height_ = 0;
  int stride_ = 2;
  std::array<std::int32_t, 8> offsets_{};
  std::vector<std::uint8_t> moves_;
  std::vector<std::uint8_t> free_;
  std::size_t num_free_ = 0;
  std::shared_ptr<const std::vector<std::uint32_t>> rank_ =
      std::make_shared<const std::vector<std::uint32_t>>();
};

/// The motion grid of `map`, built on first use and kept per thread for the last map seen (the
/// map's cells are compared on every call, so a changed map gets a new grid). The reference is
/// valid until the next call on this thread.
const MotionGrid& cached_motion_grid(const GridMap& map);

}  // namespace magex::map
