// SPDX-License-Identifier: MIT
// Byte-identical training: every recipe of tests/golden/training/recipes.txt is trained again and
// its model files, train.csv, eval.csv and checkpoint.bin must equal the recorded ones byte for
// byte (the checkpoint by size and digest). The recorded files were made by the trainer as it was
// before the environment seam; `--update-golden` rewrites them (commit the diff with a reason).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(MAGEX_SOURCE_DIR) / "tests" / "golden" / "training";

bool update_golden() {
  for (const std::string& arg : ::testing::internal::GetArgvs()) {
    if (arg == "--update-golden")
      return true;
  }
  return false;
}

struct Recipe {
  std::string name;
  std::string args;
};

std::vector<Recipe> recipes() {
  std::vector<Recipe> out;
  std::istringstream in(read_file(kGolden / "recipes.txt"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos) {
      ADD_FAILURE() << "recipes.txt: expected 'NAME: ARGUMENTS', found '" << line << "'";
      continue;
    }
    Recipe r{line.substr(0, colon), line.substr(colon + 2)};
    for (std::size_t at; (at = r.args.find("{golden}")) != std::string::npos;)
      r.args.replace(at, 8, kGolden.string());
    out.push_back(r);
  }
  return out;
}

// FNV-1a, 64 bits: enough to tell any change of a file whose size is also compared.
std::string digest(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[64];
  std::snprintf(text, sizeof(text), "%zu bytes, fnv1a64 %016llx\n", bytes.size(),
                static_cast<unsigned long long>(h));
  return text;
}

// The files of a training folder that a seed must reproduce, as recorded: text files as they are,
// the binary checkpoint as its digest (NAME.digest).
std::vector<std::pair<std::string, std::string>> recorded_form(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.insert(e.path().filename().string());
  for (const std::string& name : names) {
    if (name == "checkpoint.bin") {
      out.emplace_back(name + ".digest", digest(read_file(dir / name)));
    } else if (name.ends_with(".json") || name.ends_with(".csv")) {
      if (name != "manifest.json")  // times, host and commit
        out.emplace_back(name, read_file(dir / name));
    }
  }
  return out;
}

void train(const std::string& args, const fs::path& out) {
  const auto o = testing::run_cli("train " + args + " -q --out " + out.string());
  ASSERT_EQ(o.code, 0) << args << "\n" << o.output;
}

void expect_as_recorded(const Recipe& recipe, const fs::path& out) {
  const fs::path expected_dir = kGolden / recipe.name;
  const auto got = recorded_form(out);
  if (update_golden()) {
    fs::remove_all(expected_dir);
    fs::create_directories(expected_dir);
    for (const auto& [name, bytes] : got)
      write_file_atomic(expected_dir / name, bytes);
    return;
  }
  ASSERT_TRUE(fs::is_directory(expected_dir)) << expected_dir;
  std::set<std::string> expected_names;
  for (const auto& e : fs::directory_iterator(expected_dir))
    expected_names.insert(e.path().filename().string());
  std::set<std::string> got_names;
  for (const auto& [name, bytes] : got) {
    got_names.insert(name);
    if (!expected_names.count(name))
      continue;
    const std::string expected = read_file(expected_dir / name);
    EXPECT_TRUE(bytes == expected)
        << recipe.name << ": " << name << " differs from " << (expected_dir / name) << " ("
        << bytes.size() << " bytes, " << expected.size() << " recorded)";
  }
  EXPECT_EQ(got_names, expected_names) << recipe.name;
}

TEST(TrainingGolden, EveryRecipeRetrainsToTheRecordedFilesByteForByte) {
  const auto dir = testing::make_temp_dir("golden");
  const std::vector<Recipe> all = recipes();
  ASSERT_GE(all.size(), 8u);
  for (const Recipe& r : all) {
    SCOPED_TRACE(r.name);
    train(r.args, dir / r.name);
    expect_as_recorded(r, dir / r.name);
  }
  fs::remove_all(dir);
}

// A run stopped part-way and resumed gives the uninterrupted run's files.
TEST(TrainingGolden, AResumedRecipeGivesTheRecordedFiles) {
  if (update_golden())
    GTEST_SKIP() << "the recorded files come from the uninterrupted runs";
  const auto dir = testing::make_temp_dir("golden-resume");
  for (const Recipe& r : recipes()) {
    if (r.name != "distance-decentralised" && r.name != "territory-joint")
      continue;
    SCOPED_TRACE(r.name);
    train(r.args + " --stop-after 3", dir / r.name);
    train(r.args + " --resume", dir / r.name);
    expect_as_recorded(r, dir / r.name);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace magex
