// SPDX-License-Identifier: MIT
#include "magex/exp/map_split.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex::exp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kHeader = R"("format": "magex-map-split", "format_version": 1)";

std::string document(const std::string& lists) {
  return "{" + kHeader + ", " + lists + "}";
}

const std::string kLists =
    R"("train": ["a.png", "a_furnitures.png"], "validation": ["b.png"], "test": ["c.pgm"],)"
    R"( "excluded": ["a_gt_segmentation.png"])";

fs::path committed_split_file() {
  return fs::path(MAGEX_SOURCE_DIR) / "configs" / "splits.json";
}

TEST(MapSplit, NamesRoundTrip) {
  for (const Split s : kAllSplits)
    EXPECT_EQ(parse_split(split_name(s)), s);
  EXPECT_EQ(split_name(Split::kValidation), "validation");
  EXPECT_FALSE(parse_split("trian").has_value());
  EXPECT_FALSE(parse_split("Train").has_value());
}

TEST(MapSplit, LooksUpMapsByFileName) {
  const MapSplit split = MapSplit::parse(document(kLists), "s.json");
  EXPECT_EQ(split.size(), 5u);
  EXPECT_EQ(split.split_of("a.png"), Split::kTrain);
  EXPECT_EQ(split.split_of("/work/shared/maps/a_furnitures.png"), Split::kTrain);
  EXPECT_EQ(split.split_of("../maps/b.png"), Split::kValidation);
  EXPECT_EQ(split.split_of("c.pgm"), Split::kTest);
  EXPECT_EQ(split.split_of("x/a_gt_segmentation.png"), Split::kExcluded);
  EXPECT_FALSE(split.split_of("d.png").has_value());
  EXPECT_FALSE(split.split_of("A.png").has_value()) << "file names are case-sensitive";
  EXPECT_FALSE(split.split_of("a.png/").has_value()) << "a folder is not the file";
  EXPECT_THAT(split.files(Split::kTrain), ::testing::ElementsAre("a.png", "a_furnitures.png"));
  EXPECT_TRUE(split.files(Split::kTest) == std::vector<std::string>{"c.pgm"});
  EXPECT_TRUE(split.notes().empty());
  EXPECT_EQ(split.source(), "s.json");
}

TEST(MapSplit, ReadsNotesAndEmptyLists) {
  const MapSplit split = MapSplit::parse(
      document(R"("notes": ["why"], "train": ["a.png"], "validation": [], "test": [],)"
               R"( "excluded": [])"),
      "s.json");
  EXPECT_EQ(split.notes(), std::vector<std::string>{"why"});
  EXPECT_TRUE(split.files(Split::kValidation).empty());
  EXPECT_EQ(split.size(), 1u);
}

TEST(MapSplit, BadFilesGetOneLineNamingTheFileKeyAndExpectation) {
  struct Case {
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"{\"format\": ", "s.json: malformed JSON ("},
      {"[1, 2]", "s.json: expected a JSON object at the top level, found array"},
      {"{\"format_version\": 1, " + kLists + "}",
       "s.json: missing key 'format', expected \"magex-map-split\""},
      {R"({"format": "magex-model", "format_version": 1, )" + kLists + "}",
       "s.json: key 'format': expected \"magex-map-split\", found \"magex-model\""},
      {R"({"format": "magex-map-split", )" + kLists + "}",
       "s.json: missing key 'format_version', expected 1"},
      {R"({"format": "magex-map-split", "format_version": 2, )" + kLists + "}",
       "s.json: key 'format_version': expected 1 (the version this build reads), found 2"},
      {R"({"format": "magex-map-split", "format_version": "1", )" + kLists + "}",
       "s.json: key 'format_version': expected 1 (the version this build reads), found \"1\""},
      {document(kLists + R"(, "trian": ["d.png"])"),
       "s.json: unknown key 'trian', expected one of format, format_version, notes, train, "
       "validation, test, excluded"},
      {document(kLists + R"(, "test": ["d.png"])"),
       "s.json: key 'test' is given twice, expected each key once"},
      {document(R"("train": ["a.png"], "validation": [], "test": [])"),
       "s.json: missing key 'excluded', expected a list of file names (empty if none)"},
      {document(R"("train": "a.png", "validation": [], "test": [], "excluded": [])"),
       "s.json: key 'train': expected a list of file names, found string"},
      {document(R"("train": ["a.png", 5], "validation": [], "test": [], "excluded": [])"),
       "s.json: key 'train' item 1: expected a file name (a string), found 5"},
      {document(R"("train": [], "validation": ["maps/b.png"], "test": [], "excluded": [])"),
       "s.json: key 'validation' item 0: expected a file name without folders, found "
       "'maps/b.png'"},
      {document(R"("train": [""], "validation": [], "test": [], "excluded": [])"),
       "s.json: key 'train' item 0: expected a file name without folders, found ''"},
      {document(R"("train": ["a.png"], "validation": [], "test": ["a.png"], "excluded": [])"),
       "s.json: key 'test' item 0: file 'a.png' is listed twice (also in 'train'), expected each "
       "file in one split once"},
      {document(R"("train": ["a.png", "b.png", "a.png"], "validation": [], "test": [],)"
                R"( "excluded": [])"),
       "s.json: key 'train' item 2: file 'a.png' is listed twice (also in 'train')"},
      {document(R"("notes": "x", )" + kLists),
       "s.json: key 'notes': expected a list of strings, found \"x\""},
  };
  for (const Case& c : cases) {
    try {
      (void)MapSplit::parse(c.text, "s.json");
      ADD_FAILURE() << "expected an InputError for " << c.text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message)) << c.text;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    }
  }
}

