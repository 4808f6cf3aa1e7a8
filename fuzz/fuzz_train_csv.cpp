// SPDX-License-Identifier: MIT
// libFuzzer target: exp::truncate_training_log, the reader magex train resumes train.csv (and
// eval.csv) with: it keeps the rows below the checkpoint's episode and rewrites the file.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/training_run.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = magex::fuzz::write_input("train.csv", data, size);
  try {
    magex::exp::truncate_training_log(path, magex::exp::kTrainCsvHeader, 3);
  } catch (const magex::Error&) {
  }
  const auto eval = magex::fuzz::write_input("eval.csv", data, size);
  try {
    magex::exp::truncate_training_log(eval, magex::exp::kTrainEvalCsvHeader, 3);
  } catch (const magex::Error&) {
  }
  return 0;
}
