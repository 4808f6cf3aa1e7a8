// SPDX-License-Identifier: MIT
#include "magex/viz/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/viz/colour.hpp"
#include "viz/detail/canvas.hpp"
#include "viz/detail/legend.hpp"

namespace magex::viz {
namespace {

using detail::Canvas;
using detail::Legend;
using detail::LegendItem;
using detail::LegendSymbol;

constexpr double kPlotMarginPx = 20.0;
constexpr double kPlotTitleFontPx = 20.0;
constexpr double kLabelFontPx = 16.0;
constexpr double kTickFontPx = 14.0;
constexpr double kTickLengthPx = 5.0;
constexpr int kMinSidePx = 200;
constexpr int kMaxSidePx = 8000;
constexpr double kLineWidthPx = 2.2;
constexpr double kMarkerRadiusPx = 4.0;

std::string quoted(const std::string& name) { return "'" + name + "'"; }

void check_size(const std::string& what, int width, int height) {
  for (const auto& [key, value] : {std::pair{"width_px", width}, std::pair{"height_px", height}}) {
    if (value < kMinSidePx || value > kMaxSidePx) {
      throw ConfigError(what + " " + key, std::to_string(value),
                        "must be in [" + std::to_string(kMinSidePx) + ", " +
                            std::to_string(kMaxSidePx) + "] px");
    }
  }
}

void check_finite(const std::vector<double>& values, const std::string& what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw ConfigError(what + "[" + std::to_string(i) + "] is " +
                        (std::isnan(values[i]) ? "NaN" : "infinite") + ", expected a finite value");
    }
  }
}

void check_errors(const std::optional<std::vector<double>>& errors, std::size_t expected,
                  const std::string& what) {
  if (!errors) return;
  if (errors->size() != expected) {
    throw ConfigError(what + " has " + std::to_string(errors->size()) + " values, expected " +
                      std::to_string(expected));
  }
  check_finite(*errors, what);
  for (std::size_t i = 0; i < errors->size(); ++i) {
    if ((*errors)[i] < 0.0) {
      throw ConfigError(what + "[" + std::to_string(i) + "] = " + std::to_string((*errors)[i]) +
                        ": must be >= 0");
    }
  }
}

// The frame of a chart: where the data area is, given what must fit around it.
struct FrameSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 0;
  int height = 0;
};

// Lays out title, legend, labels and tick labels around the data area. The y range and ticks
// must already be in `frame`.
void place_frame(const FrameSpec& spec, const Legend& legend, PlotFrame& frame,
                 double* legend_top) {
  frame.width_px = spec.width;
  frame.height_px = spec.height;
  const double y_step = frame.y_ticks.size() > 1 ? frame.y_ticks[1] - frame.y_ticks[0] : 1.0;
  double tick_w = 0.0;
  for (const double t : frame.y_ticks) {
    tick_w = std::max(tick_w, detail::measure_text_px(format_tick(t, y_step), kTickFontPx));
  }
  double top = kPlotMarginPx + (spec.title.empty() ? 0.0 : kPlotTitleFontPx + 12.0);
  *legend_top = top;
  const double inner_width = spec.width - 2.0 * kPlotMarginPx;
  if (!legend.empty()) top += legend.height_px(inner_width) + 6.0;
  frame.top_px = std::round(top + 8.0);
  frame.left_px = std::round(kPlotMarginPx + (spec.y_label.empty() ? 0.0 : kLabelFontPx + 10.0) +
                             tick_w + kTickLengthPx + 6.0);
  // Room on the right for half of a last x tick label centred on the axis end.
  frame.right_px = std::round(spec.width - kPlotMarginPx - 12.0);
  frame.bottom_px =
      std::round(spec.height - kPlotMarginPx - (spec.x_label.empty() ? 0.0 : kLabelFontPx + 10.0) -
                 kTickFontPx - kTickLengthPx - 8.0);
  if (frame.right_px - frame.left_px < 40.0 || frame.bottom_px - frame.top_px < 40.0) {
    throw ConfigError("plot " + quoted(spec.title) + " of " + std::to_string(spec.width) + " x " +
                      std::to_string(spec.height) +
                      " px leaves no room for the data once its title, legend and labels are "
                      "placed; make it larger");
  }
}

