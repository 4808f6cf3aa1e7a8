// SPDX-License-Identifier: MIT
#include "magex/seg/region_graph_builder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "magex/core/error.hpp"
#include "magex/graph/laplacian.hpp"
#include "magex/map/distance_field.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/seg/segmenter.hpp"
#include "reference_centre_distances.hpp"
#include "seg_test_util.hpp"
#include "test_support.hpp"

namespace magex::seg {
namespace {

RegionGraph build(const map::GridMap& m, const std::string& segmenter, GraphConfig config = {},
                  std::uint64_t seed = 0) {
  SegmenterConfig sc;
  sc.seed = seed;
  return build_region_graph(m, make_segmenter(segmenter, sc)->segment(m), config);
}

TEST(BuildRegionGraph, IsConnectedWithSymmetricWeightsInZeroOne) {
  for (const std::string& name : segmenter_names()) {
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const map::GridMap m = testing::floorplan(80, 60, seed);
      const RegionGraph g = build(m, name, {}, seed);
      const graph::Graph gg = to_graph(g);
      EXPECT_TRUE(gg.is_connected()) << name << " seed " << seed;
      for (const RegionEdge& e : g.edges) {
        EXPECT_LT(e.source, e.target);
        EXPECT_GE(e.weight, 0.0);
        EXPECT_LE(e.weight, 1.0);
        EXPECT_DOUBLE_EQ(e.distance, g.distance(e.source, e.target));
        EXPECT_DOUBLE_EQ(gg.weight(e.target, e.source), e.weight);
      }
      for (int i = 0; i < g.num_nodes(); ++i) {
        for (int j = 0; j < g.num_nodes(); ++j) {
          EXPECT_DOUBLE_EQ(g.distance(i, j), g.distance(j, i));
        }
      }
      const graph::SpectralGraph s = graph::spectral_graph(gg);
      EXPECT_GE(s.lambda_max, 1.0 - 1e-12);
      EXPECT_LE(s.lambda_max, 2.0 + 1e-12);
    }
  }
}

TEST(BuildRegionGraph, CentreDistancesArePathDistances) {
  const map::GridMap m = testing::floorplan(70, 50, 3);
  const RegionGraph g = build(m, "art");
  ASSERT_GT(g.num_nodes(), 2);
  for (int i = 0; i < g.num_nodes(); ++i) {
    const map::DistanceField field(m, g.nodes[static_cast<std::size_t>(i)].centre);
    for (int j = 0; j < g.num_nodes(); ++j) {
      EXPECT_NEAR(g.distance(i, j), field.distance(g.nodes[static_cast<std::size_t>(j)].centre),
                  1e-9);
    }
  }
}

// The centre distances are the least left-to-right sums of step lengths over paths, which any
// label-setting search finds exactly: the builder's equal the old builder's bit for bit.
TEST(BuildRegionGraph, CentreDistancesEqualTheReferenceSearchBitForBit) {
  std::vector<map::GridMap> maps;
  for (std::uint64_t seed = 0; seed < 6; ++seed)
    maps.push_back(testing::floorplan(70 + 5 * static_cast<int>(seed), 50, seed));
  if (const auto dir = magex::testing::shared_maps_dir()) {
    map::MapPrepareConfig prep;
    prep.crop = true;
    prep.downsample = 6;
    const auto path = *dir / "lab_f_scan.png";
    maps.push_back(map::prepare_map(map::read_map(path), prep, path.string()));
  }
  for (const std::string& name : segmenter_names()) {
    for (const map::GridMap& m : maps) {
      const Segmentation s = make_segmenter(name, SegmenterConfig{})->segment(m);
      const RegionGraph g = build_region_graph(m, s);
      const std::vector<double> expected = reference::centre_distances(m, s);
      ASSERT_EQ(g.centre_distance.size(), expected.size());
      for (std::size_t k = 0; k < expected.size(); ++k)
        ASSERT_EQ(g.centre_distance[k], expected[k]) << name << " entry " << k;
    }
  }
}

TEST(BuildRegionGraph, WeightsFollowTheNormalisedFormula) {
  const map::GridMap m = testing::floorplan(80, 60, 1);
  GraphConfig config;
  config.distance_threshold = 1.0;  // complete graph
  const RegionGraph g = build(m, "distance", config);
  const int n = g.num_nodes();
  ASSERT_GT(n, 2);
  EXPECT_EQ(static_cast<int>(g.edges.size()), n * (n - 1) / 2);
  const double d_min = g.params.at("d_min_cells");
  const double d_max = g.params.at("d_max_cells");
  for (const RegionEdge& e : g.edges) {
    EXPECT_NEAR(e.weight, (d_max - e.distance) / (d_max - d_min), 1e-12);
  }
}

TEST(BuildRegionGraph, ZeroThresholdStillGivesAConnectedTree) {
  const map::GridMap m = testing::floorplan(80, 60, 2);
  GraphConfig config;
  config.distance_threshold = 0.0;
  const RegionGraph g = build(m, "art", config);
  EXPECT_TRUE(to_graph(g).is_connected());
  // Only the closest pair passes the cut; the rest are the rejoining tree.
  EXPECT_EQ(static_cast<int>(g.edges.size()), g.num_nodes() - 1);
  for (const RegionEdge& e : g.edges) EXPECT_GE(e.weight, config.min_rejoin_weight);
}

TEST(BuildRegionGraph, GraphComponentsEqualFreeSpaceComponents) {
  const map::GridMap m = map::GridMap::from_ascii(
      "..........#..........\n"
      "..........#..........\n"
      "..........#..........\n"
      "..........#..........\n"
      "..........#..........\n");
  const RegionGraph g = build(m, "art");
  EXPECT_EQ(to_graph(g).num_components(), map::count_components(m));
}

TEST(BuildRegionGraph, SingleSegmentHasNoEdge) {
  const map::GridMap m(3, 3, map::Occupancy::kFree);
  const RegionGraph g = build(m, "distance");
  EXPECT_EQ(g.num_nodes(), 1);
  EXPECT_TRUE(g.edges.empty());
  EXPECT_DOUBLE_EQ(g.distance(0, 0), 0.0);
}

TEST(GraphConfig, NegativeThresholdIsAConfigError) {
  GraphConfig config;
  config.distance_threshold = -0.1;
  try {
    config.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'distance_threshold' = -0.1: must be >= 0"));
  }
  const map::GridMap m(3, 3, map::Occupancy::kFree);
  EXPECT_THROW(build(m, "art", config), ConfigError);
}

}  // namespace
}  // namespace magex::seg
