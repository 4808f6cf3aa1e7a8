// SPDX-License-Identifier: MIT
#pragma once

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>

#include "magex/viz/colour.hpp"

namespace magex::viz::testing {

/// A PNG read back through cairo, for checking pixel colours in tests.
class PngImage {
 public:
  explicit PngImage(const std::filesystem::path& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str())) {
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
      const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
      cairo_surface_destroy(surface_);
      throw std::runtime_error(path.string() + ": cannot read PNG: " + why);
    }
    cairo_surface_flush(surface_);
  }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
  ~PngImage() { cairo_surface_destroy(surface_); }

  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }

  /// The colour of pixel (x, y); the pixel containing image point (x, y) for doubles.
  Colour at(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    const auto word = *reinterpret_cast<const std::uint32_t*>(
        data + static_cast<std::ptrdiff_t>(y) * stride + static_cast<std::ptrdiff_t>(x) * 4);
    return {static_cast<std::uint8_t>((word >> 16) & 0xff),
            static_cast<std::uint8_t>((word >> 8) & 0xff), static_cast<std::uint8_t>(word & 0xff)};
  }
  Colour at(double x, double y) const {
    return at(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)));
  }

 private:
  cairo_surface_t* surface_;
};

/// Perceived brightness in [0, 255].
inline double luminance(Colour c) { return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b; }

/// Largest channel difference between two colours.
inline int colour_distance(Colour a, Colour b) {
  const int dr = std::abs(a.r - b.r);
  const int dg = std::abs(a.g - b.g);
  const int db = std::abs(a.b - b.b);
  return std::max(dr, std::max(dg, db));
}

}  // namespace magex::viz::testing

namespace magex::viz {
/// Lets GoogleTest print colours as "#rrggbb".
inline void PrintTo(const Colour& c, std::ostream* os) { *os << to_string(c); }
}  // namespace magex::viz
