// SPDX-License-Identifier: MIT
// libFuzzer target: exp::read_trials_csv, the reader magex eval resumes from.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/trials_csv.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = magex::fuzz::write_input("trials.csv", data, size);
  try {
    (void)magex::exp::read_trials_csv(path);
  } catch (const magex::Error&) {
  }
  return 0;
}
