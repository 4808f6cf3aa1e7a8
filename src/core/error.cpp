// SPDX-License-Identifier: MIT
#include "magex/core/error.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "magex/core/check.hpp"

namespace magex {
namespace {

std::string located(const std::string& path, const std::string& message, int line, int column) {
  std::string out = path;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out + ": " + message;
}

}  // namespace

InputError::InputError(const std::string& path, const std::string& message, int line, int column)
    : Error(located(path, message, line, column)), path_(path) {}

ConfigError::ConfigError(const std::string& key, const std::string& value,
                         const std::string& expectation)
    : Error("option '" + key + "' = " + value + ": " + expectation),
      key_(key),
      value_(value),
      expectation_(expectation) {}

ConfigError::ConfigError(const std::string& message) : Error(message) {}

std::string format_number(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

namespace detail {

void check_failed(const char* file, int line, const char* condition, const std::string& detail) {
  std::fprintf(stderr, "%s:%d: check failed: %s%s%s\n", file, line, condition,
               detail.empty() ? "" : " (", detail.empty() ? "" : (detail + ")").c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace detail
}  // namespace magex
