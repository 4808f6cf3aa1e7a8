// SPDX-License-Identifier: MIT
#include "magex/viz/colour.hpp"

#include <array>
#include <cstdio>

namespace magex::viz {
namespace {

constexpr std::array<std::uint32_t, kNumAgentColours> kTab10 = {
    0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
    0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};

// ColorBrewer Set3 (Brewer 2002), its grey (#d9d9d9) swapped for a light orange-brown so no
// segment can be mistaken for the grey of unlabelled free cells.
constexpr std::array<std::uint32_t, kNumSegmentColours> kSet3 = {
    0x8dd3c7, 0xffffb3, 0xbebada, 0xfb8072, 0x80b1d3, 0xfdb462,
    0xb3de69, 0xfccde5, 0xe5c494, 0xbc80bd, 0xccebc5, 0xffed6f};

int wrap(int i, int n) { return ((i % n) + n) % n; }

}  // namespace

std::string to_string(Colour c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

Colour agent_colour(int i) {
  return Colour::from_hex(kTab10[static_cast<std::size_t>(wrap(i, kNumAgentColours))]);
}

Colour segment_colour(int i) {
  return Colour::from_hex(kSet3[static_cast<std::size_t>(wrap(i, kNumSegmentColours))]);
}

}  // namespace magex::viz
