// SPDX-License-Identifier: MIT
// `magex map-realism` end to end: outputs, the dataset's rows and bad options.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(MapRealismCommand, MeasuresGeneratedPairsAndWritesTheTable) {
  const auto dir = testing::make_temp_dir("realism") / "out";
  const auto o = testing::run_cli(
      "map-realism --no-dataset --generated 2 --seed 5 --min-side 60 "
      "--max-side 100 --write-maps --out " +
      dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string csv = read_file(dir / "realism.csv");
  EXPECT_THAT(csv, StartsWith("source,name,variant,style,width,height,free_cells,free_share,"));
  EXPECT_EQ(lines(csv), 1u + 4u) << csv;
  EXPECT_THAT(csv, HasSubstr("generated,generated-5,empty,"));
  EXPECT_THAT(csv, HasSubstr("generated,generated-6,furnished,"));
  EXPECT_THAT(read_file(dir / "realism.md"), HasSubstr("| generated, furnished | 2 |"));
  EXPECT_THAT(o.output, HasSubstr("| generated, empty | 2 |"));
  EXPECT_TRUE(std::filesystem::exists(dir / "maps" / "generated-5.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "manifest.json"));
}

TEST(MapRealismCommand, MeasuresEveryEmptyAndFurnishedSharedMap) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  const auto dir = testing::make_temp_dir("realism") / "out";
  const auto o = testing::run_cli("-q map-realism --generated 0 --maps-dir " + maps.string() +
                                  " --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string csv = read_file(dir / "realism.csv");
  EXPECT_THAT(csv, HasSubstr("dataset,lab_f_scan,empty,"));
  EXPECT_THAT(csv, HasSubstr("dataset,lab_f_scan,furnished,"));
  EXPECT_THAT(csv, HasSubstr("dataset,map,empty,"));
  EXPECT_THAT(csv, Not(HasSubstr("_gt_segmentation")));
  EXPECT_THAT(csv, Not(HasSubstr("trashbins")));
  // 26 maps without furniture, 16 of them with a furnished twin.
  EXPECT_EQ(lines(csv), 1u + 26u + 16u) << csv;
}

TEST(MapRealismCommand, BadOptionsGetOneErrorLine) {
  const struct {
    std::string args;
    int code;
    std::string message;
  } cases[] = {
      {"--no-dataset --generated -1", 2, "option '--generated' = -1: must be >= 0"},
      {"--no-dataset --min-side 30", 2, "option '--min-side' = 30: must be in 40..400 cells"},
      {"--no-dataset --min-side 200 --max-side 100", 2,
       "option '--min-side' = 200: must be <= max_side (100)"},
      {"--no-dataset --sensor-range 0", 2, "option '--sensor-range' = 0: must be >= 1"},
      {"--downsample 0 --no-dataset", 2, "option '--downsample' = 0: must be an integer >= 1"},
      {"--maps-dir /nonexistent/maps", 3, "/nonexistent/maps: not a folder"},
  };
  for (const auto& c : cases) {
    const auto dir = testing::make_temp_dir("realism") / "out";
    const auto o = testing::run_cli("map-realism " + c.args + " --out " + dir.string());
    EXPECT_EQ(o.code, c.code) << c.args << "\n" << o.output;
    EXPECT_THAT(o.output, StartsWith("error: ")) << c.args;
    EXPECT_EQ(lines(o.output), 1u) << o.output;
    EXPECT_THAT(o.output, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(std::filesystem::exists(dir)) << "nothing written for " << c.args;
  }
}

}  // namespace
}  // namespace magex
