// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "magex/core/cell.hpp"
#include "magex/seg/door_detector.hpp"
#include "magex/seg/segmenter.hpp"

namespace magex::seg {

/// The intermediate layers of Algorithm 1, for tests and pictures.
struct ArtLayers {
  std::vector<Cell> dots;               ///< sampled free cells in presentation order
  std::vector<Point> lower_centroids;   ///< lower layer, in creation order
  std::vector<Cell> lower_founders;     ///< the dot that founded each lower cluster
  std::vector<int> lower_to_upper;      ///< upper cluster of each lower cluster
  std::vector<Point> upper_centroids;   ///< upper layer, in creation order
  DoorMap doors;
};

/// The hierarchical ART segmentation of MAG-DQN (Luo, Subagdja, Wang and Tan 2019,
/// "Multi-agent collaborative exploration through graph-based deep reinforcement learning",
/// IEEE ICA, Section II-B and Algorithm 1), with Euclidean-match ART (Carpenter and Grossberg
/// 1987) in two layers:
/// 1. doors are detected (detect_doors);
/// 2. n = sigma x free cells distinct free cells are sampled and shuffled (seeded Rng);
/// 3. lower layer (Cri1): each dot joins the nearest centroid whose match value
///    1 - d / vigilance_scale_cells is >= lower_vigilance, updating it by the running mean
///    (equation 1), or founds a new cluster;
/// 4. upper layer (Cri2): each lower centroid, in creation order, joins the nearest upper centroid
///    that passes upper_vigilance and whose Bresenham line to it crosses no obstacle and no door
///    cell (running mean again), or founds a new upper cluster;
/// 5. every free cell goes to the upper cluster nearest by path distance (multi-source search
///    from each cluster's seed cell: its centroid's cell when free and not a door, else the member
///    lower centroid (or its founding dot when that lies in a wall) nearest to it), with
///    doors closed first; free components without a dot get a segment each; empty clusters are
///    dropped and ids renumbered in creation order; centres are snapped into their segments.
/// Deviations (all options): Cri1 also needs a line of sight by default; the pseudocode's
/// "compare with the first cluster and break" is read as the text's "nearest match"; re-splitting
/// by visibility is available but off.
class ArtSegmenter final : public Segmenter {
 public:
  /// Validates the config (ConfigError).
  explicit ArtSegmenter(const SegmenterConfig& config);
  std::string name() const override { return "art"; }
  SegmenterCapabilities capabilities() const override { return {true, true}; }
  Segmentation segment(const map::GridMap& map) const override;
  /// Steps 1-4 only. Throws PlanningError when the map has no free cell.
  ArtLayers cluster(const map::GridMap& map) const;
  const SegmenterConfig& config() const { return config_; }

 private:
  SegmenterConfig config_;
};

}  // namespace magex::seg
