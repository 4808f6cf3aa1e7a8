// SPDX-License-Identifier: MIT
#include "magex/seg/segmenter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "magex/core/error.hpp"
#include "magex/seg/art_segmenter.hpp"
#include "magex/seg/evaluation.hpp"
#include "seg_test_util.hpp"

namespace magex::seg {
namespace {

using ::testing::HasSubstr;

TEST(Segmenter, EveryFreeCellIsInExactlyOneSegmentOnGeneratedMaps) {
  for (const std::string& name : segmenter_names()) {
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      const map::GridMap m = testing::floorplan(60 + 10 * static_cast<int>(seed), 50, seed);
      SegmenterConfig config;
      config.seed = seed;
      const Segmentation s = make_segmenter(name, config)->segment(m);
      testing::expect_valid_segmentation(m, s, name + " seed " + std::to_string(seed));
      EXPECT_GT(s.num_segments(), 1) << name << " seed " << seed;
    }
  }
}

TEST(Segmenter, CoversClutteredDisconnectedAndTinyMaps) {
  const std::vector<std::string> maps = {
      ".",
      "..#..\n..#..\n..#..\n",
      ".#.#.\n#.#.#\n.#.#.\n",
      "........\n.##..##.\n.#....#.\n........\n",
  };
  for (const std::string& name : segmenter_names()) {
    for (const std::string& ascii : maps) {
      const map::GridMap m = map::GridMap::from_ascii(ascii);
      const Segmentation s = make_segmenter(name, {})->segment(m);
      testing::expect_valid_segmentation(m, s, name + "\n" + ascii);
    }
  }
}

TEST(Segmenter, SegmentsDoNotLeakThroughWalls) {
  // Two rooms side by side, joined only far away at the bottom: a cell on one side of the wall
  // never shares a segment with the cell just across it when their path distance is long.
  const map::GridMap m = map::GridMap::from_ascii(
      "#########################\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#...........#...........#\n"
      "#.......................#\n"
      "#########################\n");
  for (const std::string& name : segmenter_names()) {
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      SegmenterConfig config;
      config.seed = seed;
      const Segmentation s = make_segmenter(name, config)->segment(m);
      EXPECT_NE(s.label(Cell{11, 2}), s.label(Cell{13, 2})) << name << " seed " << seed;
    }
  }
}

TEST(ArtSegmenter, SameSeedGivesTheSameSegmentation) {
  const map::GridMap m = testing::floorplan(90, 70, 4);
  SegmenterConfig config;
  config.seed = 17;
  const Segmentation a = ArtSegmenter(config).segment(m);
  const Segmentation b = ArtSegmenter(config).segment(m);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.centres, b.centres);
  config.seed = 18;
  const Segmentation c = ArtSegmenter(config).segment(m);
  EXPECT_NE(a.labels, c.labels);
}

TEST(ArtSegmenter, LayersFollowTheVigilanceRadii) {
  const map::GridMap m(40, 30, map::Occupancy::kFree);
  SegmenterConfig config;
  config.seed = 2;
  const ArtLayers layers = ArtSegmenter(config).cluster(m);
  EXPECT_EQ(layers.dots.size(), static_cast<std::size_t>(std::lround(0.05 * 40 * 30)));
  ASSERT_EQ(layers.lower_to_upper.size(), layers.lower_centroids.size());
  // Upper centroids are the running mean of their lower centroids, each founded within 8.5.
  std::vector<double> sx(layers.upper_centroids.size(), 0.0);
  std::vector<double> sy(layers.upper_centroids.size(), 0.0);
  std::vector<int> n(layers.upper_centroids.size(), 0);
  for (std::size_t l = 0; l < layers.lower_centroids.size(); ++l) {
    const auto u = static_cast<std::size_t>(layers.lower_to_upper[l]);
    sx[u] += layers.lower_centroids[l].x;
    sy[u] += layers.lower_centroids[l].y;
    ++n[u];
  }
  for (std::size_t u = 0; u < n.size(); ++u) {
    ASSERT_GT(n[u], 0);
    EXPECT_NEAR(layers.upper_centroids[u].x, sx[u] / n[u], 1e-9);
    EXPECT_NEAR(layers.upper_centroids[u].y, sy[u] / n[u], 1e-9);
  }
  // Distinct upper centroids of an open room are farther apart than nothing: more than one
  // cluster is needed for a 40x30 room at radius 8.5, and fewer than one per lower cluster.
  EXPECT_GT(layers.upper_centroids.size(), 1u);
  EXPECT_LT(layers.upper_centroids.size(), layers.lower_centroids.size());
}

