// SPDX-License-Identifier: MIT
// End-to-end tests of the magex program: exit codes, one-line error messages, output files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "magex/core/files.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using Outcome = testing::CliOutcome;

Outcome magex_cli(const std::string& args) { return testing::run_cli(args); }

/// The error line: exactly one line, starting with "error: ".
std::string single_error_line(const Outcome& o) {
  EXPECT_THAT(o.output, StartsWith("error: ")) << o.output;
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  return o.output;
}

std::filesystem::path write_small_map(const std::filesystem::path& dir, const std::string& ascii) {
  const auto path = dir / "small.pgm";
  map::write_map(path, map::GridMap::from_ascii(ascii));
  return path;
}

const char* kRoom =
    "##########\n"
    "#........#\n"
    "#........#\n"
    "#...##...#\n"
    "#........#\n"
    "##########\n";

TEST(Cli, HelpListsTheCommands) {
  const auto o = magex_cli("--help");
  EXPECT_EQ(o.code, 0);
  EXPECT_THAT(o.output, HasSubstr("run"));
}

TEST(Cli, UnknownOptionIsAUsageError) {
  const auto o = magex_cli("run --no-such-option");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(single_error_line(o), HasSubstr("--no-such-option"));
}

TEST(Cli, MissingMapFileNamesIt) {
  const auto o = magex_cli("run --map /nonexistent/map.png --out " +
                           testing::make_temp_dir("cli").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("/nonexistent/map.png"));
}

TEST(Cli, FileThatIsNotAnImageIsRefused) {
  const auto dir = testing::make_temp_dir("cli");
  write_file_atomic(dir / "notes.png", "this is not an image\n");
  const auto o = magex_cli("run --map " + (dir / "notes.png").string() + " --out " +
                           (dir / "out").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("notes.png"));
}

TEST(Cli, TruncatedPngIsRefused) {
  const auto dir = testing::make_temp_dir("cli");
  map::GrayImage image{64, 64, std::vector<std::uint8_t>(64 * 64, 255)};
  for (std::size_t i = 0; i < image.pixels.size(); i += 7) image.pixels[i] = 0;
  map::write_png_gray(dir / "full.png", image);
  const std::string bytes = read_file(dir / "full.png");
  write_file_atomic(dir / "cut.png", bytes.substr(0, bytes.size() / 2));
  const auto o = magex_cli("run --map " + (dir / "cut.png").string() + " --out " +
                           (dir / "out").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("cut.png"));
}

TEST(Cli, ZeroSizedImagesAreRefused) {
  const auto dir = testing::make_temp_dir("cli");
  write_file_atomic(dir / "empty.png", "");
  write_file_atomic(dir / "zero.pgm", "P5\n0 0\n255\n");
  for (const char* name : {"empty.png", "zero.pgm"}) {
    const auto o = magex_cli("run --map " + (dir / name).string() + " --out " +
                             (dir / "out").string());
    EXPECT_EQ(o.code, 3) << name;
    EXPECT_THAT(single_error_line(o), HasSubstr(name));
  }
}

TEST(Cli, MapWithoutFreeCellIsRefused) {
  const auto dir = testing::make_temp_dir("cli");
  const auto path = write_small_map(dir, "####\n####\n");
  const auto o = magex_cli("run --map " + path.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("free"));
}

TEST(Cli, StartInsideAWallOrOffTheMapIsRefused) {
  const auto dir = testing::make_temp_dir("cli");
  const auto path = write_small_map(dir, kRoom);
  auto o = magex_cli("run --map " + path.string() + " --start 0 0 --out " +
                     (dir / "a").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("start (0, 0) is inside a wall"));
  o = magex_cli("run --map " + path.string() + " --start 50 2 --out " + (dir / "b").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("start (50, 2) is off the map"));
}

TEST(Cli, ImpossibleNumbersAreUsageErrors) {
  for (const std::string args :
       {"--downsample 0", "--downsample -2", "--sensor-range -1", "--agents 0",
        "--coverage 1.5", "--map-size 10"}) {
    const auto o = magex_cli("run " + args + " --out " + testing::make_temp_dir("cli").string());
    EXPECT_EQ(o.code, 2) << args;
    const std::string line = single_error_line(o);
    const std::string option = args.substr(2, args.find(' ') - 2);
    EXPECT_THAT(line, HasSubstr(option)) << args;
  }
}

