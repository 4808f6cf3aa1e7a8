// SPDX-License-Identifier: MIT
// libFuzzer target: learn::load_model (model.json), without and with an expected shape.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "magex/learn/model_file.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = magex::fuzz::write_input("model.json", data, size);
  try {
    (void)magex::learn::load_model(path);
  } catch (const magex::Error&) {
  }
  magex::learn::ChebGcnConfig expected;
  expected.layer_widths = {2};
  expected.chebyshev_order = 2;
  try {
    (void)magex::learn::load_model(path, expected);
  } catch (const magex::Error&) {
  }
  return 0;
}
