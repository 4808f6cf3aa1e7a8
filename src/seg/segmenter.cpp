// SPDX-License-Identifier: MIT
#include "magex/seg/segmenter.hpp"

#include "magex/core/error.hpp"
#include "magex/seg/art_segmenter.hpp"
#include "magex/seg/distance_segmenter.hpp"

namespace magex::seg {

std::vector<int> Segmentation::sizes() const {
  std::vector<int> out(centres.size(), 0);
  for (int l : labels) {
    if (l >= 0) ++out[static_cast<std::size_t>(l)];
  }
  return out;
}

std::vector<std::string> segmenter_names() { return {"art", "distance"}; }

std::unique_ptr<Segmenter> make_segmenter(std::string_view name, const SegmenterConfig& config) {
  if (name == "art") return std::make_unique<ArtSegmenter>(config);
  if (name == "distance") return std::make_unique<DistanceSegmenter>(config);
  std::string known;
  for (const std::string& n : segmenter_names()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("unknown segmenter '" + std::string(name) + "'; known: " + known);
}

}  // namespace magex::seg
