// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/episode.hpp"
#include "magex/viz/render.hpp"

namespace magex::viz {

/// Options of an animated GIF of one episode. Aggregate with defaults; `validate()` throws
/// ConfigError naming the field.
struct GifOptions {
  /// Pixels per map cell; 0 picks the largest integer scale (at least 1) at which the map is at
  /// most 480 px wide and 480 px high, a size that suits a README.
  double pixels_per_cell = 0.0;
  /// Frames, evenly spaced in time from t = 0 to the end of the episode, >= 2.
  int frames = 100;
  /// Time each frame is shown, hundredths of a second, in [2, 100].
  int frame_delay_cs = 6;
  /// Time the last frame is shown before the animation loops, hundredths of a second, >= 2.
  int final_delay_cs = 300;
  /// First title line (map, planner, team); the second line is the time and coverage.
  std::string title;
  void validate() const;
};

/// What write_episode_gif wrote.
struct GifInfo {
  int width_px = 0;
  int height_px = 0;
  int frames = 0;
  std::uintmax_t bytes = 0;
  MapPanelLayout panel;  ///< where the map lies in every frame
};

/// Writes an animated GIF (GIF89a, looping) of one episode: each frame shows the map with the
/// area detected so far shaded, each agent's path so far, its current target (a square) and its
/// position (a disc in agent_colour) at the frame's time, following EpisodeTimeline, with the
/// time (in cells) and the team's coverage in the title and a legend below. Frames are drawn
/// with cairo and share one palette (the picture colours exactly, plus a 6 x 6 x 6 colour cube
/// for anti-aliased edges); after the first, each frame stores only the rectangle that changed,
/// unchanged pixels transparent, so the file stays small. Written atomically. Throws
/// ConfigError for bad options or an episode that does not fit the map (EpisodeTimeline),
/// InputError naming `path` when it cannot be written.
GifInfo write_episode_gif(const std::filesystem::path& path, const map::GridMap& map,
                          const sim::EpisodeResult& episode, int num_agents, Cell start,
                          const GifOptions& options = {});

}  // namespace magex::viz
