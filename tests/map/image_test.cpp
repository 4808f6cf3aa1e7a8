// SPDX-License-Identifier: MIT
#include "magex/map/image.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "map_test_util.hpp"
#include "test_support.hpp"

namespace magex::map {
namespace {

using test::PngSpec;
using test::write_png_spec;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

namespace fs = std::filesystem;

class ImageTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = magex::testing::make_temp_dir("map-image"); }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_spec(const PngSpec& spec, const std::string& name = "image.png") {
    const fs::path path = dir_ / name;
    EXPECT_TRUE(write_png_spec(path, spec));
    return path;
  }

  fs::path dir_;
};

/// Expects `fn` to throw InputError whose message contains every part.
template <typename Fn>
void expect_input_error(Fn&& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    for (const std::string& part : parts)
      EXPECT_THAT(e.what(), HasSubstr(part));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    EXPECT_NE(std::string(e.what()).back(), '.');
  }
}

TEST_F(ImageTest, ReadsGray1Bit) {
  PngSpec spec;
  spec.width = 10;
  spec.height = 2;
  spec.bit_depth = 1;
  // Row 0: 1010000011 -> bytes 0b10100000, 0b11000000; row 1: all zero but the first.
  spec.rows = {0xA0, 0xC0, 0x80, 0x00};
  const GrayImage image = read_png_gray(write_spec(spec));
  ASSERT_EQ(image.width, 10);
  ASSERT_EQ(image.height, 2);
  EXPECT_THAT(image.pixels, ElementsAre(255, 0, 255, 0, 0, 0, 0, 0, 255, 255,  //
                                        255, 0, 0, 0, 0, 0, 0, 0, 0, 0));
}

TEST_F(ImageTest, ReadsGray2And4BitScaledTo8) {
  PngSpec spec;
  spec.width = 4;
  spec.height = 1;
  spec.bit_depth = 2;
  spec.rows = {0b00011011};  // 0, 1, 2, 3
  EXPECT_THAT(read_png_gray(write_spec(spec, "g2.png")).pixels, ElementsAre(0, 85, 170, 255));
  spec.bit_depth = 4;
  spec.width = 3;
  spec.rows = {0x0F, 0x80};  // 0, 15, 8
  EXPECT_THAT(read_png_gray(write_spec(spec, "g4.png")).pixels, ElementsAre(0, 255, 136));
}

TEST_F(ImageTest, ReadsGray8Bit) {
  PngSpec spec;
  spec.width = 3;
  spec.height = 2;
  spec.rows = {0, 128, 249, 250, 254, 255};
  const GrayImage image = read_png_gray(write_spec(spec));
  EXPECT_THAT(image.pixels, ElementsAre(0, 128, 249, 250, 254, 255));
  EXPECT_EQ(image.at(0, 1), 250);
}

TEST_F(ImageTest, ReadsGray16BitByHighByte) {
  PngSpec spec;
  spec.width = 3;
  spec.height = 1;
  spec.bit_depth = 16;
  spec.rows = {0x12, 0x34, 0xFF, 0xFF, 0x00, 0xFF};
  EXPECT_THAT(read_png_gray(write_spec(spec)).pixels, ElementsAre(0x12, 0xFF, 0x00));
}

TEST_F(ImageTest, ReadsGrayAlphaDroppingAlpha) {
  PngSpec spec;
  spec.width = 2;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_GRAY_ALPHA;
  spec.rows = {200, 0, 255, 128};
  EXPECT_THAT(read_png_gray(write_spec(spec)).pixels, ElementsAre(200, 255));
  spec.bit_depth = 16;
  spec.rows = {0xAB, 0xCD, 0x00, 0x00, 0x01, 0x02, 0xFF, 0xFF};
  EXPECT_THAT(read_png_gray(write_spec(spec, "ga16.png")).pixels, ElementsAre(0xAB, 0x01));
}

TEST_F(ImageTest, ReadsGrayWithTransparentColourAsGray) {
  PngSpec spec;
  spec.width = 2;
  spec.height = 1;
  spec.rows = {7, 9};
  spec.has_trans_color = true;
  spec.trans_color.gray = 7;
  EXPECT_THAT(read_png_gray(write_spec(spec)).pixels, ElementsAre(7, 9));
}

