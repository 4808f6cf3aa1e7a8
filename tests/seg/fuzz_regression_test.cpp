// SPDX-License-Identifier: MIT
// graph.json files the fuzzer (fuzz/fuzz_graph_json.cpp, docs/testing.md) found to crash, kept
// under tests/data/fuzz_regressions/graph_json/: each must now give one InputError.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/seg/graph_io.hpp"

namespace magex::seg {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(FuzzRegression, GraphJsonInputsAreInputErrors) {
  const fs::path dir = fs::path(MAGEX_SOURCE_DIR) / "tests/data/fuzz_regressions/graph_json";
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file())
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    try {
      read_graph_json(file);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_THAT(message, HasSubstr(file.string()));
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.back(), '.') << message;
    }
  }
}

}  // namespace
}  // namespace magex::seg
