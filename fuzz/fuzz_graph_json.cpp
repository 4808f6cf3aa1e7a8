// SPDX-License-Identifier: MIT
// libFuzzer target: read_graph_json (graph.json, the segmentation's region graph).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "magex/seg/graph_io.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = magex::fuzz::write_input("graph.json", data, size);
  try {
    (void)magex::seg::read_graph_json(path);
  } catch (const magex::Error&) {
  }
  return 0;
}
