// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "magex/map/grid_map.hpp"
#include "magex/seg/segmentation.hpp"
#include "magex/seg/segmenter_config.hpp"

namespace magex::seg {

/// What a segmenter needs and does.
struct SegmenterCapabilities {
  bool is_stochastic = false;  ///< the result depends on SegmenterConfig::seed
  bool uses_doors = false;     ///< runs door detection
};

/// Turns a map into segments. Implementations are picked at run time by name (make_segmenter).
/// segment() is const and deterministic for a given config: thread-safe to share.
class Segmenter {
 public:
  Segmenter() = default;
  Segmenter(const Segmenter&) = delete;
  Segmenter& operator=(const Segmenter&) = delete;
  virtual ~Segmenter() = default;

  virtual std::string name() const = 0;
  virtual SegmenterCapabilities capabilities() const = 0;
  /// Segments every free cell of `map`. Throws PlanningError when the map has no free cell.
  virtual Segmentation segment(const map::GridMap& map) const = 0;
};

/// Names of the registered segmenters, sorted: "art", "distance".
std::vector<std::string> segmenter_names();

/// A segmenter by name. Validates the config (ConfigError); an unknown name throws
/// ConfigError("unknown segmenter 'x'; known: art, distance").
std::unique_ptr<Segmenter> make_segmenter(std::string_view name, const SegmenterConfig& config);

}  // namespace magex::seg
