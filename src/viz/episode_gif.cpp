// SPDX-License-Identifier: MIT
#include "magex/viz/episode_gif.hpp"

#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/viz/colour.hpp"
#include "magex/viz/episode_timeline.hpp"
#include "viz/detail/canvas.hpp"
#include "viz/detail/legend.hpp"

namespace magex::viz {
namespace {

using detail::Canvas;
using detail::Legend;
using detail::LegendItem;
using detail::LegendSymbol;

constexpr double kGifMarginPx = 12.0;
constexpr double kGifTitleFontPx = 15.0;
constexpr double kClockFontPx = 13.0;
constexpr double kTitleBandPx = 44.0;
constexpr double kLegendGapPx = 8.0;
constexpr double kAutoBoxPx = 480.0;
constexpr int kTransparent = 255;

std::uint32_t packed(Colour c) {
  return (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | std::uint32_t{c.b};
}

// One palette for all frames: the picture's own colours exactly, then a 6 x 6 x 6 cube for the
// blends that anti-aliasing makes. Index 255 is the transparent "unchanged" pixel.
class Palette {
 public:
  explicit Palette(int num_agents) {
    for (Colour c : {kBackgroundColour, kTextColour, kAxisColour, kWallColour, kFreeColour,
                     kDetectedEarlyColour, kStartColour}) {
      add(c);
    }
    for (int a = 0; a < std::min(num_agents, kNumAgentColours); ++a)
      add(agent_colour(a));
    for (int r = 0; r < 6; ++r) {
      for (int g = 0; g < 6; ++g) {
        for (int b = 0; b < 6; ++b) {
          add({static_cast<std::uint8_t>(51 * r), static_cast<std::uint8_t>(51 * g),
               static_cast<std::uint8_t>(51 * b)});
        }
      }
    }
  }

  std::uint8_t index(std::uint32_t rgb) {
    const auto it = cache_.find(rgb);
    if (it != cache_.end())
      return it->second;
    const int r = static_cast<int>(rgb >> 16 & 0xff);
    const int g = static_cast<int>(rgb >> 8 & 0xff);
    const int b = static_cast<int>(rgb & 0xff);
    std::size_t best = 0;
    int best_d = 1 << 30;
    for (std::size_t i = 0; i < colours_.size(); ++i) {
      const int dr = colours_[i].r - r;
      const int dg = colours_[i].g - g;
      const int db = colours_[i].b - b;
      const int d = dr * dr + dg * dg + db * db;
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    const auto out = static_cast<std::uint8_t>(best);
    cache_.emplace(rgb, out);
    return out;
  }

  std::array<GifColorType, 256> gif_colours() const {
    std::array<GifColorType, 256> out{};
    for (std::size_t i = 0; i < colours_.size(); ++i) {
      out[i] = {colours_[i].r, colours_[i].g, colours_[i].b};
    }
    return out;
  }

 private:
  void add(Colour c) {
    if (cache_.count(packed(c)) != 0)
      return;
    cache_.emplace(packed(c), static_cast<std::uint8_t>(colours_.size()));
    colours_.push_back(c);
  }

  std::vector<Colour> colours_;
  std::unordered_map<std::uint32_t, std::uint8_t> cache_;
};

int write_bytes(GifFileType* gif, const GifByteType* data, int length) {
  static_cast<std::string*>(gif->UserData)
      ->append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(length));
  return length;
}

struct GifCloser {
  void operator()(GifFileType* gif) const {
    int error = 0;
    EGifCloseFile(gif, &error);
  }
};

struct Frame {
  int width = 0;
  int height = 0;
  MapPanelLayout panel;
};

Frame frame_layout(const map::GridMap& map, double scale, const Legend& legend,
                   const std::string& title) {
  double content = std::max(map.width() * scale, legend.min_width_px());
  content = std::max(content, detail::measure_text_px(title, kGifTitleFontPx, true));
  content = std::max(
      content, detail::measure_text_px("t = 0000.0 cells   coverage 100.0 %   mean distance 0000.0",
                                       kClockFontPx));
  // A little wider than the map rather than a legend row for one item.
  const double widest = 1.25 * content;
  while (legend.height_px(content) > 2 * Legend::kRowHeightPx && content < widest)
    content += 8.0;
  Frame f;
  f.width = static_cast<int>(std::ceil(content + 2.0 * kGifMarginPx));
  f.panel.pixels_per_cell = scale;
  f.panel.left_px = std::round((f.width - map.width() * scale) / 2.0);
  f.panel.top_px = kGifMarginPx + kTitleBandPx;
  const double legend_top = f.panel.top_px + map.height() * scale + kLegendGapPx;
  f.height = static_cast<int>(std::ceil(legend_top + legend.height_px(content) + kGifMarginPx));
  detail::check_image_size(f.width, f.height, "GIF frame");
  return f;
}

void draw_frame(Canvas& canvas, const Frame& f, const map::GridMap& map,
                const sim::EpisodeResult& episode, const EpisodeTimeline& timeline, Cell start,
                double t, const std::string& title, const Legend& legend) {
  cairo_t* cr = canvas.cr();
  canvas.set_colour(kBackgroundColour);
  cairo_paint(cr);
  const MapPanelLayout& p = f.panel;
  const double s = p.pixels_per_cell;

  std::vector<Colour> colours(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!map.is_free(i)) {
      colours[i] = kWallColour;
    } else {
      const bool detected = !episode.first_detected.empty() && episode.first_detected[i] <= t;
      colours[i] = detected ? kDetectedEarlyColour : kFreeColour;
    }
  }
  canvas.paint_cells(p.left_px, p.top_px, s, map.width(), map.height(), colours);

  const auto x_of = [&p](double x) { return p.left_px + (x + 0.5) * p.pixels_per_cell; };
  const auto y_of = [&p](double y) { return p.top_px + (y + 0.5) * p.pixels_per_cell; };
  const int n = timeline.num_agents();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, std::clamp(0.5 * s, 1.5, 3.0));
  for (int a = 0; a < n; ++a) {
    const auto path = timeline.path(a);
    const std::size_t k = std::max<std::size_t>(1, timeline.entered_count(a, t));
    const AgentPose pose = timeline.pose(a, t);
    if (k < 2 && !pose.is_moving)
      continue;
    cairo_new_path(cr);
    for (std::size_t j = 0; j < k; ++j) {
      cairo_line_to(cr, x_of(path[j].cell.x), y_of(path[j].cell.y));
    }
    cairo_line_to(cr, x_of(pose.position.x), y_of(pose.position.y));
    canvas.set_colour(agent_colour(a));
    cairo_stroke(cr);
  }

