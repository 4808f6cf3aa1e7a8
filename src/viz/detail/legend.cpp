// SPDX-License-Identifier: MIT
#include "viz/detail/legend.hpp"

#include <algorithm>
#include <numbers>

namespace magex::viz::detail {
namespace {

constexpr double kSymbolPx = 26.0;
constexpr double kSymbolGapPx = 6.0;
constexpr double kItemGapPx = 20.0;

}  // namespace

double measure_text_px(const std::string& text, double size_px, bool bold) {
  Canvas scratch(1, 1);
  scratch.set_font(size_px, bold);
  return scratch.text_width(text);
}

double Legend::item_width(std::size_t i) const {
  if (widths_.size() != items_.size()) {
    widths_.clear();
    Canvas scratch(1, 1);
    scratch.set_font(kFontPx);
    for (const LegendItem& item : items_) {
      widths_.push_back(kSymbolPx + kSymbolGapPx + scratch.text_width(item.label));
    }
  }
  return widths_[i];
}

double Legend::min_width_px() const {
  double w = 0.0;
  for (std::size_t i = 0; i < items_.size(); ++i) w = std::max(w, item_width(i));
  return w;
}

std::vector<std::vector<std::size_t>> Legend::rows(double width_px) const {
  std::vector<std::vector<std::size_t>> out;
  double used = 0.0;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const double w = item_width(i);
    if (out.empty() || used + kItemGapPx + w > width_px) {
      out.emplace_back();
      used = w;
    } else {
      used += kItemGapPx + w;
    }
    out.back().push_back(i);
  }
  return out;
}

double Legend::height_px(double width_px) const {
  return static_cast<double>(rows(width_px).size()) * kRowHeightPx;
}

void Legend::draw(Canvas& canvas, double left_px, double top_px, double width_px) const {
  cairo_t* cr = canvas.cr();
  canvas.set_font(kFontPx);
  double y = top_px;
  for (const auto& row : rows(width_px)) {
    double row_width = 0.0;
    for (const std::size_t i : row) row_width += item_width(i);
    row_width += kItemGapPx * static_cast<double>(row.size() - 1);
    double x = left_px + std::max(0.0, (width_px - row_width) / 2.0);
    const double mid = y + kRowHeightPx / 2.0;
    for (const std::size_t i : row) {
      const LegendItem& item = items_[i];
      const double sx = x + kSymbolPx / 2.0;
      switch (item.symbol) {
        case LegendSymbol::kLine:
          canvas.set_colour(item.colour);
          cairo_set_line_width(cr, 4.0);
          cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
          cairo_move_to(cr, x + 3.0, mid);
          cairo_line_to(cr, x + kSymbolPx - 3.0, mid);
          cairo_stroke(cr);
          break;
        case LegendSymbol::kSwatch:
          cairo_rectangle(cr, sx - 7.0, mid - 7.0, 14.0, 14.0);
          canvas.set_colour(item.colour);
          cairo_fill_preserve(cr);
          canvas.set_colour(kAxisColour);
          cairo_set_line_width(cr, 1.0);
          cairo_stroke(cr);
          break;
        case LegendSymbol::kRing:
          cairo_arc(cr, sx, mid, 6.0, 0.0, 2.0 * std::numbers::pi);
          canvas.set_colour(kBackgroundColour);
          cairo_fill_preserve(cr);
          canvas.set_colour(item.colour);
          cairo_set_line_width(cr, 2.5);
          cairo_stroke(cr);
          break;
        case LegendSymbol::kStar:
          canvas.star_path(sx, mid, 8.0);
          canvas.set_colour(item.colour);
          cairo_fill(cr);
          break;
        case LegendSymbol::kDisc:
          cairo_arc(cr, sx, mid, 6.0, 0.0, 2.0 * std::numbers::pi);
          canvas.set_colour(item.colour);
          cairo_fill_preserve(cr);
          canvas.set_colour(kBackgroundColour);
          cairo_set_line_width(cr, 1.5);
          cairo_stroke(cr);
          break;
        case LegendSymbol::kSquare:
          cairo_rectangle(cr, sx - 5.5, mid - 5.5, 11.0, 11.0);
          canvas.set_colour(item.colour);
          cairo_set_line_width(cr, 2.0);
          cairo_stroke(cr);
          break;
      }
      canvas.set_colour(kTextColour);
      canvas.text(item.label, x + kSymbolPx + kSymbolGapPx, mid + kFontPx * 0.36);
      x += item_width(i) + kItemGapPx;
    }
    y += kRowHeightPx;
  }
}

}  // namespace magex::viz::detail
