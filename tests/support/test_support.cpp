// SPDX-License-Identifier: MIT
#include "test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>

namespace magex::testing {

std::optional<std::filesystem::path> shared_maps_dir() {
  const std::filesystem::path dir = std::filesystem::path(MAGEX_SHARED_DIR) / "maps";
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return dir;
  return std::nullopt;
}

std::filesystem::path make_temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("magex-test-" + tag + "-" + std::to_string(::getpid()) + "-" +
                    std::to_string(counter.fetch_add(1)));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

int run_command(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer{};
  std::string captured;
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
    captured += buffer.data();
  }
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = captured;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return -1;
}

std::string cli_path() { return MAGEX_CLI; }

CliOutcome run_cli(const std::string& args) {
  CliOutcome o;
  o.code = run_command(cli_path() + " " + args, &o.output);
  return o;
}

}  // namespace magex::testing
