// SPDX-License-Identifier: MIT
#include "magex/map/map_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/log.hpp"
#include "map_test_util.hpp"
#include "test_support.hpp"

namespace magex::map {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

template <typename Fn>
std::string input_error_message(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

class MapIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = magex::testing::make_temp_dir("map-io");
    previous_level_ = log_level();
    set_log_level(LogLevel::kError);  // the YAML reader warns about unknown cells
  }
  void TearDown() override {
    set_log_level(previous_level_);
    fs::remove_all(dir_);
  }

  /// A 1-row PGM with the given gray values.
  fs::path write_row_pgm(const std::string& name, const std::vector<std::uint8_t>& values) {
    GrayImage image{static_cast<int>(values.size()), 1, values};
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    write_pgm(path, image);
    return path;
  }

  fs::path write_yaml(const std::string& text, const std::string& name = "map.yaml") {
    const fs::path path = dir_ / name;
    test::write_bytes(path, text);
    return path;
  }

  /// '.' free, '#' obstacle for a 1-row map.
  static std::string row(const GridMap& map) {
    std::string out = map.to_ascii();
    out.pop_back();
    return out;
  }

  fs::path dir_;
  LogLevel previous_level_ = LogLevel::kInfo;
};

constexpr const char* kRosKeys =
    "resolution: 0.05\norigin: [-1.5, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

TEST_F(MapIoTest, ThresholdImageUsesGrayAtLeastThreshold) {
  const GrayImage image{4, 1, {249, 250, 255, 0}};
  EXPECT_EQ(row(threshold_image(image, 250)), "#..#");
  EXPECT_EQ(row(threshold_image(image, 1)), "...#");
  EXPECT_EQ(row(threshold_image(image, 255)), "##.#");
}

TEST_F(MapIoTest, ReadMapThresholdsImagesWithTheConfiguredLevel) {
  const fs::path path = write_row_pgm("a.pgm", {0, 205, 249, 250, 254, 255});
  EXPECT_EQ(row(read_map(path)), "###...");
  MapReadConfig config;
  config.free_threshold = 200;
  EXPECT_EQ(row(read_map(path, config)), "#.....");
}

TEST_F(MapIoTest, ReadConfigRejectsThresholdOutOfRange) {
  MapReadConfig config;
  for (const int bad : {0, 256, -4}) {
    config.free_threshold = bad;
    try {
      config.validate();
      FAIL() << "expected a ConfigError for " << bad;
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("free_threshold"));
      EXPECT_THAT(e.what(), HasSubstr(std::to_string(bad)));
      EXPECT_THAT(e.what(), HasSubstr("must be in 1..255"));
    }
  }
  config.free_threshold = 250;
  EXPECT_NO_THROW(config.validate());
}

TEST_F(MapIoTest, YamlTrinaryFollowsMapServer) {
  // p = (255 - v) / 255: 0 -> 1 (occupied), 205 -> 0.196078 (unknown), 254 -> 0.0039 (free),
  // 100 -> 0.61 (unknown), 90 -> 0.647 (unknown), 88 -> 0.655 (occupied).
  write_row_pgm("img/map.pgm", {0, 205, 254, 100, 90, 88, 255});
  const fs::path yaml = write_yaml(std::string("image: img/map.pgm\n") + kRosKeys);
  const GridMap map = read_map(yaml);
  EXPECT_EQ(row(map), "##.###.");
  EXPECT_DOUBLE_EQ(map.resolution_m(), 0.05);
  EXPECT_DOUBLE_EQ(map.origin_x_m(), -1.5);
  EXPECT_DOUBLE_EQ(map.origin_y_m(), 2.0);
}

TEST_F(MapIoTest, YamlNegateSwapsBlackAndWhite) {
  write_row_pgm("map.pgm", {0, 205, 254, 255, 30});
  const fs::path yaml = write_yaml(
      "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n");
  // Negated: v' = 255 - v; 0 -> 255 free, 30 -> 225 p=0.118 free, 254 -> 1 occupied.
  EXPECT_EQ(row(read_map(yaml)), ".###.");
}

