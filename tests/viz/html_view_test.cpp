// SPDX-License-Identifier: MIT
#include "magex/viz/html_view.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../../src/viz/detail/view_encoding.hpp"
#include "magex/core/error.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/nearest_controller.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/episode_timeline.hpp"

namespace magex::viz {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const char* const kRooms = R"(
  ##############
  #.....#......#
  #.....#......#
  #............#
  #.....#......#
  ###.#####.####
  #............#
  #............#
  ##############
)";

sim::EpisodeResult run(const map::GridMap& map, int agents) {
  sim::NearestUndetectedController controller;
  sim::SimConfig config;
  config.sensor_range_cells = 3;
  return sim::run_episode(map, {1, 1}, agents, controller, config);
}

// The inverse of detail::base64, for checking it.
std::vector<std::uint8_t> unbase64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=')
      break;
    bits = (bits << 6) | static_cast<std::uint32_t>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<std::uint8_t>(bits >> count));
    }
  }
  return out;
}

// The JSON the page reads.
nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script id=\"magex-data\" type=\"application/json\">";
  const std::size_t a = page.find(open);
  EXPECT_NE(a, std::string::npos);
  const std::size_t b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

TEST(ViewEncoding, Base64MatchesRfc4648) {
  const auto bytes = [](const std::string& s) {
    return std::vector<std::uint8_t>(s.begin(), s.end());
  };
  EXPECT_EQ(detail::base64(bytes("")), "");
  EXPECT_EQ(detail::base64(bytes("f")), "Zg==");
  EXPECT_EQ(detail::base64(bytes("fo")), "Zm8=");
  EXPECT_EQ(detail::base64(bytes("foobar")), "Zm9vYmFy");
  const std::vector<std::uint32_t> values{1, 0x1234, 0xffff};
  EXPECT_EQ(detail::little_endian(values, 2),
            (std::vector<std::uint8_t>{1, 0, 0x34, 0x12, 0xff, 0xff}));
  EXPECT_EQ(detail::little_endian(std::vector<std::uint32_t>{0x01020304}, 4),
            (std::vector<std::uint8_t>{4, 3, 2, 1}));
}

TEST(ViewEncoding, RunsAlternateObstacleAndFree) {
  const map::GridMap map = map::GridMap::from_ascii("#..#\n....\n");
  EXPECT_EQ(detail::occupancy_runs(map), (std::vector<std::int64_t>{1, 2, 1, 4}));
  EXPECT_EQ(detail::occupancy_runs(map::GridMap::from_ascii("..\n")),
            (std::vector<std::int64_t>{0, 2}));
  const std::vector<int> labels{3, 3, -1, 5, 5, 5};
  EXPECT_EQ(detail::value_runs(labels), (std::vector<std::int64_t>{3, 2, -1, 1, 5, 3}));
}

TEST(ViewEncoding, PathsReadBackAsTheTrace) {
  const map::GridMap map = map::GridMap::from_ascii(kRooms);
  const sim::EpisodeResult e = run(map, 3);
  const EpisodeTimeline timeline(map, e, 3);
  for (int a = 0; a < 3; ++a) {
    const auto entries = timeline.path(a);
    const std::string text = detail::encode_path(entries);
    // One letter per step, plus a time for the steps after a wait.
    EXPECT_GE(text.size(), entries.size() - 1);
    const auto decoded = detail::decode_path(text, a);
    ASSERT_EQ(decoded.size(), entries.size());
    for (std::size_t j = 0; j < entries.size(); ++j) {
      EXPECT_EQ(decoded[j].cell, entries[j].cell) << "agent " << a << " entry " << j;
      EXPECT_NEAR(decoded[j].t, entries[j].t, 1e-9) << "agent " << a << " entry " << j;
    }
  }
}

TEST(ViewEncoding, AWaitIsWrittenAsTheTimeOfTheNextCell) {
  const std::vector<sim::TraceEntry> entries{
      {0, 0.0, {2, 2}}, {0, 1.0, {3, 2}}, {0, 7.25, {4, 3}}, {0, 8.25, {4, 4}}};
  const std::string text = detail::encode_path(entries);
  EXPECT_EQ(text, "2,2:d@7.25;cx");
  const auto back = detail::decode_path(text, 0);
  ASSERT_EQ(back.size(), 4u);
  EXPECT_DOUBLE_EQ(back[2].t, 7.25);
  EXPECT_DOUBLE_EQ(back[3].t, 8.25);
  EXPECT_THROW(detail::decode_path("2,2:dk", 0), ConfigError);
  EXPECT_THROW(detail::decode_path("22d", 0), ConfigError);
}

class HtmlViewTest : public ::testing::Test {
 protected:
  map::GridMap map_ = map::GridMap::from_ascii(kRooms);
  sim::EpisodeResult first_ = run(map_, 3);
  sim::EpisodeResult second_ = run(map_, 3);
  HtmlView view() const {
    HtmlView v;
    v.title = "rooms <&> test";
    v.map = &map_;
    v.start = {1, 1};
    v.num_agents = 3;
    v.episodes = {{"nearest", &first_}, {"again", &second_}};
    return v;
  }
};

TEST_F(HtmlViewTest, ThePageIsSelfContained) {
  const std::string page = html_view(view());
  EXPECT_THAT(page, HasSubstr("<!DOCTYPE html>"));
  for (const char* external : {"http://", "https://", "src=", "<link", "@import", "url(", "fetch(",
                               "XMLHttpRequest", "import("}) {
    EXPECT_THAT(page, Not(HasSubstr(external))) << external;
  }
  EXPECT_THAT(page, HasSubstr("<title>rooms &lt;&amp;&gt; test - magex view</title>"));
  // Both tokens are replaced everywhere.
  EXPECT_THAT(page, Not(HasSubstr("@TITLE@")));
  EXPECT_THAT(page, Not(HasSubstr("@DATA@")));
}

