// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/sim/episode.hpp"

namespace magex::viz {

/// Options shared by the map pictures. Aggregate with defaults; `validate()` throws ConfigError.
struct RenderOptions {
  /// Pixels per map cell; 0 picks one so that the map (all panels together) fits a box of
  /// about 900 x 900 px (an integer scale when it is at least 2).
  double pixels_per_cell = 0.0;
  /// Title drawn above the picture; empty for none.
  std::string title;
  /// Draw the legend below the map.
  bool show_legend = true;
  /// Width of the agents' path lines, px; 0 picks one from the scale.
  double line_width_px = 0.0;
  /// Mark each agent's last cell with a dot in its colour.
  bool show_end_markers = true;
  /// render_segments: draw the region graph's edges.
  bool show_edges = true;
  /// render_segments: write each node's id beside its star when the graph has at most this many
  /// nodes (ids of a few hundred nodes only clutter the picture); 0 = never.
  int max_node_ids = 80;
  /// render_traces: panels per row (0 = all in one row).
  int panels_per_row = 0;

  /// Throws ConfigError for a negative scale, line width, panels_per_row or max_node_ids.
  void validate() const;
};

/// Where a rendered map panel lies in the image, so callers (and tests) can find a cell's pixel.
struct MapPanelLayout {
  double left_px = 0.0;  ///< image x of the left edge of cell column 0
  double top_px = 0.0;   ///< image y of the top edge of cell row 0
  double pixels_per_cell = 1.0;

  /// Image coordinates of the centre of cell c.
  double centre_x_px(Cell c) const { return left_px + (c.x + 0.5) * pixels_per_cell; }
  double centre_y_px(Cell c) const { return top_px + (c.y + 0.5) * pixels_per_cell; }
};

/// The layout of a rendered map picture.
struct MapImageLayout {
  int width_px = 0;
  int height_px = 0;
  std::vector<MapPanelLayout> panels;  ///< one per panel, in the order given
};

/// One panel of render_traces: a titled set of agents' traces (one planner, say).
struct TracePanel {
  std::string title;
  /// Cells entered, any order; grouped by agent and sorted by time when drawn. Not owned: must
  /// outlive the render call.
  std::span<const sim::TraceEntry> trace;
};

/// Renders an exploration episode as a PNG: walls dark, free cells light; with `first_detected`
/// (one time per row-major cell, +infinity = never detected, or empty for no shading) detected
/// cells are tinted from kDetectedEarlyColour (t = 0) to kDetectedLateColour (the last
/// detection) and free cells never detected are filled with kUndetectedColour. Each agent's path
/// is a polyline through the cell centres in agent_colour(agent); the start is a black ring;
/// a legend names the agents and the cell colours. The file is written atomically.
/// Throws ConfigError for bad options or data that does not fit the map (sizes, agent ids, cells
/// off the map), InputError naming `path` when it cannot be written.
MapImageLayout render_exploration(const std::filesystem::path& path, const map::GridMap& map,
                                  const std::vector<double>& first_detected,
                                  std::span<const sim::TraceEntry> trace, int num_agents,
                                  Cell start, const RenderOptions& options = {});

/// Renders several panels of agents' traces from one start over the same map, side by side
/// (the paper's Figure 4: one panel per planner), with one shared legend. Each panel is drawn
/// as in render_exploration without detection shading. Errors as render_exploration; no panels
/// is a ConfigError.
MapImageLayout render_traces(const std::filesystem::path& path, const map::GridMap& map,
                             std::span<const TracePanel> panels, int num_agents, Cell start,
                             const RenderOptions& options = {});

/// Renders a segmentation as a PNG, like the paper's Figure 3(d): every segment filled with a
/// colour from assign_segment_colours (adjacent segments differ), walls dark, free cells in no
/// segment grey, the region graph's edges as dark lines whose width and opacity grow with the
/// weight, each centre a black star with its id (see max_node_ids). Throws ConfigError when the
/// graph does not fit the map (label grid size, labels, edge ends or centres out of range, a
/// weight outside [0, 1]), InputError naming `path` when it cannot be written.
MapImageLayout render_segments(const std::filesystem::path& path, const map::GridMap& map,
                               const seg::RegionGraph& graph, const RenderOptions& options = {});

}  // namespace magex::viz
