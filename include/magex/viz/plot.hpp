// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace magex::viz {

/// One named line of a LinePlot: points (xs[i], ys[i]) joined in the order given, with an
/// optional symmetric error (a shaded band ys[i] -/+ y_err[i], e.g. one standard deviation).
struct Series {
  std::string name;
  std::vector<double> xs;
  std::vector<double> ys;
  std::optional<std::vector<double>> y_err;  ///< same length as ys, each >= 0
};

/// A line chart: axes with round-number ticks (whole numbers on x when every x is whole), light
/// gridlines, a legend row under the title, one colour per series (agent_colour(i) for series i).
/// Aggregate with defaults.
struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  int width_px = 900;
  int height_px = 600;
  /// A series with at most this many points also gets a round marker at each point.
  int max_markers = 60;
  /// Stretch the y axis to include 0 (distances, counts).
  bool y_includes_zero = false;

  /// Throws ConfigError: no series, a series with no points, xs/ys/y_err of different lengths,
  /// a NaN or infinite value, a negative error, an image size outside [200, 8000] px.
  void validate() const;
};

/// One named group member of a BarPlot: values[i] is the bar in category i.
struct BarSeries {
  std::string name;
  std::vector<double> values;
  std::optional<std::vector<double>> errors;  ///< whisker half-lengths, same length, each >= 0
};

/// A grouped bar chart: one group per category along x (team sizes, say), one bar per series
/// in each group (centralised, decentralised), y from zero (or below, for negative values).
struct BarPlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  int width_px = 900;
  int height_px = 600;
  /// Write each bar's value above it.
  bool show_values = false;

  /// Throws ConfigError: no categories or series, a series whose length differs from the
  /// number of categories, a NaN or infinite value, a negative error, a bad image size.
  void validate() const;
};

/// Where the data area of a rendered chart lies and how data maps onto it.
struct PlotFrame {
  int width_px = 0;
  int height_px = 0;
  double left_px = 0.0;    ///< image x of x_min
  double right_px = 0.0;   ///< image x of x_max
  double top_px = 0.0;     ///< image y of y_max
  double bottom_px = 0.0;  ///< image y of y_min
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;
  std::vector<double> x_ticks;  ///< tick values on x (line plots; empty for bar plots)
  std::vector<double> y_ticks;  ///< tick values on y

  double x_to_px(double x) const {
    return left_px + (x - x_min) / (x_max - x_min) * (right_px - left_px);
  }
  double y_to_px(double y) const {
    return bottom_px - (y - y_min) / (y_max - y_min) * (bottom_px - top_px);
  }
};

/// Round tick values covering [lo, hi] (Heckbert 1990, "Nice numbers for graph labels"): a step
/// of 1, 2 or 5 times a power of ten giving at most about `max_ticks` ticks; the first tick is
/// <= lo and the last >= hi, and the step is at least `min_step` (1 for whole-number data such as
/// team sizes). lo == hi is widened around the value. Precondition: finite, lo <= hi,
/// max_ticks >= 2, min_step >= 0.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks = 8, double min_step = 0.0);

/// Formats a tick value with as many decimals as the tick step needs ("0.25", "1000", "2.5").
std::string format_tick(double value, double step);

/// Renders a line chart as a PNG written atomically. Throws ConfigError (see LinePlot::validate),
/// InputError naming `path` when it cannot be written.
PlotFrame render_line_plot(const std::filesystem::path& path, const LinePlot& plot);

/// Renders a grouped bar chart as a PNG written atomically. In the returned frame category i is
/// centred at x = i (x_min = -0.5, x_max = n - 0.5) and its group of bars spans [i - 0.4, i + 0.4],
/// split equally between the series in their order. Throws ConfigError (see
/// BarPlot::validate), InputError naming `path` when it cannot be written.
PlotFrame render_bar_plot(const std::filesystem::path& path, const BarPlot& plot);

}  // namespace magex::viz
