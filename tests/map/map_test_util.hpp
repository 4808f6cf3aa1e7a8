// SPDX-License-Identifier: MIT
#pragma once

#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace magex::map::test {

/// What a hand-made PNG holds: packed rows exactly as libpng expects them for the colour type
/// and bit depth (16-bit samples big-endian), plus an optional palette and tRNS chunk.
struct PngSpec {
  int width = 0;
  int height = 0;
  int color_type = PNG_COLOR_TYPE_GRAY;
  int bit_depth = 8;
  bool interlaced = false;
  std::vector<std::uint8_t> rows;  // height * row_bytes
  std::vector<png_color> palette;
  std::vector<png_byte> trans_alpha;  // palette tRNS
  bool has_trans_color = false;
  png_color_16 trans_color{};
};

/// Writes a PNG with libpng directly (independent of the code under test). False on failure.
inline bool write_png_spec(const std::filesystem::path& path, const PngSpec& spec) {
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr)
    return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  const std::size_t row_bytes = spec.rows.size() / static_cast<std::size_t>(spec.height);
  std::vector<png_bytep> pointers(static_cast<std::size_t>(spec.height));
  for (std::size_t y = 0; y < pointers.size(); ++y) {
    pointers[y] = const_cast<png_bytep>(spec.rows.data() + y * row_bytes);
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(spec.width),
               static_cast<png_uint_32>(spec.height), spec.bit_depth, spec.color_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!spec.palette.empty()) {
    png_set_PLTE(png, info, spec.palette.data(), static_cast<int>(spec.palette.size()));
  }
  if (!spec.trans_alpha.empty()) {
    png_set_tRNS(png, info, spec.trans_alpha.data(), static_cast<int>(spec.trans_alpha.size()),
                 nullptr);
  }
  if (spec.has_trans_color)
    png_set_tRNS(png, info, nullptr, 0, &spec.trans_color);
  png_write_info(png, info);
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(file) == 0;
}

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace magex::map::test
