// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace magex {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kQuiet = 4 };

/// Sets the least level that is printed to stderr (default kInfo). Thread-safe.
void set_log_level(LogLevel level);
LogLevel log_level();

/// Prints one line to stderr (`warning: ...` for warnings), if `level` is printed. Thread-safe.
void log(LogLevel level, std::string_view message);
inline void log_info(std::string_view message) { log(LogLevel::kInfo, message); }
inline void log_warning(std::string_view message) { log(LogLevel::kWarning, message); }
inline void log_debug(std::string_view message) { log(LogLevel::kDebug, message); }

}  // namespace magex
