// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>

#include "magex/map/image.hpp"

/// Decoders over bytes already in memory, so a file is read once; `name` labels error messages.
namespace magex::map::detail {

bool looks_like_png(std::string_view data);
bool looks_like_pgm(std::string_view data);
GrayImage decode_png_gray(const std::string& name, const std::string& data);
RgbImage decode_png_rgb(const std::string& name, const std::string& data);
GrayImage decode_pgm(const std::string& name, const std::string& data);
/// PNG or PGM by magic bytes.
GrayImage decode_gray_image(const std::string& name, const std::string& data);

}  // namespace magex::map::detail
