// SPDX-License-Identifier: MIT
// Model files the fuzzer (fuzz/fuzz_model.cpp, docs/testing.md) found to crash or to reach
// undefined behaviour, kept under tests/data/fuzz_regressions/model/: each must now give one
// InputError.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/learn/model_file.hpp"
#include "test_support.hpp"

namespace magex::learn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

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

std::string fuzz_load_error(const fs::path& path) {
  try {
    load_model(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(FuzzRegression, ModelInputsAreInputErrors) {
  const auto files = regressions("model");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string message = fuzz_load_error(file);
    EXPECT_THAT(message, HasSubstr(file.string()));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.back(), '.') << message;
  }
}

TEST(FuzzRegression, ModelNumberTooLargeForADoubleIsMalformed) {
  const auto dir = magex::testing::make_temp_dir("learn-fuzz");
  const fs::path path = dir / "model.json";
  std::ofstream(path) << R"({"format": "magex-chebgcn", "format_version": 1e999})";
  EXPECT_THAT(fuzz_load_error(path), HasSubstr("truncated or malformed model file"));
  fs::remove_all(dir);
}

TEST(FuzzRegression, ModelIntegerFieldsRefuseFloatsAndOutOfRangeValues) {
  const auto dir = magex::testing::make_temp_dir("learn-fuzz");
  const fs::path path = dir / "model.json";
  const std::string head = R"({"format": "magex-chebgcn", "format_version": 1, )";
  std::ofstream(path) << R"({"format": "magex-chebgcn", "format_version": 1e30})";
  EXPECT_THAT(fuzz_load_error(path),
              HasSubstr("field 'format_version' has the wrong type: 1e+30, expected an integer"));
  std::ofstream(path) << head << R"("feature_set": "custom", "input_features": 4294967297,
                            "chebyshev_order": 1, "layer_widths": [1]})";
  EXPECT_THAT(fuzz_load_error(path), HasSubstr("field 'input_features' is 4294967297, expected an "
                                               "integer in -2147483648..2147483647"));
  std::ofstream(path) << head
                      << R"("feature_set": "paper", "input_features": 4, "chebyshev_order": 2,
                            "layer_widths": [2, 2.5e10]})";
  EXPECT_THAT(fuzz_load_error(path),
              HasSubstr("field 'layer_widths[1]' has the wrong type: 25000000000.0, expected an "
                        "integer"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace magex::learn
