// SPDX-License-Identifier: MIT
// libFuzzer target: the PGM (P2, P5) decoder behind read_pgm and read_gray_image, through its
// in-memory entry point, then thresholding into a map as read_map does.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "magex/map/map_io.hpp"
#include "map/detail/image_detail.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const magex::map::GrayImage image = magex::map::detail::decode_pgm("fuzz.pgm", bytes);
    (void)magex::map::threshold_image(image, 250);
  } catch (const magex::Error&) {
  }
  return 0;
}