  const double ring = std::clamp(0.9 * s + 1.0, 4.0, 9.0);
  cairo_new_path(cr);
  cairo_arc(cr, x_of(start.x), y_of(start.y), ring, 0.0, 2.0 * std::numbers::pi);
  canvas.set_colour(kStartColour);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);

  const double half = std::clamp(0.9 * s, 3.0, 7.0);
  for (int a = 0; a < n; ++a) {
    const auto target = timeline.target(a, t);
    if (!target)
      continue;
    cairo_rectangle(cr, x_of(target->x) - half, y_of(target->y) - half, 2 * half, 2 * half);
    canvas.set_colour(kBackgroundColour);
    cairo_set_line_width(cr, 3.5);
    cairo_stroke_preserve(cr);
    canvas.set_colour(agent_colour(a));
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }

  const double disc = std::clamp(0.9 * s + 1.0, 3.5, 7.0);
  double total = 0.0;
  for (int a = 0; a < n; ++a) {
    const AgentPose pose = timeline.pose(a, t);
    cairo_new_path(cr);
    cairo_arc(cr, x_of(pose.position.x), y_of(pose.position.y), disc, 0.0, 2.0 * std::numbers::pi);
    canvas.set_colour(agent_colour(a));
    cairo_fill_preserve(cr);
    canvas.set_colour(kBackgroundColour);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
    total += timeline.distance(a, t);
  }

