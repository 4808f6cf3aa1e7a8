// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <string>

namespace magex::viz {

/// An opaque 8-bit sRGB colour. Value type.
struct Colour {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend constexpr bool operator==(const Colour&, const Colour&) = default;

  /// Builds a colour from 0xRRGGBB.
  static constexpr Colour from_hex(std::uint32_t rgb) {
    return {static_cast<std::uint8_t>((rgb >> 16) & 0xff),
            static_cast<std::uint8_t>((rgb >> 8) & 0xff), static_cast<std::uint8_t>(rgb & 0xff)};
  }
};

/// "#rrggbb", for messages and test output.
std::string to_string(Colour c);

/// Number of distinct agent colours before agent_colour cycles.
inline constexpr int kNumAgentColours = 10;

/// The colour of agent (or plot series) `i`: the ten well-separated "tab10" colours of
/// matplotlib/Vega (blue, orange, green, red, purple, brown, pink, grey, olive, cyan), cycling
/// after ten. Negative i is taken modulo ten as well.
Colour agent_colour(int i);

/// Number of colours in the segment palette.
inline constexpr int kNumSegmentColours = 12;

/// Colour `i` of the segment palette: twelve light, mutually distinct fills (ColorBrewer Set3
/// with its grey replaced), light enough that dark stars, edges and text read on top. Cycles.
Colour segment_colour(int i);

/// Fixed colours of the map pictures (see docs/visualisation.md).
inline constexpr Colour kWallColour = Colour::from_hex(0x2b2b2b);          ///< obstacles
inline constexpr Colour kFreeColour = Colour::from_hex(0xf4f4f4);          ///< free, no data
inline constexpr Colour kDetectedEarlyColour = Colour::from_hex(0xc6dbef); ///< detected at t = 0
inline constexpr Colour kDetectedLateColour = Colour::from_hex(0xeef4fa);  ///< detected last
inline constexpr Colour kUndetectedColour = Colour::from_hex(0xf0a0a0);    ///< never detected
inline constexpr Colour kUnlabelledColour = Colour::from_hex(0xbdbdbd);    ///< free, no segment
inline constexpr Colour kStartColour = Colour::from_hex(0x000000);         ///< start marker ring
inline constexpr Colour kStarColour = Colour::from_hex(0x111111);          ///< segment centres
inline constexpr Colour kEdgeColour = Colour::from_hex(0x303030);          ///< region graph edges
inline constexpr Colour kBackgroundColour = Colour::from_hex(0xffffff);    ///< around the map
inline constexpr Colour kTextColour = Colour::from_hex(0x111111);          ///< titles, labels
inline constexpr Colour kAxisColour = Colour::from_hex(0x333333);          ///< chart axes, ticks
inline constexpr Colour kGridColour = Colour::from_hex(0xdddddd);          ///< chart gridlines

}  // namespace magex::viz
