// SPDX-License-Identifier: MIT
// libFuzzer target: read_map on a ROS map_server YAML file. The fuzzer's bytes are the YAML
// text; a fixed valid image (map.pgm, map.png) lies beside it in the scratch folder, so inputs
// that name it reach the thresholding code.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  magex::map::GrayImage image;
  image.width = 5;
  image.height = 4;
  image.pixels = {0, 0,   0,   0,   0,  //
                  0, 254, 255, 205, 0,  //
                  0, 128, 255, 255, 0,  //
                  0, 0,   0,   0,   0};
  magex::map::write_pgm(magex::fuzz::scratch_dir() / "map.pgm", image);
  magex::map::write_png_gray(magex::fuzz::scratch_dir() / "map.png", image);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = magex::fuzz::write_input("map.yaml", data, size);
  try {
    (void)magex::map::read_map(path);
  } catch (const magex::Error&) {
  }
  return 0;
}
