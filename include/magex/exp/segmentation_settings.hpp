// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include <nlohmann/json.hpp>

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
};

}  // namespace magex::exp