TEST_F(ImageTest, ReadsRgb8AsRoundedLuma) {
  PngSpec spec;
  spec.width = 5;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_RGB;
  spec.rows = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 200, 30, 255, 255, 255};
  // 76.245, 149.685, 29.07, 123.81, 255.
  EXPECT_THAT(read_png_gray(write_spec(spec)).pixels, ElementsAre(76, 150, 29, 124, 255));
}

TEST_F(ImageTest, ReadsRgb16ByHighByteThenLuma) {
  PngSpec spec;
  spec.width = 2;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_RGB;
  spec.bit_depth = 16;
  // (0xFFxx, 0, 0) -> 76; (10, 200, 30) in high bytes with junk low bytes -> 124.
  spec.rows = {0xFF, 0x80, 0, 0xFF, 0, 0x10, 10, 0xFF, 200, 0xFF, 30, 0xFF};
  EXPECT_THAT(read_png_gray(write_spec(spec)).pixels, ElementsAre(76, 124));
}

TEST_F(ImageTest, ReadsRgba8And16DroppingAlpha) {
  PngSpec spec;
  spec.width = 2;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  spec.rows = {255, 0, 0, 0, 250, 250, 250, 255};
  EXPECT_THAT(read_png_gray(write_spec(spec, "rgba8.png")).pixels, ElementsAre(76, 250));
  spec.bit_depth = 16;
  spec.rows = {0xFF, 0xFF, 0, 0, 0, 0, 0, 0, 0xFA, 0x00, 0xFA, 0x11, 0xFA, 0x22, 0, 0};
  EXPECT_THAT(read_png_gray(write_spec(spec, "rgba16.png")).pixels, ElementsAre(76, 250));
}

TEST_F(ImageTest, ReadsPaletteWithTransparency) {
  PngSpec spec;
  spec.width = 4;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_PALETTE;
  spec.palette = {{0, 0, 0}, {255, 255, 255}, {255, 0, 0}, {10, 200, 30}};
  spec.trans_alpha = {0, 128};  // entries 0 and 1 partly transparent: alpha is dropped
  spec.rows = {3, 2, 1, 0};
  EXPECT_THAT(read_png_gray(write_spec(spec, "p8.png")).pixels, ElementsAre(124, 76, 255, 0));
  spec.bit_depth = 2;
  spec.rows = {0b11100100};
  EXPECT_THAT(read_png_gray(write_spec(spec, "p2.png")).pixels, ElementsAre(124, 76, 255, 0));
}

TEST_F(ImageTest, ReadsInterlacedImage) {
  PngSpec spec;
  spec.width = 9;
  spec.height = 7;
  spec.interlaced = true;
  for (int i = 0; i < 63; ++i)
    spec.rows.push_back(static_cast<std::uint8_t>(i * 4));
  const GrayImage image = read_png_gray(write_spec(spec));
  ASSERT_EQ(image.pixels.size(), 63u);
  EXPECT_THAT(image.pixels, ElementsAreArray(spec.rows));
}

TEST_F(ImageTest, ReadsPngAsRgb) {
  PngSpec spec;
  spec.width = 2;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_GRAY_ALPHA;
  spec.rows = {17, 0, 200, 255};
  const RgbImage gray = read_png_rgb(write_spec(spec, "ga.png"));
  EXPECT_THAT(gray.pixels, ElementsAre(17, 17, 17, 200, 200, 200));
  spec.color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  spec.rows = {1, 2, 3, 4, 5, 6, 7, 8};
  const RgbImage rgb = read_png_rgb(write_spec(spec, "rgba.png"));
  EXPECT_EQ(rgb.width, 2);
  EXPECT_THAT(rgb.pixels, ElementsAre(1, 2, 3, 5, 6, 7));
}

TEST_F(ImageTest, PngGrayRoundTrip) {
  GrayImage image{4, 3, {}};
  for (int i = 0; i < 12; ++i)
    image.pixels.push_back(static_cast<std::uint8_t>(i * 21));
  const fs::path path = dir_ / "out.png";
  write_png_gray(path, image);
  const GrayImage back = read_png_gray(path);
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.pixels, image.pixels);
  // Written atomically: nothing else is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(ImageTest, PngRgbRoundTrip) {
  RgbImage image{2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 1, 2, 3}};
  const fs::path path = dir_ / "rgb.png";
  write_png_rgb(path, image);
  const RgbImage back = read_png_rgb(path);
  EXPECT_EQ(back.width, 2);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, image.pixels);
  EXPECT_THAT(read_png_gray(path).pixels, ElementsAre(76, 150, 29, 2));
}

