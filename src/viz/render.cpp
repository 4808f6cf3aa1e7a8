// SPDX-License-Identifier: MIT
#include "magex/viz/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "magex/core/error.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/segment_colours.hpp"
#include "viz/detail/canvas.hpp"
#include "viz/detail/legend.hpp"

namespace magex::viz {
namespace {

using detail::Canvas;
using detail::Legend;
using detail::LegendItem;
using detail::LegendSymbol;

constexpr double kMarginPx = 20.0;
constexpr double kTitleFontPx = 20.0;
constexpr double kTitleBandPx = 34.0;
constexpr double kPanelTitleFontPx = 16.0;
constexpr double kPanelTitleBandPx = 26.0;
constexpr double kPanelGapPx = 24.0;
constexpr double kLegendGapPx = 12.0;
constexpr double kMinContentWidthPx = 420.0;
constexpr double kAutoBoxPx = 900.0;
constexpr double kMaxAutoScale = 48.0;
// Region graph edges: thin and translucent, so that a dense graph (hundreds of edges) does not
// hide the segments; the strongest edges stand out.
constexpr double kEdgeWidthPx = 0.6;
constexpr double kEdgeWidthPerWeightPx = 1.9;
constexpr double kEdgeAlpha = 0.2;
constexpr double kEdgeAlphaPerWeight = 0.55;

std::string cell_text(Cell c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

Colour mix(Colour a, Colour b, double f) {
  auto channel = [f](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * f));
  };
  return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

// The picture's geometry: title band, a grid of equally sized map panels, legend below.
struct Layout {
  MapImageLayout image;
  double scale = 1.0;
  double panel_width_px = 0.0;
  double panel_height_px = 0.0;
  double legend_top_px = 0.0;
  double content_left_px = 0.0;
  double content_width_px = 0.0;
  std::vector<double> panel_title_y_px;  // baseline of each panel's title
};

Layout make_layout(const map::GridMap& map, int num_panels, bool has_panel_titles,
                   const std::string& title, const Legend& legend, const RenderOptions& options) {
  const int cols = options.panels_per_row == 0 ? num_panels
                                               : std::min(options.panels_per_row, num_panels);
  const int rows = (num_panels + cols - 1) / cols;
  Layout out;
  double s = options.pixels_per_cell;
  if (s == 0.0) {
    // Fit the whole grid of panels, without gaps, in the box; integer scales keep cells crisp.
    s = std::min(kAutoBoxPx / (cols * map.width()), kAutoBoxPx / (rows * map.height()));
    s = std::min(s, kMaxAutoScale);
    if (s >= 2.0) s = std::floor(s);
  }
  out.scale = s;
  out.panel_width_px = map.width() * s;
  out.panel_height_px = map.height() * s;
  const double panels_width = cols * out.panel_width_px + (cols - 1) * kPanelGapPx;
  double content = std::max(panels_width, kMinContentWidthPx);
  content = std::max(content, legend.min_width_px());
  if (!title.empty()) {
    content = std::max(content, detail::measure_text_px(title, kTitleFontPx, true));
  }
  const double width = std::ceil(content + 2.0 * kMarginPx);
  out.content_left_px = kMarginPx;
  out.content_width_px = width - 2.0 * kMarginPx;

  double y = kMarginPx + (title.empty() ? 0.0 : kTitleBandPx);
  const double panels_left = std::round(kMarginPx + (out.content_width_px - panels_width) / 2.0);
  for (int r = 0; r < rows; ++r) {
    if (has_panel_titles) y += kPanelTitleBandPx;
    for (int c = 0; c < cols && r * cols + c < num_panels; ++c) {
      MapPanelLayout p;
      p.left_px = panels_left + c * (out.panel_width_px + kPanelGapPx);
      p.top_px = y;
      p.pixels_per_cell = s;
      out.image.panels.push_back(p);
      out.panel_title_y_px.push_back(y - 8.0);
    }
    y += out.panel_height_px + (r + 1 < rows ? kPanelGapPx : 0.0);
  }
  out.legend_top_px = y + kLegendGapPx;
  const double legend_h = legend.height_px(out.content_width_px);
  const double height = std::ceil(y + (legend.empty() ? 0.0 : kLegendGapPx + legend_h) + kMarginPx);
  out.image.width_px = static_cast<int>(width);
  out.image.height_px = static_cast<int>(height);
  detail::check_image_size(out.image.width_px, out.image.height_px, "map picture");
  return out;
}

std::vector<Colour> occupancy_colours(const map::GridMap& map) {
  std::vector<Colour> colours(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    colours[i] = map.is_free(i) ? kFreeColour : kWallColour;
  }
  return colours;
}

void check_map(const map::GridMap& map) {
  if (map.empty()) throw ConfigError("map is empty (0 cells): nothing to render");
}

void check_trace(const map::GridMap& map, std::span<const sim::TraceEntry> trace, int num_agents,
                 const std::string& where) {
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const sim::TraceEntry& e = trace[i];
    const std::string at = where + "trace entry " + std::to_string(i) + ": ";
    if (e.agent < 0 || e.agent >= num_agents) {
      throw ConfigError(at + "agent " + std::to_string(e.agent) + " is outside [0, " +
                        std::to_string(num_agents) + ") (num_agents)");
    }
    if (!map.in_bounds(e.cell)) {
      throw ConfigError(at + "cell " + cell_text(e.cell) + " is off the " +
                        std::to_string(map.width()) + " x " + std::to_string(map.height()) +
                        " map");
    }
    if (!std::isfinite(e.t)) throw ConfigError(at + "time is not finite");
  }
}

void check_agents_and_start(const map::GridMap& map, int num_agents, Cell start) {
  if (num_agents < 0) {
    throw ConfigError("num_agents", std::to_string(num_agents), "must be >= 0");
  }
  if (!map.in_bounds(start)) {
    throw ConfigError("start", cell_text(start),
                      "must be on the " + std::to_string(map.width()) + " x " +
                          std::to_string(map.height()) + " map");
  }
}

double path_width_px(double scale, const RenderOptions& options) {
  if (options.line_width_px > 0.0) return options.line_width_px;
  return std::clamp(0.3 * scale, 1.5, 5.0);
}

void draw_traces(Canvas& canvas, const MapPanelLayout& panel,
                 std::span<const sim::TraceEntry> trace, int num_agents, double line_width,
                 bool show_end_markers) {
  std::vector<std::vector<const sim::TraceEntry*>> paths(static_cast<std::size_t>(num_agents));
  for (const sim::TraceEntry& e : trace) paths[static_cast<std::size_t>(e.agent)].push_back(&e);
  cairo_t* cr = canvas.cr();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, line_width);
  for (int a = 0; a < num_agents; ++a) {
    auto& path = paths[static_cast<std::size_t>(a)];
    std::stable_sort(path.begin(), path.end(),
                     [](const auto* l, const auto* r) { return l->t < r->t; });
    if (path.size() < 2) continue;
    cairo_new_path(cr);
    for (const sim::TraceEntry* e : path) {
      cairo_line_to(cr, panel.centre_x_px(e->cell), panel.centre_y_px(e->cell));
    }
    canvas.set_colour(agent_colour(a));
    cairo_stroke(cr);
  }
  if (!show_end_markers) return;
  const double r = std::max(3.0, 0.9 * line_width + 1.5);
  for (int a = 0; a < num_agents; ++a) {
    const auto& path = paths[static_cast<std::size_t>(a)];
    if (path.size() < 2) continue;
    const Cell end = path.back()->cell;
    cairo_new_path(cr);
    cairo_arc(cr, panel.centre_x_px(end), panel.centre_y_px(end), r, 0.0, 2.0 * std::numbers::pi);
    canvas.set_colour(agent_colour(a));
    cairo_fill_preserve(cr);
    canvas.set_colour(kBackgroundColour);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
  }
}

