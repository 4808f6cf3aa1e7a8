// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "magex/map/image.hpp"
#include "magex/seg/region_graph.hpp"

namespace magex::seg {

/// Largest segment id a label image can hold: id + 1 must fit 24 bits.
inline constexpr int kMaxLabelId = (1 << 24) - 2;

/// The RGB colour of a label in labels.png (FORMATS.md): id + 1 = R + 256 G + 65536 B, and
/// (0, 0, 0) for -1. Precondition: -1 <= id <= kMaxLabelId.
std::array<std::uint8_t, 3> encode_label(int id);
/// The label of a colour: R + 256 G + 65536 B - 1 (all three channels, so colours that share a
/// channel never collide).
int decode_label(std::uint8_t r, std::uint8_t g, std::uint8_t b);

/// A per-cell label image.
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<int> labels;  ///< row-major; -1 for none
};

/// The label image as RGB pixels.
map::RgbImage labels_to_rgb(int width, int height, const std::vector<int>& labels);
/// Writes labels.png (8-bit RGB, atomically). Throws InputError naming the path.
void write_labels_png(const std::filesystem::path& path, int width, int height,
                      const std::vector<int>& labels);
/// Reads labels.png. Throws InputError naming the path for an unreadable image.
LabelImage read_labels_png(const std::filesystem::path& path);

/// Writes graph.json as FORMATS.md fixes it: {"nodes": [{"id", "x", "y", "cells"}], "edges":
/// [{"source", "target", "distance", "weight"}], "params": {"segmenter", "width", "height",
/// ...}}, atomically. Throws InputError naming the path when it cannot be written.
void write_graph_json(const std::filesystem::path& path, const RegionGraph& graph);
/// Reads graph.json back: nodes, edges, segmenter, params, width and height (from params when
/// present). Labels and centre_distance stay empty (see load_region_graph). Throws InputError
/// naming the path and the offending element for malformed JSON, missing or mistyped fields,
/// node ids that are not 0..n-1 in order, and edges naming unknown nodes or self-loops.
RegionGraph read_graph_json(const std::filesystem::path& path);

}  // namespace magex::seg