void draw_chrome(Canvas& canvas, const FrameSpec& spec, const PlotFrame& frame,
                 const Legend& legend, double legend_top, bool vertical_grid) {
  cairo_t* cr = canvas.cr();
  if (!spec.title.empty()) {
    canvas.set_font(kPlotTitleFontPx, true);
    canvas.set_colour(kTextColour);
    canvas.text(spec.title, spec.width / 2.0, kPlotMarginPx + kPlotTitleFontPx * 0.8, 0.5);
  }
  legend.draw(canvas, kPlotMarginPx, legend_top, spec.width - 2.0 * kPlotMarginPx);

  // Gridlines on pixel centres, so one-pixel lines stay crisp.
  cairo_set_line_width(cr, 1.0);
  canvas.set_colour(kGridColour);
  for (const double t : frame.y_ticks) {
    const double y = std::round(frame.y_to_px(t)) + 0.5;
    cairo_move_to(cr, frame.left_px, y);
    cairo_line_to(cr, frame.right_px, y);
  }
  if (vertical_grid) {
    for (const double t : frame.x_ticks) {
      const double x = std::round(frame.x_to_px(t)) + 0.5;
      cairo_move_to(cr, x, frame.top_px);
      cairo_line_to(cr, x, frame.bottom_px);
    }
  }
  cairo_stroke(cr);

  canvas.set_colour(kAxisColour);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, frame.left_px - 0.5, frame.top_px);
  cairo_line_to(cr, frame.left_px - 0.5, frame.bottom_px + 0.5);
  cairo_line_to(cr, frame.right_px, frame.bottom_px + 0.5);
  canvas.set_font(kTickFontPx);
  const double y_step = frame.y_ticks.size() > 1 ? frame.y_ticks[1] - frame.y_ticks[0] : 1.0;
  for (const double t : frame.y_ticks) {
    const double y = std::round(frame.y_to_px(t)) + 0.5;
    cairo_move_to(cr, frame.left_px - 0.5, y);
    cairo_line_to(cr, frame.left_px - 0.5 - kTickLengthPx, y);
  }
  const double x_step = frame.x_ticks.size() > 1 ? frame.x_ticks[1] - frame.x_ticks[0] : 1.0;
  for (const double t : frame.x_ticks) {
    const double x = std::round(frame.x_to_px(t)) + 0.5;
    cairo_move_to(cr, x, frame.bottom_px + 0.5);
    cairo_line_to(cr, x, frame.bottom_px + 0.5 + kTickLengthPx);
  }
  cairo_stroke(cr);
  canvas.set_colour(kTextColour);
  for (const double t : frame.y_ticks) {
    canvas.text(format_tick(t, y_step), frame.left_px - kTickLengthPx - 5.0,
                std::round(frame.y_to_px(t)) + kTickFontPx * 0.36, 1.0);
  }
  for (const double t : frame.x_ticks) {
    canvas.text(format_tick(t, x_step), frame.x_to_px(t),
                frame.bottom_px + kTickLengthPx + 4.0 + kTickFontPx * 0.8, 0.5);
  }
  canvas.set_font(kLabelFontPx);
  if (!spec.x_label.empty()) {
    canvas.text(spec.x_label, (frame.left_px + frame.right_px) / 2.0,
                spec.height - kPlotMarginPx - 4.0, 0.5);
  }
  if (!spec.y_label.empty()) {
    canvas.text_vertical(spec.y_label, kPlotMarginPx, (frame.top_px + frame.bottom_px) / 2.0);
  }
}