TEST_F(HtmlViewTest, TheDataHoldsTheMapTheTraceAndTheDetectionTimes) {
  const nlohmann::json d = page_data(html_view(view()));
  EXPECT_EQ(d["format"], "magex-view-1");
  EXPECT_EQ(d["map"]["width"], map_.width());
  EXPECT_EQ(d["map"]["runs"].get<std::vector<std::int64_t>>(), detail::occupancy_runs(map_));
  EXPECT_EQ(d["agents"], 3);
  EXPECT_EQ(d["agent_colours"][1], to_string(agent_colour(1)));
  EXPECT_EQ(d["layout"]["header"], kViewHeaderPx);
  ASSERT_EQ(d["episodes"].size(), 2u);
  const auto& e = d["episodes"][0];
  EXPECT_EQ(e["planner"], "nearest");
  EXPECT_EQ(e["status"], "ok");
  EXPECT_NEAR(e["end_time"].get<double>(), first_.end_time, 1e-6);
  EXPECT_NEAR(e["mean_distance"].get<double>(), first_.mean_distance, 1e-6);

  // Decode the paths and the detection entries, and compare with the episode.
  const EpisodeTimeline timeline(map_, first_, 3);
  std::vector<double> flat_times;
  for (int a = 0; a < 3; ++a) {
    const auto decoded = detail::decode_path(e["paths"][a].get<std::string>(), a);
    ASSERT_EQ(decoded.size(), timeline.path(a).size());
    for (const auto& entry : decoded)
      flat_times.push_back(entry.t);
  }
  ASSERT_EQ(e["detected_bytes"], 2);
  const auto bytes = unbase64(e["detected"].get<std::string>());
  ASSERT_EQ(bytes.size(), 2 * map_.count_free());
  std::size_t k = 0;
  for (std::size_t i = 0; i < map_.size(); ++i) {
    if (!map_.is_free(i))
      continue;
    const unsigned value = bytes[2 * k] | (bytes[2 * k + 1] << 8);
    ++k;
    const double t = first_.first_detected[i];
    if (!std::isfinite(t)) {
      EXPECT_EQ(value, 0u);
      continue;
    }
    ASSERT_GE(value, 1u);
    ASSERT_LE(value, flat_times.size());
    EXPECT_NEAR(flat_times[value - 1], t, 1e-9) << "cell " << i;
  }

  // Target spans: five numbers each, agent and cell as in the decision log.
  const auto targets = e["targets"].get<std::vector<double>>();
  ASSERT_EQ(targets.size() % 5, 0u);
  ASSERT_FALSE(targets.empty());
  for (std::size_t j = 0; j < targets.size(); j += 5) {
    const int agent = static_cast<int>(targets[j + 2]);
    const Cell cell{static_cast<int>(targets[j + 3]), static_cast<int>(targets[j + 4])};
    const double until = targets[j + 1] < 0 ? targets[j] + 1.0 : targets[j + 1];
    ASSERT_GT(until, targets[j]);
    EXPECT_EQ(timeline.target(agent, (targets[j] + until) / 2.0), cell);
  }
}

TEST_F(HtmlViewTest, TheGraphIsInlinedWhenGiven) {
  seg::RegionGraph graph;
  graph.width = map_.width();
  graph.height = map_.height();
  graph.labels.assign(map_.size(), -1);
  for (std::size_t i = 0; i < map_.size(); ++i) {
    if (map_.is_free(i))
      graph.labels[i] = map_.cell(i).y < 5 ? 0 : 1;
  }
  graph.nodes = {{0, {3, 2}, 10}, {1, {6, 6}, 10}};
  graph.edges = {{0, 1, 5.0, 0.5}};
  HtmlView v = view();
  v.graph = &graph;
  const nlohmann::json d = page_data(html_view(v));
  ASSERT_TRUE(d.contains("graph"));
  EXPECT_EQ(d["graph"]["nodes"].size(), 2u);
  EXPECT_EQ(d["graph"]["edges"][0][2], 0.5);
  const auto runs = d["graph"]["labels"].get<std::vector<int>>();
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0], 0);
  EXPECT_EQ(runs[2], 1);
  EXPECT_EQ(runs[1] + runs[3], static_cast<int>(map_.count_free()));

  graph.labels.pop_back();
  EXPECT_THROW(html_view(v), ConfigError);
}

TEST_F(HtmlViewTest, ScriptEndTagsInTheTitleCannotEndTheDataEarly) {
  HtmlView v = view();
  v.title = "</script><b>@DATA@";
  const std::string page = html_view(v);
  EXPECT_EQ(page_data(page)["title"], v.title);
  EXPECT_THAT(page, HasSubstr("&lt;/script&gt;&lt;b&gt;@DATA@"));
}

TEST_F(HtmlViewTest, RejectsViewsWithoutEpisodesOrMap) {
  HtmlView v = view();
  v.episodes.clear();
  EXPECT_THROW(html_view(v), ConfigError);
  v = view();
  v.map = nullptr;
  EXPECT_THROW(html_view(v), ConfigError);
  v = view();
  v.num_agents = 2;  // the trace has agent 2
  try {
    html_view(v);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("agent 2 is outside [0, 2)"));
  }
}

}  // namespace
}  // namespace magex::viz