TEST(MapSplit, ReadNamesAMissingFile) {
  const fs::path missing = magex::testing::make_temp_dir("split") / "none.json";
  try {
    (void)MapSplit::read(missing);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing.string()));
  }
}

TEST(MapSplit, ReadsAFile) {
  const fs::path file = magex::testing::make_temp_dir("split") / "splits.json";
  write_file_atomic(file, document(kLists));
  const MapSplit split = MapSplit::read(file);
  EXPECT_EQ(split.split_of("b.png"), Split::kValidation);
  EXPECT_EQ(split.source(), file.string());
}

TEST(MapSplit, CheckReturnsTheOffendingPathsWithTheirSplit) {
  const MapSplit split = MapSplit::parse(document(kLists), "configs/splits.json");
  const std::vector<fs::path> paths = {"m/a.png", "m/c.pgm", "m/d.png", "m/b.png",
                                       "m/a_furnitures.png"};
  const std::vector<SplitViolation> train_only = check_maps(split, paths, {Split::kTrain});
  ASSERT_EQ(train_only.size(), 3u);
  EXPECT_EQ(train_only[0].path, "m/c.pgm");
  EXPECT_EQ(train_only[0].split, Split::kTest);
  EXPECT_EQ(train_only[1].path, "m/d.png");
  EXPECT_FALSE(train_only[1].split.has_value());
  EXPECT_EQ(train_only[2].path, "m/b.png");
  EXPECT_EQ(train_only[2].split, Split::kValidation);
  EXPECT_EQ(split_refusal_message(split, train_only, {Split::kTrain}, "train --maps"),
            "train --maps may use only train maps of configs/splits.json; found m/c.pgm (test), "
            "m/d.png (not listed), m/b.png (validation)");

  const auto with_unlisted = check_maps(split, paths, {Split::kTrain, Split::kValidation}, true);
  ASSERT_EQ(with_unlisted.size(), 1u);
  EXPECT_EQ(with_unlisted[0].path, "m/c.pgm");
  EXPECT_EQ(
      split_refusal_message(split, with_unlisted, {Split::kTrain, Split::kValidation}, "selection"),
      "selection may use only train or validation maps of configs/splits.json; found "
      "m/c.pgm (test)");
  EXPECT_TRUE(check_maps(split, {"a.png", "b.png", "c.pgm"},
                         {Split::kTrain, Split::kValidation, Split::kTest})
                  .empty());
  EXPECT_TRUE(check_maps(split, {}, {}).empty());
  // Ground truth is never a map to run on, whatever is allowed besides.
  EXPECT_EQ(check_maps(split, {"a_gt_segmentation.png"}, {Split::kTrain, Split::kTest}).size(), 1u);
}

// ---- the committed split of the shared dataset ----------------------------------------------

/// The building a dataset file renders, by the dataset's names (verified by looking at them,
/// docs/protocol.md): variants drop their suffixes and the extra renderings map to their scan.
std::string building_of(std::string name) {
  name = fs::path(name).stem().string();
  for (const std::string suffix : {"_gt_segmentation", "_trashbins", "_furnitures"}) {
    if (name.size() > suffix.size() && name.ends_with(suffix)) {
      name.resize(name.size() - suffix.size());
    }
  }
  static const std::map<std::string, std::string> kSameBuilding = {
      {"freiburg_building101", "Freiburg101_scan"},
      {"freiburg_building52", "Freiburg52_scan"},
      {"freiburg_building79", "Freiburg79_scan"},
      {"lab_a", "lab_a_scan"},
      {"lab_b", "lab_b_scan"},
      {"lab_c", "lab_c_scan"},
      {"lab_d", "lab_d_scan"},
      {"intel_map", "lab_intel"},
      {"map", "lab_ipa"},
  };
  const auto it = kSameBuilding.find(name);
  return it == kSameBuilding.end() ? name : it->second;
}