  canvas.set_colour(kTextColour);
  canvas.set_font(kGifTitleFontPx, true);
  canvas.text(title, f.width / 2.0, kGifMarginPx + 13.0, 0.5);
  char clock[128];
  std::snprintf(clock, sizeof clock, "t = %.1f cells   coverage %.1f %%   mean distance %.1f", t,
                100.0 * timeline.coverage(t), total / n);
  canvas.set_font(kClockFontPx);
  canvas.text(clock, f.width / 2.0, kGifMarginPx + 33.0, 0.5);
  legend.draw(canvas, kGifMarginPx, p.top_px + map.height() * s + kLegendGapPx,
              f.width - 2.0 * kGifMarginPx);
}

}  // namespace

void GifOptions::validate() const {
  if (!(pixels_per_cell >= 0.0) || !std::isfinite(pixels_per_cell)) {
    throw ConfigError("pixels_per_cell", format_number(pixels_per_cell),
                      "must be > 0, or 0 to choose automatically");
  }
  if (frames < 2 || frames > 10000) {
    throw ConfigError("frames", std::to_string(frames), "must be in [2, 10000]");
  }
  if (frame_delay_cs < 2 || frame_delay_cs > 100) {
    throw ConfigError("frame_delay_cs", std::to_string(frame_delay_cs), "must be in [2, 100]");
  }
  if (final_delay_cs < 2 || final_delay_cs > 6000) {
    throw ConfigError("final_delay_cs", std::to_string(final_delay_cs), "must be in [2, 6000]");
  }
}

