// SPDX-License-Identifier: MIT
#include "magex/viz/html_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/episode_timeline.hpp"
#include "magex/viz/segment_colours.hpp"
#include "viz/detail/view_encoding.hpp"
#include "viz/detail/view_page.hpp"

namespace magex::viz {
namespace {

using nlohmann::json;

// Times in the page's tables: a microsecond of a cell is far below anything drawn, and short
// numbers keep the file small. Target spans only decide when a square is drawn: a thousandth
// of a cell is plenty there. -1 stands for +infinity.
double rounded(double t) {
  return std::isfinite(t) ? std::round(t * 1e6) / 1e6 : -1.0;
}
double rounded_coarse(double t) {
  return std::isfinite(t) ? std::round(t * 1e3) / 1e3 : -1.0;
}

std::string escape_html(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON inside <script> must not contain "</" (it would end the element early).
std::string script_safe(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/')
      out += "\\";
  }
  return out;
}

// The template with every `@TITLE@` and `@DATA@` replaced, in one pass (so that a title holding
// "@DATA@" stays text).
std::string fill_template(std::string_view page, const std::string& title,
                          const std::string& data) {
  std::string out;
  out.reserve(page.size() + data.size() + 2 * title.size());
  std::size_t i = 0;
  while (i < page.size()) {
    const std::size_t at = page.find('@', i);
    if (at == std::string_view::npos)
      break;
    out.append(page.substr(i, at - i));
    if (page.substr(at, 7) == "@TITLE@") {
      out += title;
      i = at + 7;
    } else if (page.substr(at, 6) == "@DATA@") {
      out += data;
      i = at + 6;
    } else {
      out += '@';
      i = at + 1;
    }
  }
  out.append(page.substr(std::min(i, page.size())));
  return out;
}

json graph_json(const map::GridMap& map, const seg::RegionGraph& graph) {
  if (graph.width != map.width() || graph.height != map.height() ||
      graph.labels.size() != map.size()) {
    throw ConfigError("region graph is for a " + std::to_string(graph.width) + " x " +
                      std::to_string(graph.height) + " map with " +
                      std::to_string(graph.labels.size()) + " labels, but the map is " +
                      std::to_string(map.width()) + " x " + std::to_string(map.height()));
  }
  const int n = graph.num_nodes();
  std::vector<int> free_labels;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!map.is_free(i))
      continue;
    const int label = graph.labels[i];
    if (label < -1 || label >= n) {
      throw ConfigError("region graph label " + std::to_string(label) + " at cell " +
                        std::to_string(i) + " is not -1 or a node id in [0, " + std::to_string(n) +
                        ")");
    }
    free_labels.push_back(label);
  }
  const std::vector<int> palette = assign_segment_colours(graph);
  json nodes = json::array();
  for (const seg::RegionNode& node : graph.nodes) {
    nodes.push_back({node.centre.x, node.centre.y, palette[static_cast<std::size_t>(node.id)]});
  }
  json edges = json::array();
  for (const seg::RegionEdge& e : graph.edges) {
    if (e.source < 0 || e.source >= n || e.target < 0 || e.target >= n) {
      throw ConfigError("region graph edge " + std::to_string(e.source) + "-" +
                        std::to_string(e.target) + " names a node outside [0, " +
                        std::to_string(n) + ")");
    }
    edges.push_back({e.source, e.target, std::round(e.weight * 1000.0) / 1000.0});
  }
  json colours = json::array();
  for (int i = 0; i < kNumSegmentColours; ++i)
    colours.push_back(to_string(segment_colour(i)));
  return {{"labels", detail::value_runs(free_labels)},
          {"nodes", nodes},
          {"edges", edges},
          {"palette", colours}};
}