// Fills frame's y range and ticks from the data range: the range is the outermost ticks.
void set_y_axis(double lo, double hi, PlotFrame& frame) {
  frame.y_ticks = nice_ticks(lo, hi, 8);
  frame.y_min = frame.y_ticks.front();
  frame.y_max = frame.y_ticks.back();
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int max_ticks, double min_step) {
  MAGEX_CHECK(std::isfinite(lo) && std::isfinite(hi));
  MAGEX_CHECK_LE(lo, hi);
  MAGEX_CHECK_LE(2, max_ticks);
  MAGEX_CHECK_LE(0.0, min_step);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double half = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= half;
    hi += half;
  }
  // Smallest step of the form {1, 2, 5} x 10^k whose ticks cover [lo, hi] in <= max_ticks.
  const double raw = (hi - lo) / (max_ticks - 1);
  double power = std::pow(10.0, std::floor(std::log10(raw)));
  if (min_step > 0.0) power = std::max(power, std::pow(10.0, std::floor(std::log10(min_step))));
  double mantissa = 1.0;
  double step = power;
  for (int guard = 0; guard < 8; ++guard) {
    bool found = false;
    for (const double m : {1.0, 2.0, 5.0, 10.0}) {
      mantissa = m;
      step = m * power;
      if (step < min_step * (1.0 - 1e-9)) continue;
      const double first = std::floor(lo / step + 1e-9);
      const double last = std::ceil(hi / step - 1e-9);
      if (last - first + 1.0 <= max_ticks) {
        found = true;
        break;
      }
    }
    if (found) break;
    power *= 10.0;
  }
  // k * mantissa / 10^n rather than k * step, so that 3 x 0.2 is 0.6 and not 0.6000000000000001.
  const double inverse_power = power < 1.0 ? std::round(1.0 / power) : 0.0;
  auto tick = [&](double k) { return inverse_power > 0.0 ? k * mantissa / inverse_power
                                                         : k * mantissa * power; };
  const double first = std::floor(lo / step + 1e-9);
  const double last = std::ceil(hi / step - 1e-9);
  std::vector<double> ticks;
  for (double k = first; k <= last + 0.5; k += 1.0) {
    ticks.push_back(k == 0.0 ? 0.0 : tick(k));
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  int decimals = 0;
  if (step > 0.0 && std::isfinite(step)) {
    decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  }
  if (std::abs(value) < step * 1e-9) value = 0.0;  // no "-0"
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

void LinePlot::validate() const {
  const std::string what = "line plot " + quoted(title);
  check_size(what, width_px, height_px);
  if (series.empty()) throw ConfigError(what + ": no series to draw");
  for (const Series& s : series) {
    const std::string name = what + " series " + quoted(s.name);
    if (s.xs.empty()) throw ConfigError(name + ": no points (xs and ys are empty)");
    if (s.xs.size() != s.ys.size()) {
      throw ConfigError(name + ": " + std::to_string(s.xs.size()) + " xs but " +
                        std::to_string(s.ys.size()) + " ys, expected as many of each");
    }
    check_finite(s.xs, name + " xs");
    check_finite(s.ys, name + " ys");
    check_errors(s.y_err, s.ys.size(), name + " y_err");
  }
}

void BarPlot::validate() const {
  const std::string what = "bar plot " + quoted(title);
  check_size(what, width_px, height_px);
  if (categories.empty()) throw ConfigError(what + ": no categories to draw");
  if (series.empty()) throw ConfigError(what + ": no series to draw");
  for (const BarSeries& s : series) {
    const std::string name = what + " series " + quoted(s.name);
    if (s.values.size() != categories.size()) {
      throw ConfigError(name + ": " + std::to_string(s.values.size()) + " values for " +
                        std::to_string(categories.size()) + " categories, expected one each");
    }
    check_finite(s.values, name + " values");
    check_errors(s.errors, s.values.size(), name + " errors");
  }
}

PlotFrame render_line_plot(const std::filesystem::path& path, const LinePlot& plot) {
  plot.validate();
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  double y_lo = x_lo;
  double y_hi = -x_lo;
  for (const Series& s : plot.series) {
    for (std::size_t i = 0; i < s.xs.size(); ++i) {
      const double e = s.y_err ? (*s.y_err)[i] : 0.0;
      x_lo = std::min(x_lo, s.xs[i]);
      x_hi = std::max(x_hi, s.xs[i]);
      y_lo = std::min(y_lo, s.ys[i] - e);
      y_hi = std::max(y_hi, s.ys[i] + e);
    }
  }
  if (plot.y_includes_zero) {
    y_lo = std::min(y_lo, 0.0);
    y_hi = std::max(y_hi, 0.0);
  }
  PlotFrame frame;
  set_y_axis(y_lo, y_hi, frame);
  // x spans the data with a little room, so end markers are not cut by the axes; the ticks are
  // the round values inside it.
  const double pad = x_hi > x_lo ? 0.03 * (x_hi - x_lo) : std::max(0.5, 0.1 * std::abs(x_lo));
  frame.x_min = x_lo - pad;
  frame.x_max = x_hi + pad;
  bool whole_xs = true;
  for (const Series& s : plot.series) {
    for (const double x : s.xs) whole_xs = whole_xs && x == std::round(x);
  }
  for (const double t : nice_ticks(x_lo, x_hi, 11, whole_xs ? 1.0 : 0.0)) {
    if (t >= frame.x_min - 1e-9 && t <= frame.x_max + 1e-9) frame.x_ticks.push_back(t);
  }

  std::vector<LegendItem> items;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    items.push_back({LegendSymbol::kLine, agent_colour(static_cast<int>(i)), plot.series[i].name});
  }
  const Legend legend(std::move(items));
  const FrameSpec spec{plot.title, plot.x_label, plot.y_label, plot.width_px, plot.height_px};
  double legend_top = 0.0;
  place_frame(spec, legend, frame, &legend_top);

  Canvas canvas(plot.width_px, plot.height_px);
  cairo_t* cr = canvas.cr();
  draw_chrome(canvas, spec, frame, legend, legend_top, true);

  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const Series& s = plot.series[k];
    if (!s.y_err) continue;
    cairo_new_path(cr);
    for (std::size_t i = 0; i < s.xs.size(); ++i) {
      cairo_line_to(cr, frame.x_to_px(s.xs[i]), frame.y_to_px(s.ys[i] + (*s.y_err)[i]));
    }
    for (std::size_t i = s.xs.size(); i-- > 0;) {
      cairo_line_to(cr, frame.x_to_px(s.xs[i]), frame.y_to_px(s.ys[i] - (*s.y_err)[i]));
    }
    cairo_close_path(cr);
    canvas.set_colour(agent_colour(static_cast<int>(k)), 0.18);
    cairo_fill(cr);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const Series& s = plot.series[k];
    const Colour colour = agent_colour(static_cast<int>(k));
    cairo_new_path(cr);
    for (std::size_t i = 0; i < s.xs.size(); ++i) {
      cairo_line_to(cr, frame.x_to_px(s.xs[i]), frame.y_to_px(s.ys[i]));
    }
    canvas.set_colour(colour);
    cairo_set_line_width(cr, kLineWidthPx);
    cairo_stroke(cr);
    if (static_cast<int>(s.xs.size()) > plot.max_markers) continue;
    for (std::size_t i = 0; i < s.xs.size(); ++i) {
      cairo_new_path(cr);
      cairo_arc(cr, frame.x_to_px(s.xs[i]), frame.y_to_px(s.ys[i]), kMarkerRadiusPx, 0.0,
                2.0 * std::numbers::pi);
      canvas.set_colour(colour);
      cairo_fill_preserve(cr);
      canvas.set_colour(kBackgroundColour);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
    }
  }
  canvas.write_png(path);
  return frame;
}

