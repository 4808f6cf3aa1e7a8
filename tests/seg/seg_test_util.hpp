// SPDX-License-Identifier: MIT
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "magex/map/floorplan.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/seg/segmentation.hpp"

namespace magex::seg::testing {

/// A generated office floor plan of the given size (cells) from a seed.
inline map::GridMap floorplan(int width, int height, std::uint64_t seed) {
  map::FloorplanConfig config;
  config.width_cells = width;
  config.height_cells = height;
  return map::generate_floorplan(config, seed);
}

/// Checks the Segmentation invariants against its map; a failure names `context`.
inline void expect_valid_segmentation(const map::GridMap& map, const Segmentation& s,
                                      const std::string& context) {
  ASSERT_EQ(s.width, map.width()) << context;
  ASSERT_EQ(s.height, map.height()) << context;
  ASSERT_EQ(s.labels.size(), map.size()) << context;
  std::vector<int> count(s.centres.size(), 0);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const int l = s.labels[i];
    if (!map.is_free(i)) {
      ASSERT_EQ(l, -1) << context << ": obstacle cell " << i << " has a label";
      continue;
    }
    ASSERT_GE(l, 0) << context << ": free cell " << i << " has no segment\n" << map.to_ascii();
    ASSERT_LT(l, s.num_segments()) << context;
    ++count[static_cast<std::size_t>(l)];
  }
  for (int id = 0; id < s.num_segments(); ++id) {
    EXPECT_GT(count[static_cast<std::size_t>(id)], 0) << context << ": segment " << id << " empty";
    const Cell c = s.centres[static_cast<std::size_t>(id)];
    ASSERT_TRUE(map.is_free(c)) << context << ": centre of " << id << " not free";
    EXPECT_EQ(s.label(c), id) << context << ": centre of " << id << " outside its segment";
  }
}

}  // namespace magex::seg::testing
