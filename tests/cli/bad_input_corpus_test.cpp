// SPDX-License-Identifier: MIT
// The bad-input corpus (tests/corpus/bad_input.tsv, format in tests/corpus/README.md): every case
// runs the magex program and must give its exit code, exactly one line on stderr starting with
// "error: " that matches the case's message, nothing on stdout, and no half-written output folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;

struct CorpusCase {
  std::string name;
  int code = 0;
  std::string check;  // clean, unchanged or -
  std::vector<std::string> setup;
  std::string message;
  std::string command;
  int line = 0;
};

// gtest (and so ctest's test names) show a case by its name rather than its bytes.
void PrintTo(const CorpusCase& c, std::ostream* os) { *os << c.name; }

fs::path corpus_dir() { return fs::path(MAGEX_SOURCE_DIR) / "tests" / "corpus"; }

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

std::vector<CorpusCase> load_cases() {
  std::vector<CorpusCase> cases;
  std::ifstream in(corpus_dir() / "bad_input.tsv");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line, '\t');
    CorpusCase c;
    c.line = line_no;
    if (f.size() != 6) {
      // Kept as a case that fails, naming the line, rather than silently dropped.
      c.name = "malformed_line_" + std::to_string(line_no);
      c.code = -2;
      cases.push_back(c);
      continue;
    }
    c.name = f[0];
    c.code = std::stoi(f[1]);
    c.check = f[2];
    if (f[3] != "-") c.setup = split(f[3], ',');
    c.message = f[4];
    c.command = f[5];
    cases.push_back(c);
  }
  return cases;
}

std::string regex_escape(const std::string& text) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(text, special, R"(\$&)");
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t pos = text.find(from); pos != std::string::npos;
       pos = text.find(from, pos + to.size())) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

/// Every regular file under `path` (or `path` itself when it is a file) with its contents.
std::map<std::string, std::string> snapshot(const fs::path& path) {
  std::map<std::string, std::string> out;
  if (fs::is_regular_file(path)) {
    out[""] = read_file(path);
  } else if (fs::is_directory(path)) {
    for (const auto& e : fs::recursive_directory_iterator(path)) {
      if (e.is_regular_file()) out[fs::relative(e.path(), path).string()] = read_file(e.path());
    }
  }
  return out;
}

void run_setup_command(const std::string& args) {
  const auto o = testing::run_cli(args);
  ASSERT_EQ(o.code, 0) << "setup failed: magex " << args << "\n" << o.output;
}

/// A tiny model file made by `magex train` with extra options, for the model-mismatch cases.
std::string make_model(const fs::path& tmp, const std::string& tag, const std::string& options) {
  const fs::path dir = tmp / ("model-" + tag);
  run_setup_command("train --map-size 40x40 --episodes 1 --agents 1 -q " + options + " --out " +
                    dir.string());
  return (dir / "model.json").string();
}

class BadInputCorpus : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(BadInputCorpus, GivesItsExitCodeAndOneErrorLine) {
  const CorpusCase& c = GetParam();
  ASSERT_NE(c.code, -2) << "tests/corpus/bad_input.tsv:" << c.line << ": expected 6 tab-separated fields";
  const fs::path tmp = testing::make_temp_dir("corpus");
  const fs::path out = tmp / "out";

  std::map<std::string, std::string> values = {
      {"{tmp}", tmp.string()},
      {"{out}", out.string()},
      {"{fixtures}", (corpus_dir() / "fixtures").string()},
  };
  const std::string text = c.command + "\t" + c.message;
  if (text.find("{shared}") != std::string::npos) {
    MAGEX_REQUIRE_SHARED_MAPS(maps);
    values["{shared}"] = maps.string();
  }
  if (text.find("{model_k2}") != std::string::npos) {
    values["{model_k2}"] = make_model(tmp, "k2", "--widths 4 --chebyshev-order 2");
  }
  if (text.find("{model_extended}") != std::string::npos) {
    values["{model_extended}"] = make_model(tmp, "extended", "--widths 4 --features extended");
  }
  if (text.find("{model_w4}") != std::string::npos) {
    values["{model_w4}"] = make_model(tmp, "w4", "--widths 4");
  }
  if (text.find("{model_team}") != std::string::npos) {
    values["{model_team}"] = make_model(tmp, "team", "--widths 4 --decision team");
  }
  if (HasFatalFailure()) return;

