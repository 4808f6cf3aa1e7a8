// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "magex/viz/colour.hpp"
#include "viz/detail/canvas.hpp"

namespace magex::viz::detail {

/// The symbol drawn before a legend label.
enum class LegendSymbol {
  kLine,    ///< a short thick line (an agent's path, a plot series)
  kSwatch,  ///< a filled square with a thin outline (a cell class, a bar series)
  kRing,    ///< the start marker
  kStar,    ///< a segment centre
  kDisc,    ///< an agent's position
  kSquare,  ///< an agent's target (an outlined square)
};

/// One legend entry.
struct LegendItem {
  LegendSymbol symbol = LegendSymbol::kSwatch;
  Colour colour;
  std::string label;
};

/// Legend entries laid out in rows that wrap at a width: measure first, then draw.
class Legend {
 public:
  static constexpr double kFontPx = 14.0;
  static constexpr double kRowHeightPx = 22.0;

  explicit Legend(std::vector<LegendItem> items) : items_(std::move(items)) {}

  bool empty() const { return items_.empty(); }
  /// Width of the widest single entry, px: the least width the legend can wrap to.
  double min_width_px() const;
  /// Height of the legend when wrapped to `width_px`, px (0 when empty).
  double height_px(double width_px) const;
  /// Draws the rows centred horizontally in [left, left + width], the first row's top at `top`.
  void draw(Canvas& canvas, double left_px, double top_px, double width_px) const;

 private:
  std::vector<std::vector<std::size_t>> rows(double width_px) const;
  double item_width(std::size_t i) const;

  std::vector<LegendItem> items_;
  mutable std::vector<double> widths_;  // cached entry widths
};

/// Width of `text` at `size_px` in the sans-serif face, measured on a scratch surface.
double measure_text_px(const std::string& text, double size_px, bool bold = false);

}  // namespace magex::viz::detail
