// SPDX-License-Identifier: MIT
// `magex segment` and `magex segment-eval` end to end: outputs and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "magex/core/files.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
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
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    expect_one_error_line(
        magex_segment_cli("segment " + c.args + " --out " + testing::make_temp_dir("seg").string()),
        2, c.message);
  }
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