GifInfo write_episode_gif(const std::filesystem::path& path, const map::GridMap& map,
                          const sim::EpisodeResult& episode, int num_agents, Cell start,
                          const GifOptions& options) {
  options.validate();
  if (map.empty())
    throw ConfigError("map is empty (0 cells): nothing to animate");
  if (!map.in_bounds(start)) {
    throw ConfigError("start", "(" + std::to_string(start.x) + ", " + std::to_string(start.y) + ")",
                      "must be on the " + std::to_string(map.width()) + " x " +
                          std::to_string(map.height()) + " map");
  }
  const EpisodeTimeline timeline(map, episode, num_agents);
  double scale = options.pixels_per_cell;
  if (scale == 0.0) {
    scale =
        std::max(1.0, std::floor(std::min(kAutoBoxPx / map.width(), kAutoBoxPx / map.height())));
  }

  std::vector<LegendItem> items;
  for (int a = 0; a < num_agents; ++a) {
    items.push_back({LegendSymbol::kDisc, agent_colour(a), "agent " + std::to_string(a)});
  }
  items.push_back({LegendSymbol::kSquare, kTextColour, "target"});
  items.push_back({LegendSymbol::kRing, kStartColour, "start"});
  items.push_back({LegendSymbol::kSwatch, kDetectedEarlyColour, "detected"});
  items.push_back({LegendSymbol::kSwatch, kFreeColour, "not yet"});
  items.push_back({LegendSymbol::kSwatch, kWallColour, "wall"});
  const Legend legend(items);
  const Frame f = frame_layout(map, scale, legend, options.title);

  Palette palette(num_agents);
  const auto gif_colours = palette.gif_colours();
  std::unique_ptr<ColorMapObject, void (*)(ColorMapObject*)> colour_map(
      GifMakeMapObject(256, gif_colours.data()), GifFreeMapObject);
  std::string bytes;
  int error = 0;
  std::unique_ptr<GifFileType, GifCloser> gif(EGifOpen(&bytes, write_bytes, &error));
  const auto check = [&](int status, const char* what) {
    if (status == GIF_ERROR || gif == nullptr || colour_map == nullptr) {
      const int code = gif != nullptr ? gif->Error : error;
      throw InputError(path.string(),
                       std::string("cannot encode GIF (") + what + "): " + GifErrorString(code));
    }
  };
  check(gif != nullptr ? GIF_OK : GIF_ERROR, "open");
  EGifSetGifVersion(gif.get(), true);
  check(EGifPutScreenDesc(gif.get(), f.width, f.height, 8, 0, colour_map.get()), "screen");
  // The Netscape 2.0 application extension: loop forever.
  check(EGifPutExtensionLeader(gif.get(), APPLICATION_EXT_FUNC_CODE), "loop");
  check(EGifPutExtensionBlock(gif.get(), 11, "NETSCAPE2.0"), "loop");
  const unsigned char loop[3] = {1, 0, 0};
  check(EGifPutExtensionBlock(gif.get(), 3, loop), "loop");
  check(EGifPutExtensionTrailer(gif.get()), "loop");

  Canvas canvas(f.width, f.height);
  const std::size_t pixels = static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
  std::vector<std::uint8_t> previous;
  std::vector<std::uint8_t> current(pixels);
  std::vector<GifPixelType> line(static_cast<std::size_t>(f.width));
  const double end = timeline.end_time();
  for (int k = 0; k < options.frames; ++k) {
    const double t = k + 1 == options.frames ? end : end * k / (options.frames - 1);
    draw_frame(canvas, f, map, episode, timeline, start, t, options.title, legend);
    const std::vector<std::uint32_t> rgb = canvas.rgb_pixels();
    for (std::size_t i = 0; i < pixels; ++i)
      current[i] = palette.index(rgb[i]);

    // The rectangle that changed since the last frame (all of the first frame).
    int x0 = 0;
    int y0 = 0;
    int x1 = f.width - 1;
    int y1 = f.height - 1;
    if (!previous.empty()) {
      x0 = f.width;
      y0 = f.height;
      x1 = -1;
      y1 = -1;
      for (int y = 0; y < f.height; ++y) {
        for (int x = 0; x < f.width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(f.width) +
                                static_cast<std::size_t>(x);
          if (current[i] == previous[i])
            continue;
          x0 = std::min(x0, x);
          y0 = std::min(y0, y);
          x1 = std::max(x1, x);
          y1 = std::max(y1, y);
        }
      }
      if (x1 < 0)
        x0 = y0 = x1 = y1 = 0;  // nothing changed: one transparent pixel
    }
    GraphicsControlBlock gcb;
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = k + 1 == options.frames ? options.final_delay_cs : options.frame_delay_cs;
    gcb.TransparentColor = previous.empty() ? NO_TRANSPARENT_COLOR : kTransparent;
    GifByteType extension[4];
    const std::size_t length = EGifGCBToExtension(&gcb, extension);
    check(EGifPutExtension(gif.get(), GRAPHICS_EXT_FUNC_CODE, static_cast<int>(length), extension),
          "frame control");
    const int w = x1 - x0 + 1;
    check(EGifPutImageDesc(gif.get(), x0, y0, w, y1 - y0 + 1, false, nullptr), "frame");
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(f.width) +
                              static_cast<std::size_t>(x);
        line[static_cast<std::size_t>(x - x0)] =
            !previous.empty() && current[i] == previous[i] ? kTransparent : current[i];
      }
      check(EGifPutLine(gif.get(), line.data(), w), "pixels");
    }
    previous = current;
  }
  GifFileType* raw = gif.release();
  if (EGifCloseFile(raw, &error) == GIF_ERROR) {
    throw InputError(path.string(), std::string("cannot encode GIF: ") + GifErrorString(error));
  }
  write_file_atomic(path, bytes);
  GifInfo info;
  info.width_px = f.width;
  info.height_px = f.height;
  info.frames = options.frames;
  info.bytes = bytes.size();
  info.panel = f.panel;
  return info;
}

}  // namespace magex::viz