TEST_F(ImageTest, PgmRoundTripAndDispatchByContent) {
  GrayImage image{3, 2, {0, 1, 2, 253, 254, 255}};
  const fs::path path = dir_ / "map.png";  // a PGM despite its name
  write_pgm(path, image);
  EXPECT_EQ(test::read_bytes(path).substr(0, 2), "P5");
  EXPECT_EQ(read_pgm(path).pixels, image.pixels);
  EXPECT_EQ(read_gray_image(path).pixels, image.pixels);
  const fs::path png = dir_ / "map.pgm";  // a PNG despite its name
  write_png_gray(png, image);
  EXPECT_EQ(read_gray_image(png).pixels, image.pixels);
}

TEST_F(ImageTest, ReadsPgmP5EightBit) {
  const fs::path path = dir_ / "a.pgm";
  test::write_bytes(
      path, std::string("P5\n# comment\n3 1\n# another\n255\n") + std::string("\x00\x80\xff", 3));
  const GrayImage image = read_pgm(path);
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 1);
  EXPECT_THAT(image.pixels, ElementsAre(0, 128, 255));
}

TEST_F(ImageTest, ReadsPgmP5SixteenBitScaled) {
  const fs::path path = dir_ / "a.pgm";
  test::write_bytes(
      path, std::string("P5 2 2 65535\n") + std::string("\x00\x00\xff\xff\x80\x00\x01\x00", 8));
  // 0, 65535, 32768 -> 128 (127.5 rounded up), 256 -> 1.
  EXPECT_THAT(read_pgm(path).pixels, ElementsAre(0, 255, 128, 1));
  test::write_bytes(path, std::string("P5 2 1 1000\n") + std::string("\x03\xe8\x01\xf4", 4));
  EXPECT_THAT(read_pgm(path).pixels, ElementsAre(255, 128));  // 1000, 500
}

TEST_F(ImageTest, ReadsPgmP2WithCommentsAndSmallMaxval) {
  const fs::path path = dir_ / "a.pgm";
  test::write_bytes(path, "P2\n# made by hand\n4 2\n15\n0 7 15 1\n# mid-data comment\n2 3\n4 5\n");
  EXPECT_THAT(read_pgm(path).pixels, ElementsAre(0, 119, 255, 17, 34, 51, 68, 85));
  test::write_bytes(path, "P2 2 1 65535 65535 256");
  EXPECT_THAT(read_pgm(path).pixels, ElementsAre(255, 1));
}

TEST_F(ImageTest, MissingFileIsAnInputError) {
  const fs::path path = dir_ / "nope.png";
  expect_input_error([&] { read_gray_image(path); }, {path.string(), "no such file"});
  expect_input_error([&] { read_png_gray(path); }, {path.string(), "no such file"});
  expect_input_error([&] { read_pgm(path); }, {path.string(), "no such file"});
}

TEST_F(ImageTest, FileThatIsNotAnImageIsAnInputError) {
  const fs::path path = dir_ / "notes.png";
  test::write_bytes(path, "hello, this is text\n");
  expect_input_error([&] { read_gray_image(path); }, {path.string(), "not a PNG or PGM image"});
  expect_input_error([&] { read_png_gray(path); }, {path.string(), "not a PNG image"});
  expect_input_error([&] { read_pgm(path); }, {path.string(), "not a PGM image"});
  test::write_bytes(path, "");
  expect_input_error([&] { read_gray_image(path); }, {path.string(), "empty file"});
}

TEST_F(ImageTest, TruncatedPngIsAnInputError) {
  PngSpec spec;
  spec.width = 64;
  spec.height = 64;
  spec.color_type = PNG_COLOR_TYPE_RGB;
  for (int i = 0; i < 64 * 64 * 3; ++i)
    spec.rows.push_back(static_cast<std::uint8_t>(i * 7919));
  const fs::path path = write_spec(spec);
  const std::string bytes = test::read_bytes(path);
  for (const std::size_t keep : {bytes.size() / 2, bytes.size() - 13, std::size_t{20}}) {
    test::write_bytes(path, bytes.substr(0, keep));
    expect_input_error([&] { read_gray_image(path); }, {path.string(), "truncated png"});
  }
}