double start_radius_px(double scale) { return std::clamp(0.45 * scale, 6.0, 12.0); }

void draw_start(Canvas& canvas, const MapPanelLayout& panel, Cell start) {
  cairo_t* cr = canvas.cr();
  const double r = start_radius_px(panel.pixels_per_cell);
  cairo_new_path(cr);
  cairo_arc(cr, panel.centre_x_px(start), panel.centre_y_px(start), r, 0.0,
            2.0 * std::numbers::pi);
  canvas.set_colour(kBackgroundColour);
  cairo_fill_preserve(cr);
  canvas.set_colour(kStartColour);
  cairo_set_line_width(cr, std::max(2.0, 0.35 * r));
  cairo_stroke(cr);
}

void draw_title(Canvas& canvas, const Layout& layout, const std::string& title) {
  if (title.empty()) return;
  canvas.set_font(kTitleFontPx, true);
  canvas.set_colour(kTextColour);
  canvas.text(title, layout.content_left_px + layout.content_width_px / 2.0,
              kMarginPx + kTitleFontPx * 0.8, 0.5);
}

std::vector<LegendItem> agent_legend(int num_agents) {
  std::vector<LegendItem> items;
  for (int a = 0; a < num_agents; ++a) {
    items.push_back({LegendSymbol::kLine, agent_colour(a), "agent " + std::to_string(a)});
  }
  items.push_back({LegendSymbol::kRing, kStartColour, "start"});
  return items;
}