TEST(MapSplit, BuildingOfGroupsTheDatasetsNames) {
  EXPECT_EQ(building_of("lab_b_scan_furnitures_trashbins.png"), "lab_b_scan");
  EXPECT_EQ(building_of("lab_b.png"), "lab_b_scan");
  EXPECT_EQ(building_of("freiburg_building52_trashbins.png"), "Freiburg52_scan");
  EXPECT_EQ(building_of("map.pgm"), "lab_ipa");
  EXPECT_EQ(building_of("office_c_gt_segmentation.png"), "office_c");
  EXPECT_NE(building_of("lab_a.png"), building_of("lab_ipa.png"));
}

TEST(MapSplit, CommittedFileReadsAndKeepsTheLeadsAssignment) {
  const MapSplit split = MapSplit::read(committed_split_file());
  // The paper's three maps train; the buildings kept back as unseen never train or select.
  for (const char* name : {"lab_f_scan.png", "lab_b_scan.png", "lab_intel.png", "intel_map.png",
                           "lab_b.png", "lab_e.png", "office_g_furnitures.png"}) {
    EXPECT_EQ(split.split_of(name), Split::kTrain) << name;
  }
  for (const char* name : {"office_c.png", "office_e_furnitures.png", "lab_c.png", "NLB.png",
                           "freiburg_building52_trashbins.png", "Freiburg52_scan.png"}) {
    EXPECT_EQ(split.split_of(name), Split::kValidation) << name;
  }
  for (const char* name : {"lab_d.png", "freiburg_building79.png", "office_b_furnitures.png",
                           "office_h.png", "lab_a.png", "lab_ipa.png", "map.pgm"}) {
    EXPECT_EQ(split.split_of(name), Split::kTest) << name;
  }
  EXPECT_EQ(split.split_of("lab_f_scan_gt_segmentation.png"), Split::kExcluded);
  EXPECT_FALSE(split.notes().empty());
}

TEST(MapSplit, CommittedFileCoversEverySharedMapOnceAndGroupsShareASplit) {
  MAGEX_REQUIRE_SHARED_MAPS(dir);
  const MapSplit split = MapSplit::read(committed_split_file());
  std::set<std::string> on_disk;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".png" || ext == ".pgm")) {
      on_disk.insert(entry.path().filename().string());
    }
  }
  ASSERT_FALSE(on_disk.empty()) << "no maps in " << dir;
  // Parsing already refuses a file listed twice; here every file on disk is listed and every
  // listed file exists.
  std::set<std::string> listed;
  for (const Split s : kAllSplits) {
    for (const std::string& name : split.files(s))
      listed.insert(name);
  }
  EXPECT_EQ(listed.size(), split.size());
  for (const std::string& name : on_disk) {
    EXPECT_TRUE(split.split_of(name).has_value()) << name << " is not in " << split.source();
  }
  for (const std::string& name : listed) {
    EXPECT_TRUE(on_disk.contains(name)) << name << " is listed but not in " << dir;
  }
  std::map<std::string, std::set<Split>> splits_of_building;
  for (const std::string& name : on_disk) {
    const auto s = split.split_of(name);
    if (!s)
      continue;
    const bool ground_truth = name.ends_with("_gt_segmentation.png");
    EXPECT_EQ(*s == Split::kExcluded, ground_truth) << name;
    if (!ground_truth)
      splits_of_building[building_of(name)].insert(*s);
  }
  for (const auto& [building, splits] : splits_of_building) {
    EXPECT_EQ(splits.size(), 1u) << building << " has renderings in several splits";
  }
  // Every split holds buildings: 8 train, 5 validation, 6 test.
  std::map<Split, int> buildings;
  for (const auto& [building, splits] : splits_of_building)
    ++buildings[*splits.begin()];
  EXPECT_EQ(buildings[Split::kTrain], 8);
  EXPECT_EQ(buildings[Split::kValidation], 5);
  EXPECT_EQ(buildings[Split::kTest], 6);
}

}  // namespace
}  // namespace magex::exp
