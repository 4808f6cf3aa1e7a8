// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"

namespace magex::viz {

/// One planner's episode shown by the viewer page.
struct ViewEpisode {
  std::string planner;
  const sim::EpisodeResult* episode = nullptr;  ///< not owned; must outlive the call
};

/// What the viewer page shows: episodes of one team from one start on one map, side by side.
struct HtmlView {
  std::string title;                        ///< shown above the panels
  const map::GridMap* map = nullptr;        ///< the working map; not owned
  const seg::RegionGraph* graph = nullptr;  ///< its segments and region graph; not owned, optional
  Cell start;
  int num_agents = 1;
  std::vector<ViewEpisode> episodes;
};

/// Where the page draws a cell, so that tests (and screenshots) can find an agent: panel i of a
/// row of `columns` panels has its map's top-left corner at (kViewPadPx + (i % columns) *
/// (width * s + kViewGapPx), kViewHeaderPx + kViewPanelTitlePx) in CSS pixels for the panels of
/// the first row, where s is the scale in pixels per cell (URL parameter `s`). Later rows sit
/// below the first row's statistics and are not pinned down.
inline constexpr int kViewHeaderPx = 104;
inline constexpr int kViewPadPx = 16;
inline constexpr int kViewGapPx = 16;
inline constexpr int kViewPanelTitlePx = 26;

/// The viewer page (docs/viewer.md): one self-contained HTML file, with no network access and
/// no external scripts or styles, that animates each episode over time with play, pause, speed
/// and a time slider: the map, its segments and graph (toggles), each agent's path so far and
/// position, its current target, the detected area growing, and per-agent distance and team
/// coverage at the slider's time (in cells, the distance unit). Agent colours are agent_colour.
/// The URL fragment sets the view: `#t=120&s=6&cols=2&seg=1&graph=0&paths=1&targets=1&play=0`.
///
/// The data is inline: the map as run lengths, the segment labels as run lengths, the graph, each
/// agent's path as one letter per step (detail/view_encoding.hpp), per free cell the entry at
/// which it was first detected (base64), and the target spans of the decision log
/// (EpisodeTimeline). Throws ConfigError when there is no episode, the map is missing or empty,
/// a trace does not fit the map or the team (EpisodeTimeline's checks), or the graph's labels do
/// not cover the map.
std::string html_view(const HtmlView& view);

/// Writes html_view(view) to `path` atomically. Throws as html_view, InputError naming the path
/// when it cannot be written.
void write_html_view(const std::filesystem::path& path, const HtmlView& view);

}  // namespace magex::viz