// Shared by render_exploration and render_traces: panels of map + traces + start.
MapImageLayout render_trace_panels(const std::filesystem::path& path, const map::GridMap& map,
                                   const std::vector<Colour>& cell_colours,
                                   std::span<const TracePanel> panels, int num_agents,
                                   Cell start, const std::vector<LegendItem>& extra_legend,
                                   const RenderOptions& options) {
  std::vector<LegendItem> items = agent_legend(num_agents);
  items.insert(items.end(), extra_legend.begin(), extra_legend.end());
  const Legend legend(options.show_legend ? items : std::vector<LegendItem>{});
  const bool has_panel_titles = std::any_of(panels.begin(), panels.end(),
                                            [](const TracePanel& p) { return !p.title.empty(); });
  const Layout layout = make_layout(map, static_cast<int>(panels.size()), has_panel_titles,
                                    options.title, legend, options);
  Canvas canvas(layout.image.width_px, layout.image.height_px);
  draw_title(canvas, layout, options.title);
  const double line_width = path_width_px(layout.scale, options);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const MapPanelLayout& panel = layout.image.panels[i];
    canvas.paint_cells(panel.left_px, panel.top_px, panel.pixels_per_cell, map.width(),
                       map.height(), cell_colours);
    draw_traces(canvas, panel, panels[i].trace, num_agents, line_width, options.show_end_markers);
    draw_start(canvas, panel, start);
    if (!panels[i].title.empty()) {
      canvas.set_font(kPanelTitleFontPx);
      canvas.set_colour(kTextColour);
      canvas.text(panels[i].title, panel.left_px + layout.panel_width_px / 2.0,
                  layout.panel_title_y_px[i], 0.5);
    }
  }
  legend.draw(canvas, layout.content_left_px, layout.legend_top_px, layout.content_width_px);
  canvas.write_png(path);
  return layout.image;
}

}  // namespace

void RenderOptions::validate() const {
  if (!(pixels_per_cell >= 0.0) || !std::isfinite(pixels_per_cell)) {
    throw ConfigError("pixels_per_cell", std::to_string(pixels_per_cell),
                      "must be > 0, or 0 to choose automatically");
  }
  if (!(line_width_px >= 0.0) || !std::isfinite(line_width_px)) {
    throw ConfigError("line_width_px", std::to_string(line_width_px),
                      "must be > 0, or 0 to choose automatically");
  }
  if (max_node_ids < 0) {
    throw ConfigError("max_node_ids", std::to_string(max_node_ids), "must be >= 0");
  }
  if (panels_per_row < 0) {
    throw ConfigError("panels_per_row", std::to_string(panels_per_row),
                      "must be >= 1, or 0 for one row");
  }
}

