// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "magex/core/binary_io.hpp"
#include "magex/learn/replay_buffer.hpp"
#include "magex/learn/scaled_laplacian.hpp"

namespace magex::learn {

/// Writes a transition in magex's binary format (BinaryWriter), as training checkpoints and the
/// distributed trainer's messages hold it: its map (an index into the reader's graphs), the
/// feature width F, s and s' (n x F floats each), the action, reward, discount, done and the
/// valid mask of s'.
void write_transition(BinaryWriter& out, std::uint32_t map_index, const Transition& transition);

/// Reads what write_transition wrote: `graphs[map]` becomes its graph (which fixes n), and its
/// feature width must be `width`; anything else fails the reader ("bad transition ...").
/// `map_index` receives the map.
Transition read_transition(BinaryReader& in,
                           std::span<const std::shared_ptr<const ScaledLaplacian>> graphs,
                           int width, std::uint32_t& map_index);

}  // namespace magex::learn
