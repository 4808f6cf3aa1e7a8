// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace magex {

/// Appends values to a byte string in native byte order and layout: the one binary format of
/// magex, for training checkpoints and MPI messages (files and messages that one build on one
/// kind of machine reads back). Arrays and strings are a uint64 element count, then the elements.
class BinaryWriter {
 public:
  /// One trivially copyable value, as its bytes.
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  /// A count, then the elements.
  template <typename T>
  void put_span(std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
  }
  template <typename T>
  void put_vector(const std::vector<T>& values) {
    put_span(std::span<const T>(values));
  }
  void put_string(std::string_view s) { put_span(std::span<const char>(s.data(), s.size())); }
  const std::string& bytes() const { return bytes_; }
  /// The bytes written, moved out; the writer is empty afterwards.
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads what a BinaryWriter wrote. Anything short, implausible or left over is bad input:
/// InputError naming `source` (a file, or "message from rank 3") with `what` ("not a usable
/// training checkpoint") and the reason, e.g. "checkpoint.bin: not a usable training checkpoint:
/// truncated".
class BinaryReader {
 public:
  BinaryReader(std::string bytes, std::string source, std::string what)
      : bytes_(std::move(bytes)), source_(std::move(source)), what_(std::move(what)) {}

  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  /// A count (refused above `max_count`), then that many elements.
  template <typename T>
  std::vector<T> get_vector(std::uint64_t max_count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto count = get<std::uint64_t>();
    if (count > max_count)
      fail("implausible element count " + std::to_string(count));
    need(count * sizeof(T));
    std::vector<T> out(count);
    if (count > 0)
      std::memcpy(out.data(), bytes_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
    return out;
  }
  /// A string of at most `max_size` bytes.
  std::string get_string(std::uint64_t max_size = std::uint64_t{1} << 20) {
    const auto v = get_vector<char>(max_size);
    return std::string(v.begin(), v.end());
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  /// Throws the InputError for `reason`.
  [[noreturn]] void fail(const std::string& reason) const;

 private:
  void need(std::uint64_t bytes) const {
    if (bytes > bytes_.size() - pos_)
      fail("truncated");
  }
  std::string bytes_;
  std::string source_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace magex
