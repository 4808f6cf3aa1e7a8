// SPDX-License-Identifier: MIT
#include "magex/viz/render.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/segment_colours.hpp"
#include "png_image.hpp"
#include "test_support.hpp"

namespace magex::viz {
namespace {

using ::testing::HasSubstr;
using testing::PngImage;

constexpr double kRenderInf = std::numeric_limits<double>::infinity();

// A ring corridor around a block of wall.
const char* const kRing = R"(
  #########
  #.......#
  #.#####.#
  #.......#
  #########
)";

RenderOptions scaled(double pixels_per_cell) {
  RenderOptions options;
  options.pixels_per_cell = pixels_per_cell;
  return options;
}

std::vector<sim::TraceEntry> straight_path(int agent, int y, int x0, int x1) {
  std::vector<sim::TraceEntry> trace;
  for (int x = x0; x <= x1; ++x) trace.push_back({agent, static_cast<double>(x - x0), Cell{x, y}});
  return trace;
}

class RenderTest : public ::testing::Test {
 protected:
  // Pictures of a failed test are kept for inspection.
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_ = magex::testing::make_temp_dir("viz-render");
  map::GridMap map_ = map::GridMap::from_ascii(kRing);
};

TEST_F(RenderTest, WallsAreDarkAndFreeCellsLight) {
  const auto path = dir_ / "map.png";
  const MapImageLayout layout = render_exploration(path, map_, {}, {}, 0, Cell{1, 1}, scaled(20));
  ASSERT_TRUE(std::filesystem::exists(path));
  const PngImage png(path);
  EXPECT_EQ(png.width(), layout.width_px);
  EXPECT_EQ(png.height(), layout.height_px);
  ASSERT_EQ(layout.panels.size(), 1u);
  const MapPanelLayout& p = layout.panels[0];
  EXPECT_DOUBLE_EQ(p.pixels_per_cell, 20.0);
  EXPECT_EQ(png.at(p.centre_x_px({4, 2}), p.centre_y_px({4, 2})), kWallColour);
  EXPECT_LT(testing::luminance(png.at(p.centre_x_px({0, 0}), p.centre_y_px({0, 0}))), 60.0);
  EXPECT_EQ(png.at(p.centre_x_px({4, 1}), p.centre_y_px({4, 1})), kFreeColour);
  EXPECT_GT(testing::luminance(png.at(p.centre_x_px({7, 3}), p.centre_y_px({7, 3}))), 200.0);
  // The map fits inside the image with a margin.
  EXPECT_GE(p.left_px, 10.0);
  EXPECT_LE(p.left_px + 9 * 20.0, layout.width_px - 10.0);
  EXPECT_LE(p.top_px + 5 * 20.0, layout.height_px - 10.0);
}

TEST_F(RenderTest, TracePixelsHaveTheirAgentsColour) {
  std::vector<sim::TraceEntry> trace = straight_path(0, 1, 1, 7);
  const auto second = straight_path(1, 3, 1, 7);
  trace.insert(trace.end(), second.begin(), second.end());
  const auto path = dir_ / "trace.png";
  const MapImageLayout layout =
      render_exploration(path, map_, {}, trace, 2, Cell{1, 1}, scaled(20));
  const PngImage png(path);
  const MapPanelLayout& p = layout.panels[0];
  EXPECT_EQ(png.at(p.centre_x_px({4, 1}), p.centre_y_px({4, 1})), agent_colour(0));
  EXPECT_EQ(png.at(p.centre_x_px({4, 3}), p.centre_y_px({4, 3})), agent_colour(1));
  EXPECT_NE(agent_colour(0), agent_colour(1));
  // The line is thin: the top of the same cell is still free.
  EXPECT_EQ(png.at(p.centre_x_px({4, 1}), p.top_px + 20.0 + 2.0), kFreeColour);
  // No trace on the left column, which no agent visited after its start.
  EXPECT_EQ(png.at(p.centre_x_px({1, 2}), p.centre_y_px({1, 2})), kFreeColour);
}

TEST_F(RenderTest, TraceIsDrawnInTimeOrderWhateverTheInputOrder) {
  // Agent 0 goes right along row 1 then down the right column; listed backwards. Drawn in time
  // order the path has no segment from (7, 3) straight back to (1, 1), so (4, 2)'s wall stays
  // dark, and the right column carries the path.
  std::vector<sim::TraceEntry> trace = straight_path(0, 1, 1, 7);
  trace.push_back({0, 7.0, Cell{7, 2}});
  trace.push_back({0, 8.0, Cell{7, 3}});
  std::reverse(trace.begin(), trace.end());
  const auto path = dir_ / "order.png";
  const MapImageLayout layout =
      render_exploration(path, map_, {}, trace, 1, Cell{1, 1}, scaled(20));
  const PngImage png(path);
  const MapPanelLayout& p = layout.panels[0];
  EXPECT_EQ(png.at(p.centre_x_px({7, 2}), p.centre_y_px({7, 2})), agent_colour(0));
  EXPECT_EQ(png.at(p.centre_x_px({4, 2}), p.centre_y_px({4, 2})), kWallColour);
}

TEST_F(RenderTest, DetectionTimesTintCellsAndNeverDetectedCellsAreMarked) {
  std::vector<double> first_detected(map_.size(), 5.0);
  first_detected[map_.index({1, 1})] = 0.0;
  first_detected[map_.index({7, 1})] = 10.0;
  first_detected[map_.index({4, 3})] = kRenderInf;
  const auto path = dir_ / "detected.png";
  const MapImageLayout layout =
      render_exploration(path, map_, first_detected, {}, 1, Cell{1, 3}, scaled(20));
  const PngImage png(path);
  const MapPanelLayout& p = layout.panels[0];
  EXPECT_EQ(png.at(p.centre_x_px({1, 1}), p.centre_y_px({1, 1})), kDetectedEarlyColour);
  EXPECT_EQ(png.at(p.centre_x_px({7, 1}), p.centre_y_px({7, 1})), kDetectedLateColour);
  EXPECT_EQ(png.at(p.centre_x_px({4, 3}), p.centre_y_px({4, 3})), kUndetectedColour);
  // Halfway in time is between the two tints.
  const Colour mid = png.at(p.centre_x_px({4, 1}), p.centre_y_px({4, 1}));
  EXPECT_GT(mid.r, kDetectedEarlyColour.r);
  EXPECT_LT(mid.r, kDetectedLateColour.r);
  // Walls are not tinted.
  EXPECT_EQ(png.at(p.centre_x_px({4, 2}), p.centre_y_px({4, 2})), kWallColour);
}

TEST_F(RenderTest, StartIsABlackRingWithAWhiteCentre) {
  const auto path = dir_ / "start.png";
  const MapImageLayout layout = render_exploration(path, map_, {}, {}, 1, Cell{4, 3}, scaled(20));
  const PngImage png(path);
  const MapPanelLayout& p = layout.panels[0];
  const double cx = p.centre_x_px({4, 3});
  const double cy = p.centre_y_px({4, 3});
  EXPECT_EQ(png.at(cx, cy), kBackgroundColour);
  EXPECT_EQ(png.at(cx + 9.0, cy), kStartColour);
  EXPECT_EQ(png.at(cx, cy - 9.0), kStartColour);
}

TEST_F(RenderTest, AutomaticScaleMakesPaperSizedImages) {
  const map::GridMap wide(145, 122, map::Occupancy::kFree);
  const auto path = dir_ / "wide.png";
  const MapImageLayout layout = render_exploration(path, wide, {}, {}, 4, Cell{3, 3});
  EXPECT_GE(layout.width_px, 800);
  EXPECT_LE(layout.width_px, 1000);
  EXPECT_DOUBLE_EQ(layout.panels[0].pixels_per_cell, 6.0);  // floor(900 / 145)
  const map::GridMap tall(60, 180, map::Occupancy::kFree);
  const MapImageLayout tall_layout = render_exploration(dir_ / "tall.png", tall, {}, {}, 4, {});
  EXPECT_LE(tall_layout.height_px, 1100);
  EXPECT_DOUBLE_EQ(tall_layout.panels[0].pixels_per_cell, 5.0);
  EXPECT_EQ(PngImage(dir_ / "tall.png").height(), tall_layout.height_px);
}

TEST_F(RenderTest, TitleAndLegendTakeRoomAboveAndBelowTheMap) {
  RenderOptions options = scaled(20);
  const MapImageLayout bare = render_exploration(dir_ / "bare.png", map_, {}, {}, 2, Cell{1, 1},
                                                 [&] {
                                                   RenderOptions o = options;
                                                   o.show_legend = false;
                                                   return o;
                                                 }());
  options.title = "Exploration";
  const MapImageLayout full = render_exploration(dir_ / "full.png", map_, {}, {}, 2, Cell{1, 1},
                                                 options);
  EXPECT_GT(full.panels[0].top_px, bare.panels[0].top_px);
  EXPECT_GT(full.height_px, bare.height_px + 40);
  // The legend shows the agents' colours somewhere below the map.
  const PngImage png(dir_ / "full.png");
  bool found = false;
  const int below = static_cast<int>(full.panels[0].top_px + 5 * 20.0) + 2;
  for (int y = below; y < png.height() && !found; ++y) {
    for (int x = 0; x < png.width() && !found; ++x) found = png.at(x, y) == agent_colour(1);
  }
  EXPECT_TRUE(found);
}

TEST_F(RenderTest, TracePanelsSitSideBySideWithTheirOwnTraces) {
  const auto first = straight_path(0, 1, 1, 7);
  const auto second = straight_path(0, 3, 1, 7);
  const std::vector<TracePanel> panels = {{"planner A", first}, {"planner B", second}};
  const auto path = dir_ / "panels.png";
  const MapImageLayout layout = render_traces(path, map_, panels, 1, Cell{1, 1}, scaled(20));
  ASSERT_EQ(layout.panels.size(), 2u);
  EXPECT_DOUBLE_EQ(layout.panels[0].top_px, layout.panels[1].top_px);
  EXPECT_GE(layout.panels[1].left_px, layout.panels[0].left_px + 9 * 20.0);
  const PngImage png(path);
  const MapPanelLayout& a = layout.panels[0];
  const MapPanelLayout& b = layout.panels[1];
  EXPECT_EQ(png.at(a.centre_x_px({4, 1}), a.centre_y_px({4, 1})), agent_colour(0));
  EXPECT_EQ(png.at(a.centre_x_px({4, 3}), a.centre_y_px({4, 3})), kFreeColour);
  EXPECT_EQ(png.at(b.centre_x_px({4, 3}), b.centre_y_px({4, 3})), agent_colour(0));
  EXPECT_EQ(png.at(b.centre_x_px({4, 1}), b.centre_y_px({4, 1})), kFreeColour);

  RenderOptions stacked = scaled(20);
  stacked.panels_per_row = 1;
  const MapImageLayout column =
      render_traces(dir_ / "column.png", map_, panels, 1, {1, 1}, stacked);
  EXPECT_DOUBLE_EQ(column.panels[0].left_px, column.panels[1].left_px);
  EXPECT_GE(column.panels[1].top_px, column.panels[0].top_px + 5 * 20.0);
}

TEST_F(RenderTest, UnwritablePathIsAnInputErrorNamingIt) {
  const auto path = dir_ / "no-such-folder" / "map.png";
  try {
    render_exploration(path, map_, {}, {}, 1, Cell{1, 1});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    EXPECT_EQ(e.path(), path.string());
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(RenderTest, DataThatDoesNotFitTheMapIsAConfigError) {
  const auto path = dir_ / "bad.png";
  const std::vector<double> short_times(3, 0.0);
  EXPECT_THAT([&] { render_exploration(path, map_, short_times, {}, 1, {1, 1}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("first_detected has 3 entries")));
  const std::vector<sim::TraceEntry> bad_agent = {{2, 0.0, Cell{1, 1}}};
  EXPECT_THAT([&] { render_exploration(path, map_, {}, bad_agent, 2, {1, 1}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("agent 2 is outside [0, 2)")));
  const std::vector<sim::TraceEntry> off_map = {{0, 0.0, Cell{9, 1}}};
  EXPECT_THAT([&] { render_exploration(path, map_, {}, off_map, 1, {1, 1}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("cell (9, 1) is off the 9 x 5 map")));
  EXPECT_THAT([&] { render_exploration(path, map_, {}, {}, 1, {-1, 0}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("'start' = (-1, 0)")));
  EXPECT_THAT([&] { render_exploration(path, map::GridMap(), {}, {}, 1, {0, 0}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("map is empty")));
  EXPECT_THAT([&] { render_exploration(path, map_, {}, {}, 1, {1, 1}, scaled(-2)); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("'pixels_per_cell' = -2")));
  EXPECT_THAT([&] { render_exploration(path, map_, {}, {}, 1, {1, 1}, scaled(5000)); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("lower pixels_per_cell")));
  EXPECT_THAT([&] { render_traces(path, map_, {}, 1, {1, 1}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("no panels")));
  const std::vector<TracePanel> panels = {{"hungarian", off_map}};
  EXPECT_THAT([&] { render_traces(path, map_, panels, 1, {1, 1}); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("panel 'hungarian': trace entry 0")));
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Two rooms joined by a door; the right room's corner cell (8, 3) is free but in no segment.
const char* const kRenderRooms = R"(
  ##########
  #...#....#
  #........#
  #...#....#
  ##########
)";

seg::RegionGraph two_rooms(const map::GridMap& map) {
  seg::RegionGraph graph;
  graph.width = map.width();
  graph.height = map.height();
  graph.labels.assign(map.size(), -1);
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!map.is_free(i)) continue;
    graph.labels[i] = map.cell(i).x <= 4 ? 0 : 1;
  }
  graph.labels[map.index({8, 3})] = -1;
  graph.nodes = {{0, Cell{2, 2}, 10}, {1, Cell{6, 2}, 11}};
  graph.edges = {{0, 1, 4.0, 1.0}};
  graph.centre_distance = {0.0, 4.0, 4.0, 0.0};
  return graph;
}

TEST_F(RenderTest, SegmentsAreFilledWithDistinctColoursAndCentresAreStars) {
  const map::GridMap rooms = map::GridMap::from_ascii(kRenderRooms);
  const seg::RegionGraph graph = two_rooms(rooms);
  RenderOptions options = scaled(30);
  options.max_node_ids = 0;
  const auto path = dir_ / "segments.png";
  const MapImageLayout layout = render_segments(path, rooms, graph, options);
  const PngImage png(path);
  const MapPanelLayout& p = layout.panels[0];
  const std::vector<int> palette = assign_segment_colours(graph);
  ASSERT_EQ(palette.size(), 2u);
  const Colour left = segment_colour(palette[0]);
  const Colour right = segment_colour(palette[1]);
  EXPECT_NE(left, right);
  EXPECT_EQ(png.at(p.centre_x_px({1, 1}), p.centre_y_px({1, 1})), left);
  EXPECT_EQ(png.at(p.centre_x_px({3, 3}), p.centre_y_px({3, 3})), left);
  EXPECT_EQ(png.at(p.centre_x_px({8, 1}), p.centre_y_px({8, 1})), right);
  EXPECT_EQ(png.at(p.centre_x_px({8, 3}), p.centre_y_px({8, 3})), kUnlabelledColour);
  EXPECT_EQ(png.at(p.centre_x_px({4, 1}), p.centre_y_px({4, 1})), kWallColour);
  // Stars at the centres; a star's tip above the centre but not the cell's corner.
  for (const Cell c : {Cell{2, 2}, Cell{6, 2}}) {
    EXPECT_EQ(png.at(p.centre_x_px(c), p.centre_y_px(c)), kStarColour);
    EXPECT_EQ(png.at(p.centre_x_px(c), p.centre_y_px(c) - 10.0), kStarColour);
    EXPECT_NE(png.at(p.left_px + c.x * 30.0 + 1.0, p.top_px + c.y * 30.0 + 1.0), kStarColour);
  }
  // The edge darkens the door cell between the centres.
  const Colour door = png.at(p.centre_x_px({4, 2}), p.centre_y_px({4, 2}));
  EXPECT_LT(testing::luminance(door), testing::luminance(left) - 60.0);
}

TEST_F(RenderTest, SegmentEdgesCanBeHidden) {
  const map::GridMap rooms = map::GridMap::from_ascii(kRenderRooms);
  RenderOptions options = scaled(30);
  options.show_edges = false;
  options.max_node_ids = 0;
  const auto path = dir_ / "no-edges.png";
  const MapImageLayout layout = render_segments(path, rooms, two_rooms(rooms), options);
  const PngImage png(path);
  const MapPanelLayout& p = layout.panels[0];
  const Colour door = png.at(p.centre_x_px({4, 2}), p.centre_y_px({4, 2}));
  EXPECT_EQ(door, segment_colour(assign_segment_colours(two_rooms(rooms))[0]));
}

TEST_F(RenderTest, NodeIdsAreWrittenBesideTheStarsOfSmallGraphs) {
  const map::GridMap rooms = map::GridMap::from_ascii(kRenderRooms);
  const seg::RegionGraph graph = two_rooms(rooms);
  RenderOptions options = scaled(30);
  options.show_edges = false;
  // Counts dark pixels in the box above and right of node 1's star, where its id goes.
  auto dark_pixels_by_star = [&](const std::filesystem::path& path) {
    const MapImageLayout layout = render_segments(path, rooms, graph, options);
    const PngImage png(path);
    const MapPanelLayout& p = layout.panels[0];
    const int x0 = static_cast<int>(p.centre_x_px({6, 2}) + 12.0);
    const int y0 = static_cast<int>(p.centre_y_px({6, 2}) - 28.0);
    int dark = 0;
    for (int y = y0; y < y0 + 22; ++y) {
      for (int x = x0; x < x0 + 16; ++x) dark += testing::luminance(png.at(x, y)) < 80.0 ? 1 : 0;
    }
    return dark;
  };
  EXPECT_GT(dark_pixels_by_star(dir_ / "ids.png"), 10);
  options.max_node_ids = 1;  // the graph has two nodes
  EXPECT_EQ(dark_pixels_by_star(dir_ / "no-ids.png"), 0);
}

TEST_F(RenderTest, RegionGraphThatDoesNotFitTheMapIsAConfigError) {
  const map::GridMap rooms = map::GridMap::from_ascii(kRenderRooms);
  const auto path = dir_ / "bad-seg.png";
  seg::RegionGraph graph = two_rooms(rooms);
  graph.width = 5;
  EXPECT_THAT([&] { render_segments(path, rooms, graph); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("region graph is for a 5 x 5 map")));
  graph = two_rooms(rooms);
  graph.labels[rooms.index({1, 1})] = 7;
  EXPECT_THAT([&] { render_segments(path, rooms, graph); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("label 7 at cell (1, 1)")));
  graph = two_rooms(rooms);
  graph.edges[0].target = 3;
  EXPECT_THAT([&] { render_segments(path, rooms, graph); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("edge 0-3")));
  graph = two_rooms(rooms);
  graph.edges[0].weight = 1.5;
  EXPECT_THAT([&] { render_segments(path, rooms, graph); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("expected a value in [0, 1]")));
  graph = two_rooms(rooms);
  graph.nodes[1].centre = {20, 2};
  EXPECT_THAT([&] { render_segments(path, rooms, graph); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("centre (20, 2) is off the map")));
  RenderOptions options;
  options.max_node_ids = -1;
  EXPECT_THAT([&] { render_segments(path, rooms, two_rooms(rooms), options); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("'max_node_ids' = -1")));
}

}  // namespace
}  // namespace magex::viz
