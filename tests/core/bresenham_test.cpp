// SPDX-License-Identifier: MIT
#include "magex/core/bresenham.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace magex {
namespace {

std::vector<Cell> line(Cell a, Cell b) {
  std::vector<Cell> cells;
  EXPECT_TRUE(walk_bresenham_line(a, b, [&](Cell c) {
    cells.push_back(c);
    return true;
  }));
  return cells;
}

TEST(WalkBresenhamLine, FollowsTheFormatsRule) {
  EXPECT_EQ(line({0, 0}, {3, 1}), (std::vector<Cell>{{0, 0}, {1, 0}, {2, 1}, {3, 1}}));
  EXPECT_EQ(line({2, 2}, {2, 2}), (std::vector<Cell>{{2, 2}}));
  EXPECT_EQ(line({0, 0}, {0, -2}), (std::vector<Cell>{{0, 0}, {0, -1}, {0, -2}}));
  // The rule is not symmetric: from (0,0) to (1,2) passes (1,1), the other way (0,1).
  EXPECT_EQ(line({0, 0}, {1, 2}), (std::vector<Cell>{{0, 0}, {1, 1}, {1, 2}}));
  EXPECT_EQ(line({1, 2}, {0, 0}), (std::vector<Cell>{{1, 2}, {0, 1}, {0, 0}}));
}

TEST(WalkBresenhamLine, StopsWhenVisitSaysSo) {
  std::vector<Cell> seen;
  const bool whole = walk_bresenham_line(Cell{0, 0}, Cell{5, 0}, [&](Cell c) {
    seen.push_back(c);
    return c.x < 2;
  });
  EXPECT_FALSE(whole);
  EXPECT_EQ(seen, (std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}}));
}

}  // namespace
}  // namespace magex