MapImageLayout render_exploration(const std::filesystem::path& path, const map::GridMap& map,
                                  const std::vector<double>& first_detected,
                                  std::span<const sim::TraceEntry> trace, int num_agents,
                                  Cell start, const RenderOptions& options) {
  options.validate();
  check_map(map);
  check_agents_and_start(map, num_agents, start);
  check_trace(map, trace, num_agents, "");
  if (!first_detected.empty() && first_detected.size() != map.size()) {
    throw ConfigError("first_detected has " + std::to_string(first_detected.size()) +
                      " entries, expected one per map cell (" + std::to_string(map.width()) +
                      " x " + std::to_string(map.height()) + " = " + std::to_string(map.size()) +
                      ") or none");
  }
  std::vector<Colour> colours = occupancy_colours(map);
  std::vector<LegendItem> extra = {{LegendSymbol::kSwatch, kWallColour, "wall"}};
  if (first_detected.empty()) {
    extra.push_back({LegendSymbol::kSwatch, kFreeColour, "free"});
  } else {
    double t_last = 0.0;
    bool any_undetected = false;
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (!map.is_free(i)) continue;
      const double t = first_detected[i];
      if (std::isnan(t)) throw ConfigError("first_detected[" + std::to_string(i) + "] is NaN");
      if (std::isfinite(t)) {
        t_last = std::max(t_last, t);
      } else {
        any_undetected = true;
      }
    }
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (!map.is_free(i)) continue;
      const double t = first_detected[i];
      if (!std::isfinite(t)) {
        colours[i] = kUndetectedColour;
      } else {
        const double f = t_last > 0.0 ? std::clamp(t / t_last, 0.0, 1.0) : 0.0;
        colours[i] = mix(kDetectedEarlyColour, kDetectedLateColour, f);
      }
    }
    extra.push_back({LegendSymbol::kSwatch, kDetectedEarlyColour, "detected early"});
    extra.push_back({LegendSymbol::kSwatch, kDetectedLateColour, "detected late"});
    if (any_undetected) {
      extra.push_back({LegendSymbol::kSwatch, kUndetectedColour, "never detected"});
    }
  }
  const TracePanel panel{"", trace};
  return render_trace_panels(path, map, colours, std::span<const TracePanel>(&panel, 1),
                             num_agents, start, extra, options);
}

MapImageLayout render_traces(const std::filesystem::path& path, const map::GridMap& map,
                             std::span<const TracePanel> panels, int num_agents, Cell start,
                             const RenderOptions& options) {
  options.validate();
  check_map(map);
  check_agents_and_start(map, num_agents, start);
  if (panels.empty()) throw ConfigError("render_traces: no panels to draw");
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const std::string name =
        panels[i].title.empty() ? std::to_string(i) : "'" + panels[i].title + "'";
    check_trace(map, panels[i].trace, num_agents, "panel " + name + ": ");
  }
  const std::vector<LegendItem> extra = {{LegendSymbol::kSwatch, kWallColour, "wall"},
                                         {LegendSymbol::kSwatch, kFreeColour, "free"}};
  return render_trace_panels(path, map, occupancy_colours(map), panels, num_agents, start, extra,
                             options);
}

