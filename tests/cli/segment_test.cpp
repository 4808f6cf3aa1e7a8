// SPDX-License-Identifier: MIT
// `magex segment` and `magex segment-eval` end to end: outputs and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "magex/core/files.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using Outcome = testing::CliOutcome;

Outcome magex_segment_cli(const std::string& args) {
  return testing::run_cli(args);
}

void expect_one_error_line(const Outcome& o, int code, const std::string& message) {
  EXPECT_EQ(o.code, code) << o.output;
  EXPECT_THAT(o.output, StartsWith("error: "));
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  EXPECT_THAT(o.output, HasSubstr(message));
}

TEST(Segment, WritesLabelsGraphAndPictureOnTheEmbeddedDefault) {
  const auto dir = testing::make_temp_dir("seg") / "out";
  const auto o = magex_segment_cli("segment --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  for (const char* f : {"labels.png", "graph.json", "map.pgm", "segments.png", "manifest.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  // Every free cell of the written map carries a label (id + 1 = R + 256 G + 65536 B), every
  // obstacle none.
  const map::GridMap m = map::read_map(dir / "map.pgm");
  const map::RgbImage labels = map::read_png_rgb(dir / "labels.png");
  ASSERT_EQ(labels.width, m.width());
  ASSERT_EQ(labels.height, m.height());
  for (std::size_t i = 0; i < m.size(); ++i) {
    const int key = labels.pixels[3 * i] + 256 * labels.pixels[3 * i + 1] +
                    65536 * labels.pixels[3 * i + 2];
    EXPECT_EQ(key > 0, m.is_free(i)) << "cell " << i;
  }
  EXPECT_THAT(read_file(dir / "graph.json"), HasSubstr("\"edges\""));
}

TEST(Segment, ParametersOutOfRangeAreRefused) {
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"--seg-upper-vigilance 0", "'--seg-upper-vigilance' = 0: must be in (0, 1)"},
      {"--seg-lower-vigilance -1", "'--seg-lower-vigilance' = -1: must be in (0, 1)"},
      {"--seg-density 0", "'--seg-density' = 0: must be in (0, 1]"},
      {"--seg-density 1.5", "'--seg-density' = 1.5: must be in (0, 1]"},
      {"--graph-threshold -0.1", "'--graph-threshold' = -0.1: must be finite and >= 0"},
      {"--segmenter nope", "unknown segmenter 'nope'; known: art, distance"},
      {"--seg-door-max-width 0", "'--seg-door-max-width' = 0: must be >= 1"},
      {"--seg-door-min-widening 0", "'--seg-door-min-widening' = 0: must be finite and > 0"},
      {"--seg-room-min-area 0", "'--seg-room-min-area' = 0: must be >= 1"},
      {"--seg-sensor-range x", "'--seg-sensor-range' = x: expected an integer >= 1"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    expect_one_error_line(
        magex_segment_cli("segment " + c.args + " --out " + testing::make_temp_dir("seg").string()),
        2, c.message);
  }
}

// The tuning and door options come from the segmentation table: `segment` records every one of
// them (the doors at their default too), and `eval` takes them as well and records a door
// setting only when it is not the default.
TEST(Segment, TheManifestRecordsTheTuningAndDoorSettings) {
  const auto dir = testing::make_temp_dir("seg");
  const auto plain = magex_segment_cli("segment --out " + (dir / "a").string());
  ASSERT_EQ(plain.code, 0) << plain.output;
  const auto a = nlohmann::json::parse(read_file(dir / "a" / "manifest.json")).at("config");
  EXPECT_EQ(a.at("door_enabled"), true);
  EXPECT_EQ(a.at("door_max_width_cells"), 4);
  EXPECT_EQ(a.at("door_min_site_angle_deg"), 120.0);
  EXPECT_EQ(a.at("lower_needs_line_of_sight"), true);
  const auto tuned = magex_segment_cli(
      "segment --seg-no-doors --seg-door-max-width 6 --seg-lower-euclidean-only "
      "--seg-centre-at-mean --out " +
      (dir / "b").string());
  ASSERT_EQ(tuned.code, 0) << tuned.output;
  const auto b = nlohmann::json::parse(read_file(dir / "b" / "manifest.json")).at("config");
  EXPECT_EQ(b.at("door_enabled"), false);
  EXPECT_EQ(b.at("door_max_width_cells"), 6);
  EXPECT_EQ(b.at("lower_needs_line_of_sight"), false);
  EXPECT_EQ(b.at("centre_at_segment_mean"), true);
  const auto eval = testing::run_cli(
      "eval --map-size 40x40 --agents 1 --trials 1 --planners graph-frontier --seg-no-doors -q "
      "--out " +
      (dir / "e").string());
  ASSERT_EQ(eval.code, 0) << eval.output;
  const auto e = nlohmann::json::parse(read_file(dir / "e" / "eval_config.json"));
  const std::string text = e.dump();
  EXPECT_THAT(text, HasSubstr("\"door_enabled\":false"));
  EXPECT_THAT(text, Not(HasSubstr("door_max_width_cells")));
}

TEST(Segment, MapTooSmallToHoldASegmentIsRefused) {
  // A segment needs at least one free cell; a single free cell is a valid one-cell segment.
  const auto dir = testing::make_temp_dir("seg");
  map::write_map(dir / "walls.pgm", map::GridMap::from_ascii("###\n###\n"));
  expect_one_error_line(magex_segment_cli("segment --map " + (dir / "walls.pgm").string() +
                                          " --out " + (dir / "out").string()),
                        3, "free");
}

TEST(SegmentEval, GroundTruthOfAnotherSizeIsRefused) {
  const auto dir = testing::make_temp_dir("seg");
  map::GrayImage room{60, 40, std::vector<std::uint8_t>(60 * 40, 255)};
  map::GrayImage gt{50, 40, std::vector<std::uint8_t>(50 * 40, 255)};
  map::write_png_gray(dir / "room.png", room);
  map::write_png_gray(dir / "room_gt_segmentation.png", gt);
  expect_one_error_line(magex_segment_cli("segment-eval --maps-dir " + dir.string() + " --out " +
                                          (dir / "out").string()),
                        3, "ground truth is 50 x 40 px, but the map is 60 x 40 px");
}

}  // namespace
}  // namespace magex