TEST(ArtSegmenter, UpperClustersDoNotJoinAcrossADoor) {
  const map::GridMap m = map::GridMap::from_ascii(
      "#####################\n"
      "#.........#.........#\n"
      "#.........#.........#\n"
      "#.........#.........#\n"
      "#...................#\n"
      "#...................#\n"
      "#...................#\n"
      "#.........#.........#\n"
      "#.........#.........#\n"
      "#.........#.........#\n"
      "#####################\n");
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    SegmenterConfig config;
    config.seed = seed;
    config.sampling_density = 0.3;
    const Segmentation s = ArtSegmenter(config).segment(m);
    EXPECT_NE(s.label(Cell{5, 5}), s.label(Cell{15, 5})) << "seed " << seed;
  }
}

TEST(ArtSegmenter, ResplittingMakesEverySegmentVisibleFromItsCentre) {
  const map::GridMap m = testing::floorplan(100, 80, 9);
  SegmenterConfig config;
  config.resplit_min_visible_fraction = 0.95;
  const Segmentation s = ArtSegmenter(config).segment(m);
  testing::expect_valid_segmentation(m, s, "resplit");
  const SegmentVisibility v = segment_visibility(m, s, config.sensor_range_cells);
  EXPECT_GE(v.worst, 0.95);
}

TEST(Segmenter, MapWithoutFreeCellIsAPlanningError) {
  const map::GridMap m(6, 4, map::Occupancy::kObstacle);
  for (const std::string& name : segmenter_names()) {
    try {
      make_segmenter(name, {})->segment(m);
      FAIL() << "expected PlanningError from " << name;
    } catch (const PlanningError& e) {
      EXPECT_THAT(e.what(), HasSubstr("segmenter '" + name + "'"));
      EXPECT_THAT(e.what(), HasSubstr("no free cell"));
    }
  }
}

TEST(Segmenter, UnknownNameListsTheKnownOnes) {
  try {
    make_segmenter("artt", {});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "unknown segmenter 'artt'; known: art, distance");
  }
}

struct BadConfig {
  const char* key;
  void (*edit)(SegmenterConfig&);
  const char* expectation;
};

TEST(SegmenterConfig, RejectsOutOfRangeParameters) {
  const BadConfig cases[] = {
      {"lower_vigilance", [](SegmenterConfig& c) { c.lower_vigilance = 0.0; }, "must be in (0, 1)"},
      {"lower_vigilance", [](SegmenterConfig& c) { c.lower_vigilance = -0.2; }, "must be in (0, 1)"},
      {"upper_vigilance", [](SegmenterConfig& c) { c.upper_vigilance = 0.0; }, "must be in (0, 1)"},
      {"sampling_density", [](SegmenterConfig& c) { c.sampling_density = 0.0; }, "must be in (0, 1]"},
      {"sampling_density", [](SegmenterConfig& c) { c.sampling_density = 1.5; }, "must be in (0, 1]"},
      {"vigilance_scale_cells", [](SegmenterConfig& c) { c.vigilance_scale_cells = 0.0; },
       "must be > 0"},
      {"resplit_min_visible_fraction",
       [](SegmenterConfig& c) { c.resplit_min_visible_fraction = 1.1; }, "must be in [0, 1]"},
      {"room_max_area_cells", [](SegmenterConfig& c) { c.room_max_area_cells = 2; },
       "must be >= room_min_area_cells"},
  };
  for (const BadConfig& bad : cases) {
    SegmenterConfig c;
    bad.edit(c);
    try {
      c.validate();
      FAIL() << "expected ConfigError for " << bad.key;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("'") + bad.key + "'"));
      EXPECT_THAT(e.what(), HasSubstr(bad.expectation));
    }
    for (const std::string& name : segmenter_names()) {
      EXPECT_THROW(make_segmenter(name, c), ConfigError) << bad.key;
    }
  }
}

}  // namespace
}  // namespace magex::seg
