// SPDX-License-Identifier: MIT
#include "magex/viz/plot.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/viz/colour.hpp"
#include "png_image.hpp"
#include "test_support.hpp"

namespace magex::viz {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::PngImage;

class PlotTest : public ::testing::Test {
 protected:
  // Pictures of a failed test are kept for inspection.
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_ = magex::testing::make_temp_dir("viz-plot");
};

LinePlot one_series() {
  LinePlot plot;
  plot.title = "Distance per agent";
  plot.x_label = "agents";
  plot.y_label = "distance (cells)";
  plot.series = {{"centralised", {1, 2, 3, 4, 5}, {120, 90, 70, 64, 50}, std::nullopt}};
  return plot;
}

bool is_step_of_125(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  return std::abs(mantissa - 1.0) < 1e-9 || std::abs(mantissa - 2.0) < 1e-9 ||
         std::abs(mantissa - 5.0) < 1e-9;
}

TEST(NiceTicks, PicksRoundStepsThatCoverTheRange) {
  EXPECT_THAT(nice_ticks(0.0, 10.0, 6), ElementsAre(0, 2, 4, 6, 8, 10));
  EXPECT_THAT(nice_ticks(0.0, 10.0, 11), ElementsAre(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10));
  EXPECT_THAT(nice_ticks(47.0, 123.0, 8), ElementsAre(40, 60, 80, 100, 120, 140));
  EXPECT_THAT(nice_ticks(-0.3, 0.7, 7), ElementsAre(-0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8));
  EXPECT_THAT(nice_ticks(-0.3, 0.7, 6), ElementsAre(-0.5, 0.0, 0.5, 1.0));
  EXPECT_THAT(nice_ticks(1.0, 5.0, 11), ElementsAre(1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5));
  EXPECT_THAT(nice_ticks(1.0, 5.0, 11, 1.0), ElementsAre(1, 2, 3, 4, 5));
  EXPECT_THAT(nice_ticks(0.0, 0.5, 11, 1.0), ElementsAre(0, 1));
  for (const auto& [lo, hi] : {std::pair{0.013, 0.0871}, std::pair{-5e4, 3e5}, std::pair{1.0, 1.0},
                               std::pair{0.0, 0.0}, std::pair{-7.0, -2.0}}) {
    const std::vector<double> ticks = nice_ticks(lo, hi, 8);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    EXPECT_LE(ticks.size(), 8u) << lo << " " << hi;
    EXPECT_LE(ticks.front(), lo);
    EXPECT_GE(ticks.back(), hi);
    const double step = ticks[1] - ticks[0];
    EXPECT_TRUE(is_step_of_125(step)) << "step " << step;
  }
}

TEST(FormatTick, UsesTheDecimalsTheStepNeeds) {
  EXPECT_EQ(format_tick(1000.0, 200.0), "1000");
  EXPECT_EQ(format_tick(0.25, 0.05), "0.25");
  EXPECT_EQ(format_tick(2.5, 0.5), "2.5");
  EXPECT_EQ(format_tick(-1e-17, 0.2), "0.0");
  EXPECT_EQ(format_tick(3.0, 1.0), "3");
}

TEST_F(PlotTest, LinePlotHasTheRequestedSizeAndPointsLandWhereTheAxesSay) {
  const LinePlot plot = one_series();
  const auto path = dir_ / "line.png";
  const PlotFrame frame = render_line_plot(path, plot);
  ASSERT_TRUE(std::filesystem::exists(path));
  const PngImage png(path);
  EXPECT_EQ(png.width(), 900);
  EXPECT_EQ(png.height(), 600);
  EXPECT_EQ(frame.width_px, 900);
  // Axis ranges cover the data with round y ticks at the ends.
  EXPECT_LE(frame.y_min, 50.0);
  EXPECT_GE(frame.y_max, 120.0);
  EXPECT_DOUBLE_EQ(frame.y_min, frame.y_ticks.front());
  EXPECT_DOUBLE_EQ(frame.y_max, frame.y_ticks.back());
  EXPECT_TRUE(is_step_of_125(frame.y_ticks[1] - frame.y_ticks[0]));
  EXPECT_THAT(frame.x_ticks, ElementsAre(1, 2, 3, 4, 5));  // whole xs: no half steps
  // The data area is inside the image with room for labels.
  EXPECT_GT(frame.left_px, 50.0);
  EXPECT_LT(frame.right_px, 900.0);
  EXPECT_GT(frame.top_px, 40.0);
  EXPECT_LT(frame.bottom_px, 560.0);
  for (std::size_t i = 0; i < plot.series[0].xs.size(); ++i) {
    const double x = frame.x_to_px(plot.series[0].xs[i]);
    const double y = frame.y_to_px(plot.series[0].ys[i]);
    EXPECT_EQ(png.at(x, y), agent_colour(0)) << "point " << i;
  }
  // A point's pixel matches the linear map from the axis ends.
  const double x3 = frame.left_px + (3.0 - frame.x_min) / (frame.x_max - frame.x_min) *
                                        (frame.right_px - frame.left_px);
  EXPECT_DOUBLE_EQ(frame.x_to_px(3.0), x3);
  // Far from the line, the top y tick has a gridline and the inside of the frame is white.
  const double grid_y = std::round(frame.y_to_px(frame.y_ticks.back()));
  EXPECT_EQ(png.at(static_cast<int>(frame.right_px) - 40, static_cast<int>(grid_y)), kGridColour);
  EXPECT_EQ(png.at(frame.right_px - 40.0, grid_y + 5.0), kBackgroundColour);
  // The y axis runs down the left edge of the frame.
  EXPECT_EQ(png.at(static_cast<int>(frame.left_px) - 1, static_cast<int>(frame.bottom_px) - 30),
            kAxisColour);
}

TEST_F(PlotTest, SeriesGetTheirOwnColoursAndErrorBandsAreShaded) {
  LinePlot plot = one_series();
  plot.series.push_back({"decentralised", {1, 2, 3, 4, 5}, {140, 110, 95, 90, 85},
                         std::vector<double>{10, 10, 10, 10, 10}});
  plot.y_includes_zero = true;
  const auto path = dir_ / "two.png";
  const PlotFrame frame = render_line_plot(path, plot);
  EXPECT_DOUBLE_EQ(frame.y_min, 0.0);
  const PngImage png(path);
  EXPECT_EQ(png.at(frame.x_to_px(2), frame.y_to_px(110)), agent_colour(1));
  EXPECT_EQ(png.at(frame.x_to_px(2), frame.y_to_px(90)), agent_colour(0));
  // Inside the band, away from the line: a light tint of series 1's colour.
  const Colour band = png.at(frame.x_to_px(2.5), frame.y_to_px(102.5 + 7.0));
  EXPECT_NE(band, kBackgroundColour);
  EXPECT_GT(testing::luminance(band), 180.0);
  EXPECT_GT(band.r, band.b) << "orange tint expected, got " << to_string(band);
  // Outside the band it is white again.
  EXPECT_EQ(png.at(frame.x_to_px(2.5), frame.y_to_px(102.5 + 20.0)), kBackgroundColour);
}

TEST_F(PlotTest, ManyPointsAreDrawnWithoutMarkers) {
  LinePlot plot;
  plot.title = "Training";
  Series s{"loss", {}, {}, std::nullopt};
  for (int i = 0; i < 100; ++i) {
    s.xs.push_back(i);
    s.ys.push_back(100.0 / (1.0 + i));
  }
  plot.series = {s};
  const auto path = dir_ / "long.png";
  const PlotFrame frame = render_line_plot(path, plot);
  plot.max_markers = 100;
  const auto marked_path = dir_ / "long-marked.png";
  render_line_plot(marked_path, plot);
  const PngImage png(path);
  const PngImage marked(marked_path);
  // Two pixels above a point on a nearly flat stretch: inside a marker, outside the line.
  const double x = frame.x_to_px(85);
  const double y = frame.y_to_px(s.ys[85]);
  EXPECT_EQ(marked.at(x, y - 2.0), agent_colour(0));
  EXPECT_NE(png.at(x, y - 2.0), agent_colour(0));
  EXPECT_EQ(png.at(x, y), agent_colour(0));
}

TEST_F(PlotTest, BarsStandOnZeroInTheirSeriesColour) {
  BarPlot plot;
  plot.title = "Figure 5";
  plot.x_label = "agents";
  plot.y_label = "distance";
  plot.categories = {"1", "2", "3", "4"};
  plot.series = {{"centralised", {100, 80, 60, 50}, std::vector<double>{5, 5, 5, 5}},
                 {"decentralised", {110, 95, 85, 80}, std::nullopt}};
  const auto path = dir_ / "bars.png";
  const PlotFrame frame = render_bar_plot(path, plot);
  const PngImage png(path);
  EXPECT_EQ(png.width(), 900);
  EXPECT_EQ(png.height(), 600);
  EXPECT_DOUBLE_EQ(frame.y_min, 0.0);
  EXPECT_GE(frame.y_max, 110.0);
  EXPECT_DOUBLE_EQ(frame.x_min, -0.5);
  EXPECT_DOUBLE_EQ(frame.x_max, 3.5);
  for (std::size_t c = 0; c < 4; ++c) {
    for (std::size_t k = 0; k < 2; ++k) {
      const double value = plot.series[k].values[c];
      // Series k's bar in category c spans [c - 0.4 + 0.4 k, c + 0.4 k]; a quarter from its left.
      const double x = frame.x_to_px(static_cast<double>(c) - 0.4 + 0.4 * static_cast<double>(k) +
                                     0.1);
      EXPECT_EQ(png.at(x, frame.y_to_px(value / 2.0)), agent_colour(static_cast<int>(k)))
          << "category " << c << " series " << k;
      EXPECT_NE(png.at(x, frame.y_to_px(value) - 3.0), agent_colour(static_cast<int>(k)));
    }
  }
  // The error whisker of the first bar reaches above its top.
  const int mid = static_cast<int>(frame.x_to_px(-0.2));
  double darkest = 255.0;
  for (int x = mid - 1; x <= mid + 1; ++x) {
    const int y = static_cast<int>(frame.y_to_px(103.0));
    darkest = std::min(darkest, testing::luminance(png.at(x, y)));
  }
  EXPECT_LT(darkest, 100.0);
}

TEST_F(PlotTest, NegativeBarsHangBelowZero) {
  BarPlot plot;
  plot.categories = {"a", "b"};
  plot.series = {{"gain", {3.0, -2.0}, std::nullopt}};
  const auto path = dir_ / "negative.png";
  const PlotFrame frame = render_bar_plot(path, plot);
  EXPECT_LT(frame.y_min, -1.9);
  const PngImage png(path);
  EXPECT_EQ(png.at(frame.x_to_px(1.0), frame.y_to_px(-1.0)), agent_colour(0));
  EXPECT_NE(png.at(frame.x_to_px(1.0), frame.y_to_px(0.5)), agent_colour(0));
}

TEST_F(PlotTest, EmptyOrNonFiniteDataIsAConfigError) {
  const auto path = dir_ / "bad.png";
  LinePlot plot = one_series();
  plot.series.clear();
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("line plot 'Distance per agent': no series")));
  plot = one_series();
  plot.series[0].xs.clear();
  plot.series[0].ys.clear();
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("series 'centralised': no points")));
  plot = one_series();
  plot.series[0].ys[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("ys[2] is NaN")));
  plot = one_series();
  plot.series[0].xs[0] = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("xs[0] is infinite")));
  plot = one_series();
  plot.series[0].ys.pop_back();
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("5 xs but 4 ys")));
  plot = one_series();
  plot.series[0].y_err = std::vector<double>{1, 1, -1, 1, 1};
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("y_err[2] = -1")));
  plot = one_series();
  plot.width_px = 50;
  EXPECT_THAT([&] { render_line_plot(path, plot); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("width_px' = 50")));

  BarPlot bars;
  bars.title = "bars";
  EXPECT_THAT([&] { render_bar_plot(path, bars); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("no categories")));
  bars.categories = {"1", "2"};
  EXPECT_THAT([&] { render_bar_plot(path, bars); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("no series")));
  bars.series = {{"s", {1.0}, std::nullopt}};
  EXPECT_THAT([&] { render_bar_plot(path, bars); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("1 values for 2 categories")));
  bars.series = {{"s", {1.0, std::nan("")}, std::nullopt}};
  EXPECT_THAT([&] { render_bar_plot(path, bars); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("values[1] is NaN")));
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(PlotTest, UnwritablePathIsAnInputErrorNamingIt) {
  const auto path = dir_ / "missing" / "line.png";
  try {
    render_line_plot(path, one_series());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
  }
  BarPlot bars;
  bars.categories = {"1"};
  bars.series = {{"s", {1.0}, std::nullopt}};
  EXPECT_THROW(render_bar_plot(path, bars), InputError);
}

}  // namespace
}  // namespace magex::viz