  // Setup steps: earlier state in the output folder that the command must refuse.
  for (const std::string& step : c.setup) {
    if (step == "out_is_file") {
      write_file_atomic(out, "a file where the output folder should be\n");
    } else if (step == "run_done") {
      run_setup_command("run --map-size 40x40 --agents 1 -q --out " + out.string());
    } else if (step == "eval_done") {
      run_setup_command(
          "eval --map-size 40x40 --agents 1 --trials 1 --planners nearest --no-wall-time -q "
          "--out " + out.string());
    } else if (step == "trials_csv_only") {
      fs::create_directories(out);
      write_file_atomic(out / "trials.csv", "earlier results\n");
    } else if (step == "eval_config_not_json") {
      fs::create_directories(out);
      write_file_atomic(out / "eval_config.json", "{\"maps\": [\n");
    } else if (step == "train_done") {
      run_setup_command("train --map-size 40x40 --episodes 1 --widths 4 --agents 1 -q --out " +
                        out.string());
    } else if (step == "torn_checkpoint") {
      const std::string bytes = read_file(out / "checkpoint.bin");
      write_file_atomic(out / "checkpoint.bin", bytes.substr(0, bytes.size() / 2));
    } else if (step == "curves_bad_header") {
      fs::create_directories(out);
      write_file_atomic(out / "figure5.csv", "mode,agents\ncentralised,1\n");
    } else if (step == "curves_bad_row") {
      fs::create_directories(out);
      write_file_atomic(out / "figure5.csv",
                        "mode,agents,episodes,last,mean_distance,std_distance,coverage\n"
                        "centralised,x,2,1,1,2,3\n");
    } else if (step == "curves_done" || step == "curves_done_without_manifest") {
      run_setup_command(
          "learning-curves --map-size 40x40 --episodes 2 --last 1 --agents 1 --modes centralised "
          "-q --out " + out.string());
      if (step == "curves_done_without_manifest")
        fs::remove(out / "manifest.json");  // as written before learning-curves had one
    } else {
      FAIL() << "unknown setup step '" << step << "'";
    }
    if (HasFatalFailure()) return;
  }

  std::string command = c.command;
  std::string message = c.message;
  for (const auto& [key, value] : values) {
    command = replace_all(command, key, value);
    message = replace_all(message, key, regex_escape(value));
  }
  const auto before = snapshot(out);
  const bool existed = fs::exists(out);

  const auto o = testing::run_cli_streams(command);
  SCOPED_TRACE("magex " + command + "\nstdout: " + o.out + "\nstderr: " + o.err);
  EXPECT_EQ(o.code, c.code);
  EXPECT_THAT(o.err, ::testing::StartsWith("error: "));
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "expected exactly one line";
  EXPECT_TRUE(!o.err.empty() && o.err.back() == '\n');
  EXPECT_TRUE(std::regex_search(o.err, std::regex("^error: .*" + message)))
      << "expected a match for: " << message;
  EXPECT_EQ(o.out, "");

  if (c.check == "clean") {
    // Nothing half-written: the folder is absent, or left empty.
    EXPECT_TRUE(!fs::exists(out) || (fs::is_directory(out) && fs::is_empty(out)))
        << out << " holds files after a refused run";
  } else if (c.check == "unchanged") {
    EXPECT_EQ(fs::exists(out), existed);
    EXPECT_TRUE(snapshot(out) == before) << out << " was changed by a refused run";
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputCorpus, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<CorpusCase>& param_info) {
                           return param_info.param.name;
                         });

TEST(BadInputCorpusFile, HoldsAtLeastThirtyCasesWithDistinctNames) {
  const auto cases = load_cases();
  EXPECT_GE(cases.size(), 30u);
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}

}  // namespace
}  // namespace magex
