// SPDX-License-Identifier: MIT
// libFuzzer target: the PNG decoder behind read_png_gray, read_png_rgb and read_labels_png,
// through its in-memory entry points (the path readers only add read_file). libpng rejects a chunk
// whose CRC does not match, so almost every mutation of a header would stop there; each input is
// therefore decoded twice, as given and with every chunk's CRC recomputed.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "magex/core/error.hpp"
#include "map/detail/image_detail.hpp"

namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

/// The bytes with the CRC of every complete chunk after the signature set to match its contents.
std::string with_fixed_crcs(std::string s) {
  std::size_t at = 8;
  while (at + 12 <= s.size()) {
    const std::uint32_t length = be32(s, at);
    if (length > s.size() - at - 12)
      break;
    const auto crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(s.data() + at + 4), length + 4));
    for (int k = 0; k < 4; ++k)
      s[at + 8 + length + k] = static_cast<char>((crc >> (24 - 8 * k)) & 0xFF);
    at += 12 + length;
  }
  return s;
}

void decode(const std::string& bytes) {
  try {
    (void)magex::map::detail::decode_png_gray("fuzz.png", bytes);
  } catch (const magex::Error&) {
  }
  try {
    (void)magex::map::detail::decode_png_rgb("fuzz.png", bytes);
  } catch (const magex::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  magex::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  decode(bytes);
  const std::string fixed = with_fixed_crcs(bytes);
  if (fixed != bytes)
    decode(fixed);
  return 0;
}
