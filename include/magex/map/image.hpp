// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace magex::map {

/// An 8-bit grayscale image, row-major, as the shared dataset's tools see it (OpenCV's
/// imread(..., 0)): RGB becomes 0.299 R + 0.587 G + 0.114 B rounded, alpha is dropped, 16-bit
/// samples are scaled to 8 bits (v >> 8), palette entries are expanded first.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
};

/// An 8-bit RGB image, row-major, 3 bytes per pixel (for label images and colour input).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // r, g, b, r, g, b, ...
};

/// Largest image side accepted by the readers, in pixels; larger files are refused with an
/// InputError rather than allocating without bound.
inline constexpr int kMaxImageSide = 32768;
/// Largest image accepted by the readers, in pixels (16384 x 16384); larger files are refused with
/// an InputError.
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 28;

/// Reads a PNG (gray, gray+alpha, RGB, RGBA, palette; 1 to 16 bits) as 8-bit gray. Throws
/// InputError naming the file for a missing, truncated, corrupt, zero-sized or oversized image.
GrayImage read_png_gray(const std::filesystem::path& path);
/// Reads a PNG as 8-bit RGB (gray is replicated, alpha dropped, 16-bit scaled).
RgbImage read_png_rgb(const std::filesystem::path& path);
/// Reads a binary (P5) or ASCII (P2) PGM with maxval 1..65535 as 8-bit gray (scaled to 255).
GrayImage read_pgm(const std::filesystem::path& path);
/// Reads PNG or PGM by content (magic bytes), whatever the extension says.
GrayImage read_gray_image(const std::filesystem::path& path);

/// Writes an 8-bit gray PNG; atomically (temporary file, then rename).
void write_png_gray(const std::filesystem::path& path, const GrayImage& image);
/// Writes an 8-bit RGB PNG; atomically.
void write_png_rgb(const std::filesystem::path& path, const RgbImage& image);
/// Writes a binary P5 PGM with maxval 255; atomically.
void write_pgm(const std::filesystem::path& path, const GrayImage& image);

}  // namespace magex::map
