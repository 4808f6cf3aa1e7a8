// SPDX-License-Identifier: MIT
#include "magex/core/version.hpp"

#include <unistd.h>

#include <fstream>
#include <string>
#include <thread>

namespace magex {

std::string version() { return MAGEX_VERSION; }

std::string host_description() {
  char name[256] = {0};
  ::gethostname(name, sizeof(name) - 1);
  std::string cpu;
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(colon + 2);
      break;
    }
  }
  std::string out = std::string(name) + ", " + std::to_string(std::thread::hardware_concurrency()) +
                    " cores";
  if (!cpu.empty()) out += ", " + cpu;
  return out;
}

}  // namespace magex

namespace magex {
std::string git_commit() { return MAGEX_GIT_COMMIT; }
std::string build_type() { return MAGEX_BUILD_TYPE; }
}  // namespace magex
