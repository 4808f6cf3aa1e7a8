// SPDX-License-Identifier: MIT
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "magex/core/log.hpp"

/// Helpers shared by the libFuzzer targets: a private temp folder per process (for readers that
/// take only paths) and quiet logging, so warnings do not flood the fuzzer's output.
namespace magex::fuzz {

/// This process's scratch folder, created on first use and removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "magex-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("magex fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes the fuzzer's bytes to `name` inside the scratch folder and returns its path. Aborts
/// (a harness failure, not a finding in the reader) when the file cannot be written.
inline std::filesystem::path write_input(const std::string& name, const std::uint8_t* data,
                                         std::size_t size) {
  const std::filesystem::path path = scratch_dir() / name;
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr || (size > 0 && std::fwrite(data, 1, size, file) != size) ||
      std::fclose(file) != 0) {
    std::perror("magex fuzz: writing the input");
    std::abort();
  }
  return path;
}

/// Silences log output for the whole run.
inline void quiet() {
  set_log_level(LogLevel::kQuiet);
}

}  // namespace magex::fuzz
