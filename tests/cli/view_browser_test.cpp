// SPDX-License-Identifier: MIT
// The viewer page in a real browser: `magex view` writes index.html, headless Chromium takes
// screenshots of it at two slider positions (set in the URL fragment), and the pictures must
// differ and show every agent where its trace.csv says it is at that time (EpisodeTimeline's
// rules, which the page's script follows). Skips when Chromium is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../viz/png_image.hpp"
#include "magex/map/map_io.hpp"
#include "magex/sim/episode.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/episode_timeline.hpp"
#include "magex/viz/html_view.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;

// The browser: $MAGEX_CHROMIUM, else Debian's chromium.
std::string chromium_path() {
  if (const char* env = std::getenv("MAGEX_CHROMIUM"); env != nullptr && *env != '\0')
    return env;
  return "/usr/bin/chromium";
}

// Takes a screenshot of `url` into `png` with a fresh profile and no network use. Returns the
// browser's output when it failed.
std::string screenshot(const std::string& url, const fs::path& png, int width, int height,
                       const fs::path& profile) {
  const std::string command =
      "timeout 120 " + chromium_path() +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --force-device-scale-factor=1 --user-data-dir=" +
      profile.string() + " --window-size=" + std::to_string(width) + "," + std::to_string(height) +
      " --screenshot=" + png.string() + " '" + url + "'";
  std::string output;
  const int code = testing::run_command(command, &output);
  if (code != 0 || !fs::exists(png))
    return "exit " + std::to_string(code) + ": " + output;
  return "";
}

// trace.csv (`agent,t,x,y`) as an episode's trace.
sim::EpisodeResult read_trace(const fs::path& path, int& num_agents) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "agent,t,x,y");
  sim::EpisodeResult e;
  num_agents = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string field[4];
    for (auto& f : field)
      std::getline(row, f, ',');
    sim::TraceEntry entry{
        std::stoi(field[0]), std::stod(field[1]), {std::stoi(field[2]), std::stoi(field[3])}};
    num_agents = std::max(num_agents, entry.agent + 1);
    e.end_time = std::max(e.end_time, entry.t);
    e.trace.push_back(entry);
  }
  return e;
}

TEST(ViewBrowser, ScreenshotsShowTheAgentsWhereTheTraceSays) {
  if (::access(chromium_path().c_str(), X_OK) != 0) {
    GTEST_SKIP() << chromium_path()
                 << " not found (Debian package chromium; or set MAGEX_CHROMIUM)";
  }
  const fs::path base = testing::make_temp_dir("cli-view-browser");
  const fs::path dir = base / "view";
  const std::vector<std::string> planners{"frontier", "hungarian"};
  const auto o = testing::run_cli(
      "view --map-size 60x50 --agents 4 --planners frontier,hungarian"
      " --seed 2 --out " +
      dir.string());
  ASSERT_EQ(o.code, 0) << o.output;

  const map::GridMap map = map::read_map(dir / "map.pgm");
  std::vector<sim::EpisodeResult> episodes;
  std::vector<viz::EpisodeTimeline> timelines;
  int agents = 0;
  for (const auto& name : planners) {
    episodes.push_back(read_trace(dir / ("trace_" + name + ".csv"), agents));
  }
  ASSERT_EQ(agents, 4);
  for (const auto& e : episodes)
    timelines.emplace_back(map, e, agents);
  const double end = std::min(timelines[0].end_time(), timelines[1].end_time());
  ASSERT_GT(end, 20.0);

  // A layout the page pins down: s pixels per cell, the two panels side by side.
  const int s = 6;
  const int width = 2 * viz::kViewPadPx + 2 * map.width() * s + viz::kViewGapPx;
  const int height = viz::kViewHeaderPx + viz::kViewPanelTitlePx + map.height() * s + 90;
  const double agent_radius_px = std::clamp(0.8 * s, 4.0, 9.0);

  std::vector<std::vector<viz::Colour>> shots;
  int checked = 0;
  for (const double fraction : {0.3, 0.7}) {
    char t_text[32];
    std::snprintf(t_text, sizeof t_text, "%.3f", fraction * end);
    const double t = std::strtod(t_text, nullptr);
    const fs::path png = base / ("shot_" + std::string(t_text) + ".png");
    const std::string url = "file://" + fs::absolute(dir / "index.html").string() + "#t=" + t_text +
                            "&s=" + std::to_string(s) + "&cols=2";
    const std::string failure = screenshot(url, png, width, height, base / "profile");
    ASSERT_EQ(failure, "") << url;
    const viz::testing::PngImage image(png);
    ASSERT_EQ(image.width(), width);
    ASSERT_EQ(image.height(), height);
    std::printf("screenshot at t = %s: %d x %d px, %ju bytes\n", t_text, image.width(),
                image.height(), static_cast<std::uintmax_t>(fs::file_size(png)));

    for (std::size_t p = 0; p < planners.size(); ++p) {
      const double left =
          viz::kViewPadPx + static_cast<double>(p) * (map.width() * s + viz::kViewGapPx);
      const double top = viz::kViewHeaderPx + viz::kViewPanelTitlePx;
      std::vector<Point> at;
      for (int a = 0; a < agents; ++a)
        at.push_back(timelines[p].pose(a, t).position);
      for (int a = 0; a < agents; ++a) {
        // Discs are drawn in agent order, so the highest one covering the centre is seen; a
        // centre near another disc's rim (anti-aliased) is not checked.
        int shown = a;
        bool near_rim = false;
        for (int b = 0; b < agents; ++b) {
          if (b == a)
            continue;
          const double d = std::hypot(at[b].x - at[a].x, at[b].y - at[a].y) * s;
          if (d < agent_radius_px - 1.5 && b > shown)
            shown = b;
          if (d >= agent_radius_px - 1.5 && d <= agent_radius_px + 1.5)
            near_rim = true;
        }
        if (near_rim)
          continue;
        const double x = left + (at[a].x + 0.5) * s;
        const double y = top + (at[a].y + 0.5) * s;
        const viz::Colour seen = image.at(x, y);
        EXPECT_LE(viz::testing::colour_distance(seen, viz::agent_colour(shown)), 3)
            << planners[p] << " agent " << a << " at t = " << t_text << ": expected "
            << viz::to_string(viz::agent_colour(shown)) << " at (" << x << ", " << y << "), found "
            << viz::to_string(seen);
        ++checked;
      }
    }
    std::vector<viz::Colour> pixels;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x)
        pixels.push_back(image.at(x, y));
    }
    shots.push_back(std::move(pixels));
  }
  EXPECT_GE(checked, 12);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < shots[0].size(); ++i)
    differing += shots[0][i] != shots[1][i];
  EXPECT_GT(differing, 1000u) << "the two slider positions should look different";
}

}  // namespace
}  // namespace magex
