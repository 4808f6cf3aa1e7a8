// SPDX-License-Identifier: MIT
#include "viz/detail/canvas.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"

namespace magex::viz::detail {
namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void check_image_size(int width_px, int height_px, const std::string& what) {
  if (width_px < 1 || height_px < 1 || width_px > kMaxImageSidePx ||
      height_px > kMaxImageSidePx) {
    throw ConfigError(what + " would be " + std::to_string(width_px) + " x " +
                      std::to_string(height_px) + " px; each side must be in [1, " +
                      std::to_string(kMaxImageSidePx) + "] (lower pixels_per_cell)");
  }
}

Canvas::Canvas(int width_px, int height_px) : width_(width_px), height_(height_px) {
  check_image_size(width_px, height_px, "image");
  // RGB24 rather than ARGB32: pictures are opaque, and viewers then never show a checkerboard.
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px);
  MAGEX_CHECK(cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS);
  cr_ = cairo_create(surface_);
  MAGEX_CHECK(cairo_status(cr_) == CAIRO_STATUS_SUCCESS);
  set_colour(kBackgroundColour);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::set_colour(Colour c, double alpha) {
  cairo_set_source_rgba(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

void Canvas::set_font(double size_px, bool bold) {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size_px);
}

double Canvas::text_width(const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, text.c_str(), &extents);
  return extents.x_advance;
}

void Canvas::text(const std::string& text, double x, double y, double align) {
  const double w = text_width(text);
  cairo_move_to(cr_, x - align * w, y);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
}

void Canvas::text_vertical(const std::string& text, double x, double y) {
  cairo_font_extents_t font;
  cairo_font_extents(cr_, &font);
  const double w = text_width(text);
  cairo_save(cr_);
  cairo_translate(cr_, x + font.ascent, y + w / 2.0);
  cairo_rotate(cr_, -std::numbers::pi / 2.0);
  cairo_move_to(cr_, 0.0, 0.0);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
  cairo_restore(cr_);
}

void Canvas::star_path(double x, double y, double r) {
  cairo_new_path(cr_);
  for (int k = 0; k < 10; ++k) {
    const double radius = (k % 2 == 0) ? r : 0.45 * r;
    const double angle = -std::numbers::pi / 2.0 + k * std::numbers::pi / 5.0;
    const double px = x + radius * std::cos(angle);
    const double py = y + radius * std::sin(angle);
    if (k == 0) {
      cairo_move_to(cr_, px, py);
    } else {
      cairo_line_to(cr_, px, py);
    }
  }
  cairo_close_path(cr_);
}

// One fill for the whole map instead of one rectangle per cell, crisp at any scale.
void Canvas::paint_cells(double left_px, double top_px, double pixels_per_cell, int width,
                         int height, const std::vector<Colour>& colours) {
  MAGEX_CHECK(colours.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  cairo_surface_t* cells = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_surface_flush(cells);
  unsigned char* data = cairo_image_surface_get_data(cells);
  const int stride = cairo_image_surface_get_stride(cells);
  for (int y = 0; y < height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const Colour c = colours[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(x)];
      row[x] = (0xffu << 24) | (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b;
    }
  }
  cairo_surface_mark_dirty(cells);
  cairo_save(cr_);
  cairo_rectangle(cr_, left_px, top_px, width * pixels_per_cell, height * pixels_per_cell);
  cairo_clip(cr_);
  cairo_translate(cr_, left_px, top_px);
  cairo_scale(cr_, pixels_per_cell, pixels_per_cell);
  cairo_set_source_surface(cr_, cells, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
  cairo_paint(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(cells);

  // A thin frame, so free cells on the map's border do not melt into the white background.
  set_colour(kAxisColour);
  cairo_set_line_width(cr_, 1.0);
  cairo_rectangle(cr_, left_px - 0.5, top_px - 0.5, width * pixels_per_cell + 1.0,
                  height * pixels_per_cell + 1.0);
  cairo_stroke(cr_);
}

std::vector<std::uint32_t> Canvas::rgb_pixels() {
  cairo_surface_flush(surface_);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  const int stride = cairo_image_surface_get_stride(surface_);
  std::vector<std::uint32_t> out(static_cast<std::size_t>(width_) *
                                 static_cast<std::size_t>(height_));
  for (int y = 0; y < height_; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
          static_cast<std::size_t>(x)] = row[x] & 0xffffffu;
    }
  }
  return out;
}

void Canvas::write_png(const std::filesystem::path& path) {
  cairo_surface_flush(surface_);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface_, append_bytes, &bytes);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw InputError(path.string(),
                     std::string("cannot encode PNG: ") + cairo_status_to_string(status));
  }
  write_file_atomic(path, bytes);
}

}  // namespace magex::viz::detail
