// SPDX-License-Identifier: MIT
// Inputs the fuzzers (fuzz/, docs/testing.md) found to crash, hang or allocate without bound,
// kept under tests/data/fuzz_regressions/<target>/: each must now give one InputError.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "map_test_util.hpp"
#include "test_support.hpp"

namespace magex::map {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// The regression inputs of one fuzz target, sorted (none when the folder is absent).
std::vector<fs::path> regressions(const std::string& target) {
  const fs::path dir = fs::path(MAGEX_SOURCE_DIR) / "tests/data/fuzz_regressions" / target;
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file())
        files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Expects `fn` to throw an InputError naming `path`, on one line, without a full stop.
template <typename Fn>
void expect_fuzz_input_error(Fn&& fn, const fs::path& path) {
  try {
    fn();
    ADD_FAILURE() << path << ": expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr(path.string()));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.back(), '.') << message;
  }
}

TEST(FuzzRegression, PngInputsAreInputErrors) {
  const auto files = regressions("png");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    expect_fuzz_input_error([&] { read_png_gray(file); }, file);
    expect_fuzz_input_error([&] { read_png_rgb(file); }, file);
    expect_fuzz_input_error([&] { read_map(file); }, file);
  }
}

TEST(FuzzRegression, PgmInputsAreInputErrors) {
  const auto files = regressions("pgm");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    expect_fuzz_input_error([&] { read_pgm(file); }, file);
    expect_fuzz_input_error([&] { read_map(file); }, file);
  }
}

TEST(FuzzRegression, PngHeaderClaimingMoreDataThanTheFileHoldsIsRefusedBeforeAllocating) {
  const fs::path dir = magex::testing::make_temp_dir("fuzz-regression");
  // A valid 1 x 1 RGBA 16-bit PNG whose IHDR then claims 16000 x 16000 pixels (2 GB decoded).
  test::PngSpec spec;
  spec.width = 1;
  spec.height = 1;
  spec.color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  spec.bit_depth = 16;
  spec.rows.assign(8, 0xFF);
  const fs::path path = dir / "huge.png";
  ASSERT_TRUE(test::write_png_spec(path, spec));
  std::string bytes = test::read_bytes(path);
  for (const std::size_t at : {16u, 20u}) {
    bytes[at] = 0;
    bytes[at + 1] = 0;
    bytes[at + 2] = static_cast<char>(16000 >> 8);
    bytes[at + 3] = static_cast<char>(16000 & 0xFF);
  }
  const auto crc = [&] {  // the CRC of IHDR's type and data, so libpng accepts the header
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 12; i < 12 + 4 + 13; ++i) {
      c ^= static_cast<unsigned char>(bytes[i]);
      for (int k = 0; k < 8; ++k)
        c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
  }();
  for (int k = 0; k < 4; ++k)
    bytes[29 + k] = static_cast<char>((crc >> (24 - 8 * k)) & 0xFF);
  test::write_bytes(path, bytes);
  try {
    read_png_gray(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("truncated png: the header declares 16000 x 16000 pixels, more "
                                    "image data than a file of"));
  }
  fs::remove_all(dir);
}

TEST(FuzzRegression, ImagesAboveThePixelLimitAreRefused) {
  const fs::path dir = magex::testing::make_temp_dir("fuzz-regression");
  const fs::path pgm = dir / "big.pgm";
  test::write_bytes(pgm, "P5 20000 20000 255\n");
  try {
    read_pgm(pgm);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("20000 x 20000 pixels exceeds the limit of 268435456 pixels"));
  }
  fs::remove_all(dir);
}

TEST(FuzzRegression, PgmHeaderClaimingMoreSamplesThanTheFileHoldsIsAnInputError) {
  const fs::path dir = magex::testing::make_temp_dir("fuzz-regression");
  const fs::path pgm = dir / "short.pgm";
  for (const std::string text : {"P5 16000 16000 255\n\x01", "P2 16000 16000 255\n1 2 3\n"}) {
    test::write_bytes(pgm, text);
    try {
      read_pgm(pgm);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("truncated pgm data: found"));
      EXPECT_THAT(e.what(), HasSubstr("of 256000000 samples"));
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace magex::map
