// SPDX-License-Identifier: MIT
// libFuzzer target: the PNG decoder behind read_png_gray, read_png_rgb and read_labels_png,
// through its in-memory entry points (the path readers only add read_file).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "map/detail/image_detail.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)magex::map::detail::decode_png_gray("fuzz.png", bytes);
  } catch (const magex::Error&) {
  }
  try {
    (void)magex::map::detail::decode_png_rgb("fuzz.png", bytes);
  } catch (const magex::Error&) {
  }
  return 0;
}
