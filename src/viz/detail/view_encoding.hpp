// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/episode.hpp"

namespace magex::viz::detail {

/// The eight step letters of an encoded path, for (dx, dy) = (-1, -1), (0, -1), (1, -1),
/// (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1): the keys around `s` on a QWERTY keyboard.
inline constexpr std::string_view kStepLetters = "qweadzxc";

/// One agent's entered cells as text: "x,y:" (the start cell, entered at t = 0) and then one
/// step letter per entered cell. The time of an entered cell is the previous one plus the step
/// length (1, or sqrt 2 diagonally) unless the letter is preceded by "@<t>;", which gives its
/// time (an agent that waited before the step); <t> has 17 significant digits, so it reads back
/// as the same double. Times rebuilt this way are within 1e-9 of the trace's.
/// Precondition: entries in time order, the first at t = 0, consecutive cells 8-neighbours.
std::string encode_path(std::span<const sim::TraceEntry> entries);

/// Reads encode_path's text back into entries of `agent` (for tests and checks). Throws
/// ConfigError on malformed text.
std::vector<sim::TraceEntry> decode_path(std::string_view text, int agent);

/// Run lengths of the map's occupancy in row-major order, alternating obstacle and free and
/// starting with obstacle (the first run may be 0).
std::vector<std::int64_t> occupancy_runs(const map::GridMap& map);

/// Run-length pairs (value, count) of `values`, flattened.
std::vector<std::int64_t> value_runs(std::span<const int> values);

/// Standard base64 (RFC 4648, with padding) of `bytes`.
std::string base64(std::span<const std::uint8_t> bytes);

/// `values` as little-endian unsigned integers of `width_bytes` (2 or 4) each.
std::vector<std::uint8_t> little_endian(std::span<const std::uint32_t> values, int width_bytes);

}  // namespace magex::viz::detail