TEST_F(ImageTest, CorruptPngIsAnInputError) {
  PngSpec spec;
  spec.width = 16;
  spec.height = 16;
  spec.rows.assign(256, 100);
  const fs::path path = write_spec(spec);
  std::string bytes = test::read_bytes(path);
  const std::size_t idat = bytes.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  bytes[idat + 6] = static_cast<char>(bytes[idat + 6] ^ 0x5A);  // breaks the CRC
  test::write_bytes(path, bytes);
  expect_input_error([&] { read_gray_image(path); }, {path.string(), "corrupt png"});
}

/// A PNG signature and IHDR chunk claiming the given size (CRC not checked by the pre-check).
std::string png_header(std::uint32_t width, std::uint32_t height) {
  std::string out = "\x89PNG\r\n\x1a\n";
  out += std::string("\x00\x00\x00\x0dIHDR", 8);
  for (const std::uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8)
      out.push_back(static_cast<char>((v >> shift) & 0xFF));
  }
  out += std::string("\x08\x00\x00\x00\x00", 5);
  out += std::string("\x00\x00\x00\x00", 4);
  return out;
}

TEST_F(ImageTest, ZeroSizedImageIsAnInputError) {
  const fs::path png = dir_ / "zero.png";
  test::write_bytes(png, png_header(0, 5));
  expect_input_error([&] { read_gray_image(png); },
                     {png.string(), "zero-sized image (0 x 5 pixels)", "expected at least 1 x 1"});
  const fs::path pgm = dir_ / "zero.pgm";
  test::write_bytes(pgm, "P5\n4 0\n255\n");
  expect_input_error([&] { read_gray_image(pgm); }, {pgm.string(), "zero-sized image (4 x 0"});
}

TEST_F(ImageTest, OversizedImageIsAnInputError) {
  const fs::path png = dir_ / "huge.png";
  test::write_bytes(png, png_header(40000, 2));
  expect_input_error([&] { read_gray_image(png); },
                     {png.string(), "40000 x 2 pixels", "limit of 32768 pixels a side"});
  const fs::path pgm = dir_ / "huge.pgm";
  test::write_bytes(pgm, "P5 100000 100000 255\n");
  expect_input_error([&] { read_gray_image(pgm); }, {pgm.string(), "limit of 32768"});
}

TEST_F(ImageTest, BadPgmHeaderIsAnInputErrorWithLine) {
  const fs::path path = dir_ / "bad.pgm";
  test::write_bytes(path, "P5\n# c\nabc 3\n255\n");
  expect_input_error([&] { read_pgm(path); },
                     {path.string() + ":3: ", "expected the width (a decimal number), found 'a'"});
  test::write_bytes(path, "P5\n2 2\n70000\n");
  expect_input_error([&] { read_pgm(path); },
                     {path.string() + ":3: ", "expected max gray value 1..65535, found 70000"});
  test::write_bytes(path, "P5\n2 2\n0\n");
  expect_input_error([&] { read_pgm(path); }, {"expected max gray value 1..65535, found 0"});
  test::write_bytes(path, "P5\n2 2\n");
  expect_input_error([&] { read_pgm(path); },
                     {"truncated pgm header: expected the max gray value"});
  test::write_bytes(path, "P5x 2 2 255\n");
  expect_input_error([&] { read_pgm(path); }, {"expected white space after the magic number"});
}

TEST_F(ImageTest, TruncatedOrOutOfRangePgmDataIsAnInputError) {
  const fs::path path = dir_ / "short.pgm";
  test::write_bytes(path, "P5 3 2 255\nabcd");
  expect_input_error([&] { read_pgm(path); }, {path.string(), "truncated pgm data: found 4 of 6"});
  test::write_bytes(path, "P5 2 1 65535\nabc");
  expect_input_error([&] { read_pgm(path); }, {"truncated pgm data: found 1 of 2"});
  test::write_bytes(path, "P2 3 1 255\n1 2");
  expect_input_error([&] { read_pgm(path); }, {"truncated pgm data: found 2 of 3"});
  test::write_bytes(path, "P2 2 1 10\n5\n11");
  expect_input_error([&] { read_pgm(path); },
                     {path.string() + ":3: ", "sample 11 exceeds the max gray value 10"});
  test::write_bytes(path, "P5 2 1 100\n\x10\x70");
  expect_input_error([&] { read_pgm(path); },
                     {"sample 1 is 112, larger than the max gray value 100"});
  test::write_bytes(path, "P2 2 1 10\n5 x");
  expect_input_error([&] { read_pgm(path); },
                     {"expected the sample (a decimal number), found 'x'"});
}

}  // namespace
}  // namespace magex::map
