// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "magex/map/grid_map.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/seg/segmentation.hpp"

namespace magex::seg {

/// Precision and recall of a segmentation against ground-truth rooms (Bormann, Jordan, Li,
/// Hampp and Haegele 2016, "Room segmentation: survey, implementation, and analysis", ICRA).
struct SegmentationScore {
  /// Mean over rooms of the share of the room covered by its best-overlapping segment.
  double recall = 0.0;
  /// Mean over segments of the share of the segment inside its best-overlapping room.
  double precision = 0.0;
  int num_rooms = 0;     ///< rooms with at least one compared cell
  int num_segments = 0;  ///< segments with at least one compared cell
  double segments_per_room() const {
    return num_rooms > 0 ? static_cast<double>(num_segments) / num_rooms : 0.0;
  }
};

/// Scores `segments` against `rooms` (per row-major cell, -1 for none). Only cells labelled in
/// both count, so walls drawn across doors in the ground truth and cells outside the working map
/// are ignored. Labels are compared as integers: two regions are the same only when their ids
/// are (the published evaluator keyed colours on too few channels, merging distinct rooms).
/// Precondition: equal sizes. Returns zeros when no cell is labelled in both.
SegmentationScore score_segmentation(const std::vector<int>& segments,
                                     const std::vector<int>& rooms);

/// How a ground-truth image becomes rooms on the working map.
struct GroundTruthConfig {
  /// Gray level above which a ground-truth pixel is room (the published evaluator's
  /// cv::threshold(gt, 250): strictly greater), 0..254.
  int free_above = 250;
  /// Rooms smaller than this, source pixels, are dropped (speckle in the raw scans); >= 0.
  int min_room_pixels = 100;
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// Rooms on the source image: 8-connected components of pixels brighter than free_above,
/// numbered 0.. in row-major order of their first pixel, components under min_room_pixels
/// dropped (-1).
std::vector<int> ground_truth_rooms(const map::GrayImage& image, const GroundTruthConfig& config);

/// Ground-truth rooms on the working map: rooms on the source image (which must have the raw
/// map's size, else InputError naming `source`), cropped by the same box and pooled by the same
/// factor as the map (prepare.crop uses map::content_box(raw_map, prepare.crop_margin_cells));
/// each working cell takes the most frequent room among its pixels (ties: the smaller id), -1
/// when none of them is a room.
std::vector<int> ground_truth_on_map(const map::GrayImage& image, const map::GridMap& raw_map,
                                     const map::MapPrepareConfig& prepare,
                                     const GroundTruthConfig& config, const std::string& source);

/// How much of each segment the lidar sees from the segment's centre.
struct SegmentVisibility {
  std::vector<double> fraction;  ///< per segment, visible cells / cells
  double mean = 0.0;             ///< mean over segments (1 for no segment)
  double worst = 1.0;            ///< least over segments (1 for no segment)
};

/// A cell of a segment counts as visible from the centre c when it is within range_cells of c
/// (distance between cell centres) and every cell of the Bresenham line from c to it is free
/// (the sensing rule of FORMATS.md). Precondition: range_cells >= 0, segmentation from `map`.
SegmentVisibility segment_visibility(const map::GridMap& map, const Segmentation& segmentation,
                                     int range_cells);

}  // namespace magex::seg
