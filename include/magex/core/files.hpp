// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace magex {

/// Writes `contents` to `path` atomically: a temporary file in the same folder, flushed, then
/// renamed over the target, so a crash leaves either the old file or the new one. Throws
/// InputError naming the path when it cannot be written.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// Reads a whole file. Throws InputError when it is missing, unreadable, or larger than max_bytes.
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = 1ull << 30);

/// Creates a folder and its parents; throws InputError naming the path when that fails or the
/// path is an existing non-folder.
void ensure_directory(const std::filesystem::path& path);

/// Appends one line (a trailing newline is added) to a file and flushes it to disk, so that a
/// finished result survives a crash. Thread-safe for distinct paths only.
void append_line_durable(const std::filesystem::path& path, std::string_view line);

}  // namespace magex
