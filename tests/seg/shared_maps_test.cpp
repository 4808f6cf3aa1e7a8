// SPDX-License-Identifier: MIT
// Segmentation of a shared dataset map against its ground truth (skipped without ../shared).
#include <gtest/gtest.h>

#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/seg/evaluation.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"
#include "seg_test_util.hpp"
#include "test_support.hpp"

namespace magex::seg {
namespace {

TEST(SharedMaps, LabIpaSegmentsMatchTheGroundTruth) {
  MAGEX_REQUIRE_SHARED_MAPS(maps);
  const map::GridMap raw = map::read_map(maps / "lab_ipa.png");
  map::MapPrepareConfig prepare;
  prepare.downsample = 6;
  prepare.crop = true;
  const map::GridMap m = map::prepare_map(raw, prepare, "lab_ipa");
  const std::vector<int> rooms = ground_truth_on_map(
      map::read_gray_image(maps / "lab_ipa_gt_segmentation.png"), raw, prepare, {}, "gt");
  ASSERT_EQ(rooms.size(), m.size());
  // The ground truth has 10 rooms; the working map keeps them all.
  EXPECT_EQ(score_segmentation(rooms, rooms).num_rooms, 10);
  for (const std::string& name : segmenter_names()) {
    const Segmentation s = make_segmenter(name, {})->segment(m);
    testing::expect_valid_segmentation(m, s, name);
    const SegmentationScore score = score_segmentation(s.labels, rooms);
    EXPECT_GT(score.precision, 0.85) << name;
    EXPECT_TRUE(to_graph(build_region_graph(m, s)).is_connected()) << name;
    if (name == "distance") {
      EXPECT_GT(score.recall, 0.8);
    } else {
      EXPECT_GT(segment_visibility(m, s, 10).mean, 0.95);
    }
  }
}

}  // namespace
}  // namespace magex::seg
