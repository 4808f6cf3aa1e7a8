// SPDX-License-Identifier: MIT
#include "viz/detail/view_encoding.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

namespace magex::viz::detail {
namespace {

constexpr double kTimeTolerance = 1e-9;

int step_index(int dx, int dy) {
  MAGEX_CHECK(dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1 && (dx != 0 || dy != 0));
  const int k = (dy + 1) * 3 + (dx + 1);  // 0..8, 4 is no step
  return k < 4 ? k : k - 1;
}

void step_of(int index, int& dx, int& dy) {
  const int k = index < 4 ? index : index + 1;
  dx = k % 3 - 1;
  dy = k / 3 - 1;
}

}  // namespace

std::string encode_path(std::span<const sim::TraceEntry> entries) {
  MAGEX_CHECK(!entries.empty());
  MAGEX_CHECK(entries.front().t == 0.0);
  std::string out =
      std::to_string(entries.front().cell.x) + "," + std::to_string(entries.front().cell.y) + ":";
  out.reserve(out.size() + entries.size());
  double t = 0.0;
  char number[40];
  for (std::size_t j = 1; j < entries.size(); ++j) {
    const int dx = entries[j].cell.x - entries[j - 1].cell.x;
    const int dy = entries[j].cell.y - entries[j - 1].cell.y;
    const double length = (dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0;
    // The same double arithmetic the page does, so the check below sees the page's time.
    t += length;
    if (std::abs(t - entries[j].t) > kTimeTolerance) {
      std::snprintf(number, sizeof number, "@%.17g;", entries[j].t);
      out += number;
      t = entries[j].t;
    }
    out += kStepLetters[static_cast<std::size_t>(step_index(dx, dy))];
  }
  return out;
}

std::vector<sim::TraceEntry> decode_path(std::string_view text, int agent) {
  const auto bad = [&text](const std::string& what) {
    return ConfigError("encoded path '" + std::string(text.substr(0, 40)) + "': " + what);
  };
  const std::size_t colon = text.find(':');
  const std::size_t comma = text.find(',');
  if (colon == std::string_view::npos || comma == std::string_view::npos || comma > colon) {
    throw bad("expected 'x,y:' first");
  }
  Cell c{std::atoi(std::string(text.substr(0, comma)).c_str()),
         std::atoi(std::string(text.substr(comma + 1, colon - comma - 1)).c_str())};
  std::vector<sim::TraceEntry> out{{agent, 0.0, c}};
  double t = 0.0;
  bool has_override = false;
  double override_t = 0.0;
  for (std::size_t i = colon + 1; i < text.size(); ++i) {
    if (text[i] == '@') {
      const std::size_t end = text.find(';', i);
      if (end == std::string_view::npos)
        throw bad("'@' without ';'");
      override_t = std::strtod(std::string(text.substr(i + 1, end - i - 1)).c_str(), nullptr);
      has_override = true;
      i = end;
      continue;
    }
    const std::size_t k = kStepLetters.find(text[i]);
    if (k == std::string_view::npos)
      throw bad(std::string("unknown step letter '") + text[i] + "'");
    int dx = 0;
    int dy = 0;
    step_of(static_cast<int>(k), dx, dy);
    t = has_override ? override_t : t + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
    has_override = false;
    c = {c.x + dx, c.y + dy};
    out.push_back({agent, t, c});
  }
  return out;
}

std::vector<std::int64_t> occupancy_runs(const map::GridMap& map) {
  std::vector<std::int64_t> runs{0};
  bool free = false;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.is_free(i) != free) {
      free = !free;
      runs.push_back(0);
    }
    ++runs.back();
  }
  return runs;
}

std::vector<std::int64_t> value_runs(std::span<const int> values) {
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0 && values[i] == values[i - 1]) {
      ++out.back();
    } else {
      out.push_back(values[i]);
      out.push_back(1);
    }
  }
  return out;
}

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> little_endian(std::span<const std::uint32_t> values, int width_bytes) {
  MAGEX_CHECK(width_bytes == 2 || width_bytes == 4);
  std::vector<std::uint8_t> out;
  out.reserve(values.size() * static_cast<std::size_t>(width_bytes));
  for (std::uint32_t v : values) {
    MAGEX_CHECK(width_bytes == 4 || v <= 0xffffu);
    for (int b = 0; b < width_bytes; ++b)
      out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
  }
  return out;
}

}  // namespace magex::viz::detail
