// SPDX-License-Identifier: MIT
#include "magex/seg/evaluation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "magex/core/error.hpp"
#include "magex/map/map_io.hpp"
#include "magex/seg/graph_io.hpp"
#include "magex/seg/segmenter.hpp"
#include "seg_test_util.hpp"
#include "test_support.hpp"

namespace magex::seg {
namespace {

using ::testing::HasSubstr;

// Labels drawn as characters: '.' none, a letter or digit a region.
std::vector<int> parse(const std::string& rows) {
  std::vector<int> out;
  for (char c : rows) {
    if (c == '\n') continue;
    out.push_back(c == '.' ? -1 : static_cast<int>(c));
  }
  return out;
}

TEST(ScoreSegmentation, SelfComparisonScoresOne) {
  const map::GridMap m = testing::floorplan(80, 60, 1);
  const Segmentation s = make_segmenter("art", {})->segment(m);
  const SegmentationScore score = score_segmentation(s.labels, s.labels);
  EXPECT_DOUBLE_EQ(score.precision, 1.0);
  EXPECT_DOUBLE_EQ(score.recall, 1.0);
  EXPECT_EQ(score.num_rooms, s.num_segments());
  EXPECT_DOUBLE_EQ(score.segments_per_room(), 1.0);
}

TEST(ScoreSegmentation, OverSegmentationKeepsPrecisionAndHalvesRecall) {
  const auto rooms = parse("AAAABBBB\nAAAABBBB\n");
  const auto segs = parse("aabbccdd\naabbccdd\n");
  const SegmentationScore s = score_segmentation(segs, rooms);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.segments_per_room(), 2.0);
}

TEST(ScoreSegmentation, UnderSegmentationKeepsRecallAndHalvesPrecision) {
  const auto rooms = parse("AAAABBBB\nAAAABBBB\n");
  const auto segs = parse("aaaaaaaa\naaaaaaaa\n");
  const SegmentationScore s = score_segmentation(segs, rooms);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
}

TEST(ScoreSegmentation, ShiftedBoundaryGivesTheHandComputedShares) {
  // Room A is 4 columns, B 4 columns; segment a takes 5 columns, b 3.
  const auto rooms = parse("AAAABBBB\n");
  const auto segs = parse("aaaaabbb\n");
  const SegmentationScore s = score_segmentation(segs, rooms);
  EXPECT_DOUBLE_EQ(s.recall, (1.0 + 0.75) / 2.0);
  EXPECT_DOUBLE_EQ(s.precision, (0.8 + 1.0) / 2.0);
}

TEST(ScoreSegmentation, CellsUnlabelledInEitherAreIgnored) {
  // Compared cells: 0 (A, a), 1 (A, b), 3 (B, b); cell 2 has no room, cell 4 no segment.
  const auto rooms = parse("AA.BB\n");
  const auto segs = parse("abbb.\n");
  const SegmentationScore s = score_segmentation(segs, rooms);
  EXPECT_EQ(s.num_rooms, 2);
  EXPECT_EQ(s.num_segments, 2);
  EXPECT_DOUBLE_EQ(s.recall, (0.5 + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(s.precision, (1.0 + 0.5) / 2.0);
}

TEST(ScoreSegmentation, LabelImagesWhoseColoursShareAChannelAreDistinctRegions) {
  // Two rooms whose colours share the red channel (ids 0 and 256: (1,0,0) and (1,1,0)), and a
  // segmentation that splits them correctly: a key on the red channel alone would merge the
  // rooms and report precision 1 / recall 0.5 instead of 1 / 1.
  const auto dir = magex::testing::make_temp_dir("colourkey");
  const std::vector<int> rooms{0, 0, 256, 256, -1, 65536};
  const std::vector<int> segs{3, 3, 259, 259, -1, 7};
  write_labels_png(dir / "rooms.png", 3, 2, rooms);
  write_labels_png(dir / "segs.png", 3, 2, segs);
  const LabelImage r = read_labels_png(dir / "rooms.png");
  const LabelImage s = read_labels_png(dir / "segs.png");
  const SegmentationScore score = score_segmentation(s.labels, r.labels);
  EXPECT_EQ(score.num_rooms, 3);
  EXPECT_DOUBLE_EQ(score.recall, 1.0);
  EXPECT_DOUBLE_EQ(score.precision, 1.0);
}

map::GrayImage gray(const std::string& rows) {
  map::GrayImage image;
  for (char c : rows) {
    if (c == '\n') {
      ++image.height;
      continue;
    }
    image.pixels.push_back(c == '.' ? 255 : (c == '-' ? 250 : 0));
  }
  image.width = static_cast<int>(image.pixels.size()) / image.height;
  return image;
}

TEST(GroundTruthRooms, AreEightConnectedComponentsAboveTheThreshold) {
  const map::GrayImage image = gray(
      "...#....\n"
      "...#....\n"
      "####-###\n"
      "#.......\n");
  GroundTruthConfig config;
  config.min_room_pixels = 0;
  const std::vector<int> rooms = ground_truth_rooms(image, config);
  EXPECT_EQ(rooms[0], 0);
  EXPECT_EQ(rooms[4], 1);
  EXPECT_EQ(rooms[3 * 8 + 1], 2);
  EXPECT_EQ(rooms[2 * 8 + 4], -1);  // 250 is not > 250
  config.min_room_pixels = 7;
  const std::vector<int> big = ground_truth_rooms(image, config);
  EXPECT_EQ(big[0], -1);  // 6 pixels: dropped
  EXPECT_EQ(big[4], 0);
  EXPECT_EQ(big[3 * 8 + 1], 1);
}

TEST(GroundTruthOnMap, PoolsByTheMapsFactorTakingTheMostFrequentRoom) {
  const map::GrayImage image = gray(
      "..#...\n"
      "..#...\n"
      "..#...\n"
      "......\n");
  map::GridMap raw = map::threshold_image(image, 250);
  map::MapPrepareConfig prepare;
  prepare.downsample = 2;
  GroundTruthConfig config;
  config.min_room_pixels = 0;
  const std::vector<int> rooms = ground_truth_on_map(image, raw, prepare, config, "gt.png");
  ASSERT_EQ(rooms.size(), 3u * 2u);
  for (int r : rooms) EXPECT_EQ(r, 0);  // one 8-connected room
}

TEST(GroundTruthOnMap, SizeMismatchIsAnInputError) {
  const map::GrayImage image = gray("....\n....\n");
  const map::GridMap raw(5, 2, map::Occupancy::kFree);
  try {
    ground_truth_on_map(image, raw, {}, {}, "maps/x_gt_segmentation.png");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("maps/x_gt_segmentation.png"));
    EXPECT_THAT(e.what(), HasSubstr("ground truth is 4 x 2 px, but the map is 5 x 2 px"));
  }
}

TEST(SegmentVisibility, CountsCellsBehindWallsAndBeyondRangeAsUnseen) {
  const map::GridMap m = map::GridMap::from_ascii(
      "......\n"
      ".####.\n"
      "......\n");
  Segmentation s;
  s.width = 6;
  s.height = 3;
  s.labels.assign(m.size(), -1);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m.is_free(i)) s.labels[i] = 0;
  }
  s.centres = {Cell{0, 0}};
  const SegmentVisibility far = segment_visibility(m, s, 20);
  int visible = 0;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 6; ++x) {
      if (!m.is_free(Cell{x, y})) continue;
      // Reference: every cell of the line free.
      bool clear = true;
      const int dx = std::abs(x), dy = -std::abs(y);
      int err = dx + dy, cx = 0, cy = 0;
      while (true) {
        if (!m.is_free(Cell{cx, cy})) clear = false;
        if (cx == x && cy == y) break;
        const int e2 = 2 * err;
        if (e2 >= dy) { err += dy; cx += 1; }
        if (e2 <= dx) { err += dx; cy += 1; }
      }
      if (clear) ++visible;
    }
  }
  EXPECT_DOUBLE_EQ(far.mean, visible / 14.0);  // 14 free cells
  EXPECT_LT(far.worst, 1.0);
  const SegmentVisibility near = segment_visibility(m, s, 1);
  EXPECT_DOUBLE_EQ(near.mean, 3.0 / 14.0);  // (0,0), (1,0), (0,1)
}

}  // namespace
}  // namespace magex::seg
