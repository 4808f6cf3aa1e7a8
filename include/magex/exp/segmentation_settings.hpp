// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "magex/core/params.hpp"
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
  /// Throws ConfigError: parameters out of range (segmentation_params() rows, then the
  /// segmenter's and the graph's own checks), unknown segmenter.
  void validate() const;
  /// The settings, for manifests and resume checks: segmentation_params().identity() (every
  /// row; the door rows only when not the default).
  nlohmann::json to_json() const;
  /// Every segmenter and graph setting, the door rows at their default too, without the
  /// segmenter's name: the manifest of `magex segment` and `segment-eval`.
  nlohmann::json segmenter_json() const;
  /// Records the segmenter's name and parameters in the graph (they go into graph.json).
  void annotate(seg::RegionGraph& region_graph, const std::string& segmenter_name) const;
};

/// The option table of the segmentation (magex/core/params.hpp, docs/cli.md): --segmenter,
/// --seg-density, --seg-lower-vigilance, --seg-upper-vigilance, --seg-scale, --seg-seed,
/// --seg-resplit, --graph-threshold, the tuning (--seg-lower-euclidean-only,
/// --seg-assign-ignores-doors, --seg-sensor-range, --seg-centre-at-mean, --seg-room-min-area,
/// --seg-room-max-area) and the doors (--seg-no-doors, --seg-door-max-width,
/// --seg-door-min-widening), and library-only rows for the other fields that the manifests
/// record (seg::SegmenterConfig::validate and DoorConfig::validate check them too).
const params::Table<SegmentationSettings>& segmentation_params();

/// Writes a segmentation's files into `dir`: labels.png, graph.json, map.pgm and segments.png
/// (the paper's Figure 3(d), titled "<map_name>: N segments (<segmenter>)").
void write_segmentation_files(const std::filesystem::path& dir, const std::string& map_name,
                              const map::GridMap& map, const seg::RegionGraph& graph);

}  // namespace magex::exp