PlotFrame render_bar_plot(const std::filesystem::path& path, const BarPlot& plot) {
  plot.validate();
  double y_lo = 0.0;
  double y_hi = 0.0;
  for (const BarSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double e = s.errors ? (*s.errors)[i] : 0.0;
      y_lo = std::min(y_lo, s.values[i] - e);
      y_hi = std::max(y_hi, s.values[i] + e);
    }
  }
  PlotFrame frame;
  set_y_axis(y_lo, y_hi, frame);
  const auto num_categories = static_cast<double>(plot.categories.size());
  frame.x_min = -0.5;
  frame.x_max = num_categories - 0.5;

  std::vector<LegendItem> items;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    items.push_back(
        {LegendSymbol::kSwatch, agent_colour(static_cast<int>(i)), plot.series[i].name});
  }
  const Legend legend(std::move(items));
  const FrameSpec spec{plot.title, plot.x_label, plot.y_label, plot.width_px, plot.height_px};
  double legend_top = 0.0;
  place_frame(spec, legend, frame, &legend_top);

  Canvas canvas(plot.width_px, plot.height_px);
  cairo_t* cr = canvas.cr();
  draw_chrome(canvas, spec, frame, legend, legend_top, false);

  canvas.set_font(kTickFontPx);
  canvas.set_colour(kTextColour);
  for (std::size_t i = 0; i < plot.categories.size(); ++i) {
    canvas.text(plot.categories[i], frame.x_to_px(static_cast<double>(i)),
                frame.bottom_px + 4.0 + kTickFontPx * 0.8, 0.5);
  }
  const double bar_w = 0.8 / static_cast<double>(plot.series.size());
  const double zero_px = frame.y_to_px(0.0);
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const BarSeries& s = plot.series[k];
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double x0 = static_cast<double>(i) - 0.4 + static_cast<double>(k) * bar_w;
      // A one-pixel gap on each side keeps neighbouring bars apart.
      const double left = frame.x_to_px(x0) + 1.0;
      const double right = frame.x_to_px(x0 + bar_w) - 1.0;
      const double top = frame.y_to_px(s.values[i]);
      cairo_rectangle(cr, left, std::min(top, zero_px), right - left, std::abs(zero_px - top));
      canvas.set_colour(agent_colour(static_cast<int>(k)));
      cairo_fill(cr);
      // Whiskers on a pixel centre, so they are crisp.
      const double mid = std::floor((left + right) / 2.0) + 0.5;
      if (s.errors && (*s.errors)[i] > 0.0) {
        const double e = (*s.errors)[i];
        const double cap = std::min(6.0, (right - left) / 3.0);
        canvas.set_colour(kAxisColour);
        cairo_set_line_width(cr, 1.5);
        cairo_move_to(cr, mid, frame.y_to_px(s.values[i] - e));
        cairo_line_to(cr, mid, frame.y_to_px(s.values[i] + e));
        for (const double v : {s.values[i] - e, s.values[i] + e}) {
          cairo_move_to(cr, mid - cap, frame.y_to_px(v));
          cairo_line_to(cr, mid + cap, frame.y_to_px(v));
        }
        cairo_stroke(cr);
      }
      if (plot.show_values) {
        const double e = s.errors ? (*s.errors)[i] : 0.0;
        const double end = s.values[i] >= 0.0 ? frame.y_to_px(s.values[i] + e) - 4.0
                                               : frame.y_to_px(s.values[i] - e) + 13.0;
        canvas.set_font(11.0);
        canvas.set_colour(kTextColour);
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.3g", s.values[i]);
        canvas.text(buffer, mid, end, 0.5);
      }
    }
  }
  if (frame.y_min < 0.0) {
    canvas.set_colour(kAxisColour);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, frame.left_px, std::round(zero_px) + 0.5);
    cairo_line_to(cr, frame.right_px, std::round(zero_px) + 0.5);
    cairo_stroke(cr);
  }
  canvas.write_png(path);
  return frame;
}

}  // namespace magex::viz
