// SPDX-License-Identifier: MIT
// Reads the shared IPA room-segmentation dataset (../shared/maps); skipped when it is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "test_support.hpp"

namespace magex::map {
namespace {

namespace fs = std::filesystem;

std::size_t count_at_least(const GrayImage& image, int level) {
  return static_cast<std::size_t>(std::count_if(image.pixels.begin(), image.pixels.end(),
                                                [level](std::uint8_t v) { return v >= level; }));
}

struct Expected {
  int width;
  int height;
  std::size_t free_pixels;  // gray >= 250, from the table in shared/maps/README.md
};

// One file of every encoding in the dataset.
const std::map<std::string, Expected>& expected_files() {
  static const std::map<std::string, Expected> table = {
      {"Freiburg101_scan.png", {1344, 800, 282631}},    // gray8
      {"Freiburg52_scan.png", {643, 354, 142382}},      // gray+alpha8
      {"freiburg_building101.png", {281, 542, 62872}},  // RGB8
      {"office_a.png", {1194, 685, 611807}},            // RGBA8
      {"lab_b.png", {1237, 672, 181158}},               // RGBA16
      {"lab_e.png", {875, 685, 312571}},                // palette8
      {"map.pgm", {544, 768, 123746}},                  // PGM P5
      {"lab_f_scan.png", {940, 759, 389794}},           // gray+alpha8
      {"lab_f_scan_gt_segmentation.png", {940, 759, 385833}},
      {"office_h_furnitures.png", {1030, 1028, 570038}},
  };
  return table;
}

TEST(SharedMaps, EveryMapReadsWithoutError) {
  MAGEX_REQUIRE_SHARED_MAPS(dir);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".png" || ext == ".pgm")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no maps in " << dir;
  std::size_t checked = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    GrayImage image;
    ASSERT_NO_THROW(image = read_gray_image(file));
    EXPECT_GT(image.width, 0);
    EXPECT_GT(image.height, 0);
    EXPECT_EQ(image.pixels.size(), static_cast<std::size_t>(image.width) * image.height);
    const GridMap map = threshold_image(image, 250);
    EXPECT_GT(map.count_free(), 0u);
    const auto it = expected_files().find(file.filename().string());
    if (it != expected_files().end()) {
      EXPECT_EQ(image.width, it->second.width);
      EXPECT_EQ(image.height, it->second.height);
      EXPECT_EQ(count_at_least(image, 250), it->second.free_pixels);
      EXPECT_EQ(map.count_free(), it->second.free_pixels);
      ++checked;
    }
  }
  EXPECT_EQ(checked, expected_files().size()) << "some expected files are missing";
}

TEST(SharedMaps, LabFCroppedAndDownsampledBySixIsThePapersMapA) {
  MAGEX_REQUIRE_SHARED_MAPS(dir);
  const GridMap raw = read_map(dir / "lab_f_scan.png");
  MapPrepareConfig config;
  config.crop = true;
  config.downsample = 6;
  const GridMap map = prepare_map(raw, config, "lab_f_scan.png");
  // The paper's map (a) is 145 x 122 cells; the content box of 862 x 723 px gives about 144 x 121.
  EXPECT_NEAR(map.width(), 144, 2);
  EXPECT_NEAR(map.height(), 120, 2);
  EXPECT_NEAR(map.resolution_m(), 0.3, 1e-9);
  EXPECT_EQ(count_components(map), 1);
  EXPECT_GT(map.count_free(), 5000u);
}

}  // namespace
}  // namespace magex::map
