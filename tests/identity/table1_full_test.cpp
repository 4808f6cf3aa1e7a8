// SPDX-License-Identifier: MIT
// Every committed Table I trials.csv reproduces byte for byte except wall_s: each sweep rerun in
// full with the options of its eval_config.json and compared with `magex compare-trials`.
// Labelled slow (about a minute on two cores); tests/cli/table1_identity_test.cpp checks a part
// of each in seconds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;

std::string source_file(const std::string& relative) {
  return (std::filesystem::path(MAGEX_SOURCE_DIR) / relative).string();
}

// The paper's three maps as Table I runs them, with `planners` and `extra` options; the rows must
// equal those of `results`/trials.csv, in the same order.
void expect_sweep_reproduces(const std::filesystem::path& maps, const std::string& planners,
                             const std::string& extra, const std::string& results, int rows) {
  const auto out = testing::make_temp_dir("table1-full") / "run";
  const auto run = testing::run_cli(
      "eval --map " + (maps / "lab_f_scan.png").string() + " " +
      (maps / "lab_b_scan.png").string() + " " + (maps / "lab_intel.png").string() +
      " --crop --downsample 6 --agents 1-10 --trials 20 --planners " + planners + " " + extra +
      " --threads 2 -q --out " + out.string());
  ASSERT_EQ(run.code, 0) << run.output;
  const auto check = testing::run_cli("compare-trials " + (out / "trials.csv").string() + " " +
                                      source_file(results + "/trials.csv"));
  EXPECT_EQ(check.code, 0) << check.output;
  EXPECT_THAT(check.output, HasSubstr("identical: " + std::to_string(rows) + " rows"));
}

TEST(Table1Full, Classical) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_sweep_reproduces(maps, "frontier,graph-frontier,hungarian,mtsp", "",
                          "results/table1-classical", 2400);
}

TEST(Table1Full, FrontierPaper) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_sweep_reproduces(maps, "frontier-paper", "", "results/table1-frontier-paper", 600);
}

TEST(Table1Full, ShippedModel) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_sweep_reproduces(maps, "hungarian,magdqn", "--model " + source_file("models/magdqn.json"),
                          "results/table1-magdqn", 1200);
}

TEST(Table1Full, PaperRecipeModel) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_sweep_reproduces(maps, "hungarian,magdqn",
                          "--model " + source_file("models/magdqn-paper.json"),
                          "results/table1-magdqn-paper", 1200);
}

TEST(Table1Full, SparseHalf) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  expect_sweep_reproduces(maps, "hungarian,magdqn",
                          "--model " + source_file("tests/data/models/magdqn-sparse.json"),
                          "results/table1-magdqn-sparse", 1200);
}

}  // namespace
}  // namespace magex
