// SPDX-License-Identifier: MIT
#pragma once

#include <cairo.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "magex/viz/colour.hpp"

namespace magex::viz::detail {

/// An RGB image surface with its drawing context, white-filled, plus the few drawing helpers
/// the pictures share. Owns both cairo objects. Not thread-safe; one per picture.
class Canvas {
 public:
  Canvas(int width_px, int height_px);
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  ~Canvas();

  cairo_t* cr() { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }

  void set_colour(Colour c, double alpha = 1.0);
  /// Sets the sans-serif face at `size_px`, bold or not.
  void set_font(double size_px, bool bold = false);
  /// Width of `text` in the current font, px.
  double text_width(const std::string& text);
  /// Draws `text` with its baseline at y; `align` 0 = left edge at x, 0.5 centred, 1 right edge.
  void text(const std::string& text, double x, double y, double align = 0.0);
  /// Draws `text` rotated by -90 degrees (reading upwards), centred vertically on y, with its
  /// top edge at x (the baseline is to the right of x).
  void text_vertical(const std::string& text, double x, double y);
  /// Path of a five-pointed star centred at (x, y) with outer radius r (inner 0.45 r).
  void star_path(double x, double y, double r);

  /// Paints one colour per map cell (row-major, width x height) as a nearest-neighbour scaled
  /// bitmap with its top-left corner at (left_px, top_px), and a thin frame around it.
  void paint_cells(double left_px, double top_px, double pixels_per_cell, int width, int height,
                   const std::vector<Colour>& colours);

  /// The image as drawn so far, 0xRRGGBB per pixel, row-major.
  std::vector<std::uint32_t> rgb_pixels();

  /// Encodes the image as PNG and writes it atomically to `path`. Throws InputError naming it.
  void write_png(const std::filesystem::path& path);

 private:
  int width_;
  int height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// Throws ConfigError unless 1 <= width, height <= kMaxImageSidePx.
void check_image_size(int width_px, int height_px, const std::string& what);

/// The largest image side the pictures accept, px.
inline constexpr int kMaxImageSidePx = 16000;

}  // namespace magex::viz::detail