TEST(Cli, OutputFolderWithResultsIsNotOverwritten) {
  const auto dir = testing::make_temp_dir("cli");
  write_file_atomic(dir / "trials.csv", "earlier results\n");
  const auto o = magex_cli("run --out " + dir.string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(single_error_line(o), HasSubstr("already holds files"));
  EXPECT_EQ(read_file(dir / "trials.csv"), "earlier results\n");
}

/// Reads trace.csv into per-agent lists of (t, x, y).
std::map<int, std::vector<std::array<double, 3>>> read_trace(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "agent,t,x,y");
  std::map<int, std::vector<std::array<double, 3>>> out;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string a, t, x, y;
    std::getline(fields, a, ',');
    std::getline(fields, t, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    out[std::stoi(a)].push_back({std::stod(t), std::stod(x), std::stod(y)});
  }
  return out;
}

TEST(Cli, RunOnTheEmbeddedDefaultWritesConsistentResults) {
  const auto dir = testing::make_temp_dir("cli") / "run";
  const auto o = magex_cli("run --agents 3 --seed 5 --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("coverage 1.0000"));
  for (const char* f : {"trials.csv", "trace.csv", "map.pgm", "exploration.png", "manifest.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const auto rows = exp::read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, "ok");
  EXPECT_DOUBLE_EQ(rows[0].coverage, 1.0);
  EXPECT_EQ(rows[0].agents, 3);

  // Independent check from the written files: the trace runs on the written map under the
  // motion rules, starts at the trial's start at t = 0, and its step lengths add up to the
  // reported distances (a step in progress at the end adds at most sqrt 2 per agent).
  const map::GridMap m = map::read_map(dir / "map.pgm");
  const auto trace = read_trace(dir / "trace.csv");
  ASSERT_EQ(trace.size(), 3u);
  double walked_sum = 0.0;
  double walked_max = 0.0;
  for (const auto& [agent, cells] : trace) {
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells[0][0], 0.0);
    EXPECT_EQ(cells[0][1], rows[0].start_x);
    EXPECT_EQ(cells[0][2], rows[0].start_y);
    double walked = 0.0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell c{static_cast<int>(cells[i][1]), static_cast<int>(cells[i][2])};
      ASSERT_TRUE(m.is_free(c)) << "agent " << agent << " in a wall at " << c.x << "," << c.y;
      if (i == 0) continue;
      const Cell p{static_cast<int>(cells[i - 1][1]), static_cast<int>(cells[i - 1][2])};
      const int dx = std::abs(c.x - p.x);
      const int dy = std::abs(c.y - p.y);
      ASSERT_TRUE(dx <= 1 && dy <= 1 && dx + dy > 0) << "jump at step " << i;
      if (dx + dy == 2) {
        ASSERT_TRUE(m.is_free({p.x, c.y}) && m.is_free({c.x, p.y})) << "corner cut at " << i;
      }
      walked += dx + dy == 2 ? std::sqrt(2.0) : 1.0;
      EXPECT_NEAR(cells[i][0], walked, 1e-4) << "time is distance";
    }
    walked_sum += walked;
    walked_max = std::max(walked_max, walked);
  }
  EXPECT_LE(walked_sum / 3.0, rows[0].mean_distance + 1e-3);
  EXPECT_GE(walked_sum / 3.0, rows[0].mean_distance - std::sqrt(2.0) - 1e-3);
  EXPECT_NEAR(walked_max, rows[0].makespan, std::sqrt(2.0) + 1e-3);
}

TEST(Cli, SameSeedGivesTheSameTrace) {
  const auto a = testing::make_temp_dir("cli") / "a";
  const auto b = testing::make_temp_dir("cli") / "b";
  ASSERT_EQ(magex_cli("run --agents 4 --seed 9 --out " + a.string()).code, 0);
  ASSERT_EQ(magex_cli("run --agents 4 --seed 9 --out " + b.string()).code, 0);
  EXPECT_EQ(read_file(a / "trace.csv"), read_file(b / "trace.csv"));
  EXPECT_EQ(read_file(a / "map.pgm"), read_file(b / "map.pgm"));
}

TEST(Cli, RunsOnASharedMapWhenPresent) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  const auto dir = testing::make_temp_dir("cli") / "lab_f";
  const auto o = magex_cli("run --map " + (maps / "lab_f_scan.png").string() +
                           " --crop --downsample 6 --agents 4 --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("lab_f_scan"));
  EXPECT_THAT(o.output, HasSubstr("status     ok"));
}

}  // namespace
}  // namespace magex