TEST_F(MapIoTest, YamlThresholdsAreHonoured) {
  write_row_pgm("map.pgm", {128, 127, 200});
  // p(128) = 0.498, p(127) = 0.502, p(200) = 0.216.
  const fs::path yaml = write_yaml(
      "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.9\n"
      "free_thresh: 0.5\n");
  EXPECT_EQ(row(read_map(yaml)), ".#.");
}

TEST_F(MapIoTest, YamlScaleAndRawModes) {
  write_row_pgm("map.pgm", {0, 1, 150, 254, 255});
  const std::string keys =
      "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  // scale: partly occupied cells (1..99) are not free, like unknown ones.
  EXPECT_EQ(row(read_map(write_yaml(keys + "mode: scale\n", "s.yaml"))), "###..");
  // raw: the value is the occupancy, so only 0 is free.
  EXPECT_EQ(row(read_map(write_yaml(keys + "mode: raw\n", "r.yaml"))), ".####");
  EXPECT_EQ(row(read_map(write_yaml(keys + "mode: trinary\n", "t.yaml"))), "###..");
}

TEST_F(MapIoTest, YamlAveragesColourChannelsLikeMapServer) {
  // (255, 255, 0): mean 170 (p = 0.333) where the luma would be 226 (p = 0.11).
  const RgbImage image{2, 1, {255, 255, 0, 255, 255, 255}};
  write_png_rgb(dir_ / "colour.png", image);
  const fs::path yaml = write_yaml(
      "image: colour.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.2\n");
  EXPECT_EQ(row(read_map(yaml)), "#.");
}

TEST_F(MapIoTest, YamlAcceptsAbsoluteImagePathAndYmlExtension) {
  const fs::path image = write_row_pgm("abs/map.pgm", {254, 0});
  const fs::path yaml = write_yaml("image: " + image.string() + "\n" + kRosKeys, "other.yml");
  EXPECT_EQ(row(read_map(yaml)), ".#");
}

TEST_F(MapIoTest, YamlMissingKeyNamesFileAndKey) {
  write_row_pgm("map.pgm", {254});
  for (const std::string key :
       {"resolution", "origin", "negate", "occupied_thresh", "free_thresh", "image"}) {
    std::string text = std::string("image: map.pgm\n") + kRosKeys;
    const std::size_t at = text.find(key + ":");
    ASSERT_NE(at, std::string::npos);
    text.erase(at, text.find('\n', at) - at + 1);
    const fs::path yaml = write_yaml(text, key + ".yaml");
    const std::string message = input_error_message([&] { read_map(yaml); });
    EXPECT_THAT(message, HasSubstr(yaml.string()));
    EXPECT_THAT(message, HasSubstr("missing key '" + key + "'"));
  }
}

