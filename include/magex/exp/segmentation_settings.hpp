// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "magex/map/grid_map.hpp"
#include "magex/seg/region_graph.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter_config.hpp"

namespace magex::exp {

/// Which segmenter builds the region graph, with its parameters and the graph's.
struct SegmentationSettings {
  std::string segmenter = "art";  ///< a name from seg::segmenter_names()
  seg::SegmenterConfig segmenter_config;
  seg::GraphConfig graph;
  /// Throws ConfigError: unknown segmenter, parameters out of range.
  void validate() const;
  /// Every setting, for manifests and resume checks.
  nlohmann::json to_json() const;
  /// Records the segmenter's name and parameters in the graph (they go into graph.json).
  void annotate(seg::RegionGraph& region_graph, const std::string& segmenter_name) const;
};

/// Writes a segmentation's files into `dir`: labels.png, graph.json, map.pgm and segments.png
/// (the paper's Figure 3(d), titled "<map_name>: N segments (<segmenter>)").
void write_segmentation_files(const std::filesystem::path& dir, const std::string& map_name,
                              const map::GridMap& map, const seg::RegionGraph& graph);

}  // namespace magex::exp