json episode_json(const map::GridMap& map, const ViewEpisode& view, int num_agents) {
  if (view.episode == nullptr)
    throw ConfigError("viewer episode '" + view.planner + "' is null");
  const sim::EpisodeResult& episode = *view.episode;
  const EpisodeTimeline timeline(map, episode, num_agents);

  json paths = json::array();
  // Every entered cell gets a flat index (agent 0's entries first, in time order), so the page
  // can tell each cell's detection time from the entry that detected it.
  std::vector<std::pair<double, std::uint32_t>> entry_times;
  for (int a = 0; a < num_agents; ++a) {
    const auto entries = timeline.path(a);
    paths.push_back(detail::encode_path(entries));
    for (const sim::TraceEntry& e : entries) {
      entry_times.emplace_back(e.t, static_cast<std::uint32_t>(entry_times.size()));
    }
  }
  std::stable_sort(entry_times.begin(), entry_times.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<std::uint32_t> detected;
  std::uint32_t largest = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!map.is_free(i))
      continue;
    std::uint32_t value = 0;
    const double t = episode.first_detected.empty() ? std::numeric_limits<double>::infinity()
                                                    : episode.first_detected[i];
    if (std::isfinite(t)) {
      // Sensing happens as a cell is entered, so t is an entry's time; the nearest one is taken
      // in case a caller's times were rounded.
      auto it = std::lower_bound(entry_times.begin(), entry_times.end(), t,
                                 [](const auto& e, double v) { return e.first < v; });
      if (it == entry_times.end() ||
          (it != entry_times.begin() && t - std::prev(it)->first < it->first - t)) {
        --it;
      }
      value = it->second + 1;
    }
    largest = std::max(largest, value);
    detected.push_back(value);
  }
  const int width = largest <= 0xffffu ? 2 : 4;

  json targets = json::array();
  for (int a = 0; a < num_agents; ++a) {
    for (const TargetSpan& s : timeline.targets(a)) {
      if (!(s.until > s.from))
        continue;  // reached at once: never shown
      targets.push_back(rounded_coarse(s.from));
      targets.push_back(rounded_coarse(s.until));
      targets.push_back(a);
      targets.push_back(s.cell.x);
      targets.push_back(s.cell.y);
    }
  }
  json distances = json::array();
  for (double d : episode.agent_distance)
    distances.push_back(rounded(d));
  return {{"planner", view.planner},
          {"status", sim::to_string(episode.status)},
          {"end_time", rounded(timeline.end_time())},
          {"mean_distance", rounded(episode.mean_distance)},
          {"makespan", rounded(episode.makespan)},
          {"coverage", std::round(episode.coverage * 1e6) / 1e6},
          {"decisions", episode.decisions},
          {"agent_distance", distances},
          {"paths", paths},
          {"detected_bytes", width},
          {"detected", detail::base64(detail::little_endian(detected, width))},
          {"targets", targets}};
}

}  // namespace

std::string html_view(const HtmlView& view) {
  if (view.map == nullptr || view.map->empty()) {
    throw ConfigError("viewer: the map is missing or empty (0 cells)");
  }
  if (view.episodes.empty())
    throw ConfigError("viewer: no episode to show");
  if (view.num_agents < 1) {
    throw ConfigError("num_agents", std::to_string(view.num_agents), "must be >= 1");
  }
  const map::GridMap& map = *view.map;
  if (!map.in_bounds(view.start)) {
    throw ConfigError(
        "start", "(" + std::to_string(view.start.x) + ", " + std::to_string(view.start.y) + ")",
        "must be on the " + std::to_string(map.width()) + " x " + std::to_string(map.height()) +
            " map");
  }
  json agent_colours = json::array();
  for (int a = 0; a < view.num_agents; ++a)
    agent_colours.push_back(to_string(agent_colour(a)));
  json episodes = json::array();
  for (const ViewEpisode& e : view.episodes) {
    episodes.push_back(episode_json(map, e, view.num_agents));
  }
  json data = {
      {"format", "magex-view-1"},
      {"title", view.title},
      {"map",
       {{"width", map.width()}, {"height", map.height()}, {"runs", detail::occupancy_runs(map)}}},
      {"start", {view.start.x, view.start.y}},
      {"agents", view.num_agents},
      {"agent_colours", agent_colours},
      {"colours",
       {{"wall", to_string(kWallColour)},
        {"free", to_string(kFreeColour)},
        {"detected", to_string(kDetectedEarlyColour)},
        {"unlabelled", to_string(kUnlabelledColour)},
        {"edge", to_string(kEdgeColour)},
        {"star", to_string(kStarColour)},
        {"start", to_string(kStartColour)}}},
      {"layout",
       {{"header", kViewHeaderPx},
        {"pad", kViewPadPx},
        {"gap", kViewGapPx},
        {"panel_title", kViewPanelTitlePx}}},
      {"episodes", episodes},
  };
  if (view.graph != nullptr)
    data["graph"] = graph_json(map, *view.graph);

  return fill_template(detail::view_page_template(), escape_html(view.title),
                       script_safe(data.dump()));
}

void write_html_view(const std::filesystem::path& path, const HtmlView& view) {
  write_file_atomic(path, html_view(view));
}

}  // namespace magex::viz
