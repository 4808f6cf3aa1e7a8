// SPDX-License-Identifier: MIT
#include "magex/map/map_ops.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "magex/core/error.hpp"

namespace magex::map {
namespace {

using ::testing::HasSubstr;

GridMap ascii(const std::string& text) {
  return GridMap::from_ascii(text);
}

TEST(DownsampleMinPool, KeepsAOnePixelWall) {
  // A 1-px wall at x = 7 inside a free 12 x 6 area; factor 3 puts it in cell column 2.
  std::string text;
  for (int y = 0; y < 6; ++y)
    text += ".......#....\n";
  const GridMap down = downsample_min_pool(ascii(text), 3);
  EXPECT_EQ(down.to_ascii(), "..#.\n..#.\n");
}

TEST(DownsampleMinPool, OneObstaclePixelMakesTheCellAnObstacle) {
  const GridMap map = ascii(R"(
    ......
    ......
    ....#.
    ......
  )");
  EXPECT_EQ(downsample_min_pool(map, 2).to_ascii(), "...\n..#\n");
}

TEST(DownsampleMinPool, PoolsPartialEdgeBlocksOverTheirPixels) {
  // 7 x 5 by 3 gives 3 x 2 cells; the last column and row of blocks are partial.
  GridMap map(7, 5, Occupancy::kFree);
  map.set(Cell{6, 4}, Occupancy::kObstacle);
  map.set_resolution_m(0.05);
  map.set_origin_m(1.0, 2.0);
  const GridMap down = downsample_min_pool(map, 3);
  ASSERT_EQ(down.width(), 3);
  ASSERT_EQ(down.height(), 2);
  EXPECT_EQ(down.to_ascii(), "...\n..#\n");
  EXPECT_DOUBLE_EQ(down.resolution_m(), 0.15);
  // The bottom block row covers 6 pixel rows where the map had 5: the corner moves down 1 px.
  EXPECT_DOUBLE_EQ(down.origin_x_m(), 1.0);
  EXPECT_NEAR(down.origin_y_m(), 1.95, 1e-12);
  EXPECT_EQ(downsample_min_pool(map, 7).to_ascii(), "#\n");
  EXPECT_EQ(downsample_min_pool(map, 50).width(), 1);
}

TEST(DownsampleMinPool, FactorOneIsIdentity) {
  const GridMap map = ascii("#.\n.#\n");
  EXPECT_EQ(downsample_min_pool(map, 1), map);
}

TEST(DownsampleMinPool, FactorBelowOneIsAConfigError) {
  const GridMap map = ascii("..\n");
  for (const int factor : {0, -1, -6}) {
    try {
      downsample_min_pool(map, factor);
      FAIL() << "expected a ConfigError for " << factor;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("'downsample' = " + std::to_string(factor)));
      EXPECT_THAT(e.what(), HasSubstr("must be an integer >= 1"));
    }
  }
}

TEST(ContentBox, BoundsFreeCellsWithAClippedMargin) {
  const GridMap map = ascii(R"(
    ########
    ########
    ###..###
    ####.###
    ########
  )");
  const Box box = content_box(map, 1);
  EXPECT_EQ(box.x0, 2);
  EXPECT_EQ(box.y0, 1);
  EXPECT_EQ(box.width, 4);
  EXPECT_EQ(box.height, 4);
  const Box tight = content_box(map, 0);
  EXPECT_EQ(tight.x0, 3);
  EXPECT_EQ(tight.width, 2);
  EXPECT_EQ(tight.height, 2);
  const Box wide = content_box(map, 10);
  EXPECT_EQ(wide.x0, 0);
  EXPECT_EQ(wide.y0, 0);
  EXPECT_EQ(wide.width, 8);
  EXPECT_EQ(wide.height, 5);
}

TEST(ContentBox, IsEmptyWithoutFreeCells) {
  EXPECT_EQ(content_box(ascii("###\n###\n")).width, 0);
  EXPECT_EQ(content_box(GridMap()).width, 0);
}

TEST(Crop, CutsTheBoxAndMovesTheOrigin) {
  GridMap map = ascii(R"(
    #####
    #..##
    #.#.#
    #####
  )");
  map.set_resolution_m(0.5);
  const GridMap cropped = crop(map, content_box(map, 0));
  EXPECT_EQ(cropped.to_ascii(), "..#\n.#.\n");
  EXPECT_DOUBLE_EQ(cropped.resolution_m(), 0.5);
  EXPECT_DOUBLE_EQ(cropped.origin_x_m(), 0.5);  // one column cut on the left
  EXPECT_DOUBLE_EQ(cropped.origin_y_m(), 0.5);  // one row cut at the bottom
}

TEST(Crop, ClipsBoxesOutsideTheMap) {
  const GridMap map = ascii("..#\n#..\n");
  EXPECT_EQ(crop(map, Box{-2, -2, 4, 3}).to_ascii(), "..\n");
  EXPECT_EQ(crop(map, Box{2, 1, 10, 10}).to_ascii(), ".\n");
  EXPECT_TRUE(crop(map, Box{5, 5, 2, 2}).empty());
}

TEST(Components, DiagonalStepNeedsBothSideCellsFree) {
  const GridMap corner = ascii(R"(
    .#
    #.
  )");
  EXPECT_EQ(count_components(corner), 2);
  const GridMap one_side = ascii(R"(
    .#
    ..
  )");
  EXPECT_EQ(count_components(one_side), 1);
  EXPECT_EQ(count_components(ascii("###\n")), 0);
  EXPECT_EQ(count_components(ascii(".#.#.\n")), 3);
}

TEST(Components, KeepComponentOfTheSeed) {
  const GridMap map = ascii(R"(
    ..#...
    ..#.#.
    ###...
    ...###
  )");
  EXPECT_EQ(count_components(map), 3);
  EXPECT_EQ(keep_component(map, Cell{0, 0}).to_ascii(), "..####\n..####\n######\n######\n");
  EXPECT_EQ(keep_component(map, Cell{5, 2}).to_ascii(), "###...\n###.#.\n###...\n######\n");
}

TEST(Components, KeepLargestComponent) {
  const GridMap map = ascii(R"(
    ..#...
    ..#.#.
    ###...
    ...###
  )");
  EXPECT_EQ(keep_largest_component(map).to_ascii(), "###...\n###.#.\n###...\n######\n");
  // Ties go to the component whose first cell comes first in row-major order.
  const GridMap tie = ascii("..#..\n");
  EXPECT_EQ(keep_largest_component(tie).to_ascii(), "..###\n");
  const GridMap walls = ascii("##\n");
  EXPECT_EQ(keep_largest_component(walls), walls);
}

TEST(PrepareMap, CropsDownsamplesAndKeepsTheLargestComponent) {
  const GridMap raw = ascii(R"(
    ##########
    ##########
    ##....#..#
    ##....#..#
    ##....####
    ##....####
    ##########
  )");
  MapPrepareConfig config;
  config.crop = true;
  config.crop_margin_cells = 0;
  config.downsample = 2;
  // Cropped to x 2..8, y 2..5 (7 x 4), pooled by 2 into 4 x 2, then the pocket is dropped.
  const GridMap map = prepare_map(raw, config, "test");
  EXPECT_EQ(map.to_ascii(), "..##\n..##\n");
  config.crop = false;
  EXPECT_EQ(prepare_map(raw, config, "test").to_ascii(), "#####\n#..##\n#..##\n#####\n");
}

TEST(PrepareMap, NoFreeCellIsAPlanningError) {
  const GridMap walls(6, 4, Occupancy::kObstacle);
  try {
    prepare_map(walls, {}, "maps/walls.png");
    FAIL() << "expected a PlanningError";
  } catch (const PlanningError& e) {
    EXPECT_THAT(e.what(), HasSubstr("maps/walls.png"));
    EXPECT_THAT(e.what(), HasSubstr("6 x 4"));
    EXPECT_THAT(e.what(), HasSubstr("no free cell"));
  }
  // Free pixels that downsampling erases: also a PlanningError.
  const GridMap speck = ascii("#.\n##\n");
  MapPrepareConfig config;
  config.downsample = 2;
  try {
    prepare_map(speck, config, "speck");
    FAIL() << "expected a PlanningError";
  } catch (const PlanningError& e) {
    EXPECT_THAT(e.what(), HasSubstr("speck: no free cell left after downsampling by 2"));
  }
}

TEST(PrepareMap, ValidatesItsConfig) {
  MapPrepareConfig config;
  config.downsample = 0;
  EXPECT_THROW(prepare_map(ascii("..\n"), config, "x"), ConfigError);
  try {
    config.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'downsample' = 0: must be an integer >= 1"));
  }
  config.downsample = 1;
  config.crop_margin_cells = -1;
  try {
    config.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'crop_margin_cells' = -1: must be >= 0"));
  }
}

}  // namespace
}  // namespace magex::map