TEST_F(MapIoTest, YamlWrongTypesNameKeyValueAndLine) {
  write_row_pgm("map.pgm", {254});
  struct Case {
    std::string replace;
    std::string with;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"resolution: 0.05",
       "resolution: abc",
       {":2:", "key 'resolution': expected a number, found 'abc'"}},
      {"resolution: 0.05", "resolution: -1", {"key 'resolution': expected a number > 0"}},
      {"origin: [-1.5, 2.0, 0.0]",
       "origin: [1, 2]",
       {":3:", "key 'origin': expected a list [x, y, yaw], found a list of 2 items"}},
      {"origin: [-1.5, 2.0, 0.0]", "origin: [1, x, 0]", {"key 'origin': expected a number"}},
      {"negate: 0", "negate: 2", {"key 'negate': expected 0 or 1, found '2'"}},
      {"occupied_thresh: 0.65",
       "occupied_thresh: 1.5",
       {"key 'occupied_thresh': expected a number in [0, 1], found '1.5'"}},
      {"free_thresh: 0.196", "free_thresh: [1]", {"key 'free_thresh': expected a number"}},
      {"free_thresh: 0.196",
       "free_thresh: 0.196\nmode: fancy",
       {"key 'mode': expected trinary, scale or raw, found 'fancy'"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    std::string text = std::string("image: map.pgm\n") + kRosKeys;
    text.replace(text.find(c.replace), c.replace.size(), c.with);
    const fs::path yaml = write_yaml(text, "case" + std::to_string(n++) + ".yaml");
    const std::string message = input_error_message([&] { read_map(yaml); });
    EXPECT_THAT(message, HasSubstr(yaml.string())) << c.with;
    for (const std::string& part : c.parts)
      EXPECT_THAT(message, HasSubstr(part)) << c.with;
  }
}

TEST_F(MapIoTest, YamlMissingImageNamesYamlAndKey) {
  const fs::path yaml = write_yaml(std::string("image: gone.pgm\n") + kRosKeys);
  const std::string message = input_error_message([&] { read_map(yaml); });
  EXPECT_THAT(message, HasSubstr(yaml.string()));
  EXPECT_THAT(message, HasSubstr("key 'image': file 'gone.pgm' not found"));
}

TEST_F(MapIoTest, YamlWithBadImageNamesTheImage) {
  test::write_bytes(dir_ / "text.pgm", "not an image");
  const fs::path yaml = write_yaml(std::string("image: text.pgm\n") + kRosKeys);
  const std::string message = input_error_message([&] { read_map(yaml); });
  EXPECT_THAT(message, HasSubstr((dir_ / "text.pgm").string()));
  EXPECT_THAT(message, HasSubstr("not a PNG or PGM image"));
}

TEST_F(MapIoTest, BadYamlSyntaxIsAnInputErrorWithLine) {
  const fs::path yaml = write_yaml("image: map.pgm\nresolution: [0.05\n");
  const std::string message = input_error_message([&] { read_map(yaml); });
  EXPECT_THAT(message, HasSubstr(yaml.string() + ":"));
  EXPECT_THAT(message, HasSubstr("invalid yaml"));
  const fs::path list = write_yaml("- 1\n- 2\n", "list.yaml");
  EXPECT_THAT(input_error_message([&] { read_map(list); }), HasSubstr("expected a yaml mapping"));
  const fs::path missing = dir_ / "absent.yaml";
  EXPECT_THAT(input_error_message([&] { read_map(missing); }),
              HasSubstr(missing.string() + ": no such file"));
}

TEST_F(MapIoTest, WriteMapRoundTripsThroughPngAndPgm) {
  const GridMap map = GridMap::from_ascii(R"(
    #######
    #..#..#
    #.....#
    #######
  )");
  for (const std::string name : {"m.png", "m.pgm", "M.PNG"}) {
    const fs::path path = dir_ / name;
    write_map(path, map);
    const GridMap back = read_map(path);
    EXPECT_EQ(back, map) << name << "\n" << back.to_ascii();
  }
  EXPECT_EQ(test::read_bytes(dir_ / "m.pgm").substr(0, 2), "P5");
  const GrayImage gray = to_gray_image(map);
  EXPECT_EQ(gray.width, 7);
  EXPECT_EQ(gray.at(0, 0), 0);
  EXPECT_EQ(gray.at(1, 1), 255);
}

TEST_F(MapIoTest, WriteMapRejectsUnknownExtension) {
  const GridMap map = GridMap::from_ascii("..\n");
  const fs::path path = dir_ / "m.bmp";
  const std::string message = input_error_message([&] { write_map(path, map); });
  EXPECT_THAT(message, HasSubstr(path.string()));
  EXPECT_THAT(message, HasSubstr("unsupported map extension '.bmp', expected .png or .pgm"));
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace magex::map