MapImageLayout render_segments(const std::filesystem::path& path, const map::GridMap& map,
                               const seg::RegionGraph& graph, const RenderOptions& options) {
  options.validate();
  check_map(map);
  if (graph.width != map.width() || graph.height != map.height() ||
      graph.labels.size() != map.size()) {
    throw ConfigError("region graph is for a " + std::to_string(graph.width) + " x " +
                      std::to_string(graph.height) + " map with " +
                      std::to_string(graph.labels.size()) + " labels, but the map is " +
                      std::to_string(map.width()) + " x " + std::to_string(map.height()));
  }
  const int n = graph.num_nodes();
  for (std::size_t i = 0; i < graph.labels.size(); ++i) {
    if (graph.labels[i] < -1 || graph.labels[i] >= n) {
      throw ConfigError("region graph label " + std::to_string(graph.labels[i]) + " at cell " +
                        cell_text(map.cell(i)) + " is not -1 or a node id in [0, " +
                        std::to_string(n) + ")");
    }
  }
  for (const seg::RegionNode& node : graph.nodes) {
    if (!map.in_bounds(node.centre)) {
      throw ConfigError("region graph node " + std::to_string(node.id) + ": centre " +
                        cell_text(node.centre) + " is off the map");
    }
  }
  for (const seg::RegionEdge& e : graph.edges) {
    if (e.source < 0 || e.source >= n || e.target < 0 || e.target >= n) {
      throw ConfigError("region graph edge " + std::to_string(e.source) + "-" +
                        std::to_string(e.target) + " names a node outside [0, " +
                        std::to_string(n) + ")");
    }
    if (!(e.weight >= 0.0 && e.weight <= 1.0)) {
      throw ConfigError("region graph edge " + std::to_string(e.source) + "-" +
                        std::to_string(e.target) + " has weight " + std::to_string(e.weight) +
                        ", expected a value in [0, 1]");
    }
  }

  const std::vector<int> palette = assign_segment_colours(graph);
  std::vector<Colour> colours = occupancy_colours(map);
  bool any_unlabelled = false;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!map.is_free(i)) continue;
    const int label = graph.labels[i];
    if (label < 0) {
      colours[i] = kUnlabelledColour;
      any_unlabelled = true;
    } else {
      colours[i] = segment_colour(palette[static_cast<std::size_t>(label)]);
    }
  }

  std::vector<LegendItem> items = {
      {LegendSymbol::kStar, kStarColour, "segment centre (" + std::to_string(n) + " segments)"}};
  if (options.show_edges) {
    items.push_back({LegendSymbol::kLine, kEdgeColour,
                     "edge, wider = larger weight (" + std::to_string(graph.edges.size()) + ")"});
  }
  items.push_back({LegendSymbol::kSwatch, kWallColour, "wall"});
  if (any_unlabelled) items.push_back({LegendSymbol::kSwatch, kUnlabelledColour, "no segment"});
  const Legend legend(options.show_legend ? items : std::vector<LegendItem>{});
  const Layout layout = make_layout(map, 1, false, options.title, legend, options);
  const MapPanelLayout& panel = layout.image.panels.front();
  Canvas canvas(layout.image.width_px, layout.image.height_px);
  cairo_t* cr = canvas.cr();
  draw_title(canvas, layout, options.title);
  canvas.paint_cells(panel.left_px, panel.top_px, panel.pixels_per_cell, map.width(), map.height(),
                     colours);

  if (options.show_edges) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (const seg::RegionEdge& e : graph.edges) {
      const Cell a = graph.nodes[static_cast<std::size_t>(e.source)].centre;
      const Cell b = graph.nodes[static_cast<std::size_t>(e.target)].centre;
      cairo_new_path(cr);
      cairo_move_to(cr, panel.centre_x_px(a), panel.centre_y_px(a));
      cairo_line_to(cr, panel.centre_x_px(b), panel.centre_y_px(b));
      cairo_set_line_width(cr, kEdgeWidthPx + kEdgeWidthPerWeightPx * e.weight);
      canvas.set_colour(kEdgeColour, kEdgeAlpha + kEdgeAlphaPerWeight * e.weight);
      cairo_stroke(cr);
    }
  }
  const double star_r = std::clamp(1.1 * layout.scale, 7.0, 16.0);
  for (const seg::RegionNode& node : graph.nodes) {
    canvas.star_path(panel.centre_x_px(node.centre), panel.centre_y_px(node.centre), star_r);
    canvas.set_colour(kStarColour);
    cairo_fill_preserve(cr);
    canvas.set_colour(kBackgroundColour);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
  }
  if (n <= options.max_node_ids) {
    const double font = std::clamp(0.9 * layout.scale + 2.0, 11.0, 15.0);
    canvas.set_font(font, true);
    for (const seg::RegionNode& node : graph.nodes) {
      const std::string id = std::to_string(node.id);
      // A white halo keeps the id readable over any segment colour, edge or wall.
      cairo_new_path(cr);
      cairo_move_to(cr, panel.centre_x_px(node.centre) + 0.8 * star_r,
                    panel.centre_y_px(node.centre) - 0.6 * star_r);
      cairo_text_path(cr, id.c_str());
      canvas.set_colour(kBackgroundColour);
      cairo_set_line_width(cr, 3.0);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      cairo_stroke_preserve(cr);
      canvas.set_colour(kTextColour);
      cairo_fill(cr);
    }
  }
  legend.draw(canvas, layout.content_left_px, layout.legend_top_px, layout.content_width_px);
  canvas.write_png(path);
  return layout.image;
}

}  // namespace magex::viz
