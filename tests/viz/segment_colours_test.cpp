// SPDX-License-Identifier: MIT
#include "magex/viz/segment_colours.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "magex/viz/colour.hpp"

namespace magex::viz {
namespace {

// A label grid from rows of digits ('.' = no segment); nodes 0..max label with dummy centres.
seg::RegionGraph from_rows(const std::vector<std::string>& rows) {
  seg::RegionGraph graph;
  graph.height = static_cast<int>(rows.size());
  graph.width = static_cast<int>(rows.front().size());
  int max_label = -1;
  for (const std::string& row : rows) {
    for (const char ch : row) {
      const int label = ch == '.' ? -1 : ch - '0';
      graph.labels.push_back(label);
      max_label = std::max(max_label, label);
    }
  }
  for (int i = 0; i <= max_label; ++i) graph.nodes.push_back({i, Cell{0, 0}, 1});
  return graph;
}

void expect_proper(const seg::RegionGraph& graph, const std::vector<int>& colours) {
  ASSERT_EQ(colours.size(), graph.nodes.size());
  for (const int c : colours) {
    EXPECT_GE(c, 0);
    EXPECT_LT(c, kNumSegmentColours);
  }
  for (const auto& [a, b] : touching_segments(graph)) {
    EXPECT_NE(colours[static_cast<std::size_t>(a)], colours[static_cast<std::size_t>(b)])
        << "segments " << a << " and " << b << " touch";
  }
  for (const auto& e : graph.edges) {
    EXPECT_NE(colours[static_cast<std::size_t>(e.source)],
              colours[static_cast<std::size_t>(e.target)])
        << "edge " << e.source << "-" << e.target;
  }
}

TEST(TouchingSegments, FindsSideAndDiagonalNeighboursOnce) {
  const seg::RegionGraph graph = from_rows({
      "001.",
      "0.1.",
      "2..3",
  });
  // 0-1 side by side, 0-2 one above the other, 2-? none else; 1-3 diagonal only.
  EXPECT_THAT(touching_segments(graph),
              ::testing::ElementsAre(std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 3}));
}

TEST(AssignSegmentColours, NeighboursGetDifferentColours) {
  const seg::RegionGraph graph = from_rows({
      "0011223",
      "0411253",
      "4466553",
      "7788993",
  });
  expect_proper(graph, assign_segment_colours(graph));
}

TEST(AssignSegmentColours, GraphEdgesAlsoSeparateColours) {
  seg::RegionGraph graph = from_rows({"0.1.2.3.4.5.6.7.8.9"});
  for (int i = 1; i < 10; ++i) graph.edges.push_back({0, i, 1.0, 0.5});
  graph.edges.push_back({3, 7, 1.0, 0.5});
  const std::vector<int> colours = assign_segment_colours(graph);
  expect_proper(graph, colours);
  // Segments that neither touch nor share an edge still spread over the palette.
  EXPECT_GE(std::set<int>(colours.begin(), colours.end()).size(), 10u);
}

TEST(AssignSegmentColours, IsDeterministicAndSurvivesMoreNeighboursThanColours) {
  seg::RegionGraph graph = from_rows({"0123456789", "0123456789"});
  for (int i = 0; i < 10; ++i) graph.nodes.push_back({10 + i, Cell{0, 0}, 1});
  for (int i = 1; i < 20; ++i) {
    for (int j = 0; j < i; ++j) graph.edges.push_back({j, i, 1.0, 0.5});
  }
  const std::vector<int> first = assign_segment_colours(graph);
  EXPECT_EQ(first, assign_segment_colours(graph));
  ASSERT_EQ(first.size(), 20u);
  // A 20-clique with 12 colours: every colour used, none more than twice.
  std::vector<int> counts(kNumSegmentColours, 0);
  for (const int c : first) ++counts[static_cast<std::size_t>(c)];
  for (const int n : counts) {
    EXPECT_GE(n, 1);
    EXPECT_LE(n, 2);
  }
}

TEST(Colours, AgentColoursAreTenDistinctColoursThatCycle) {
  std::set<std::string> seen;
  for (int i = 0; i < kNumAgentColours; ++i) seen.insert(to_string(agent_colour(i)));
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_EQ(agent_colour(10), agent_colour(0));
  EXPECT_EQ(agent_colour(-1), agent_colour(9));
  EXPECT_EQ(to_string(agent_colour(0)), "#1f77b4");
  // Well separated: every pair differs by at least 40 in some channel.
  for (int i = 0; i < kNumAgentColours; ++i) {
    for (int j = 0; j < i; ++j) {
      const Colour a = agent_colour(i);
      const Colour b = agent_colour(j);
      const int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
      EXPECT_GE(d, 40) << i << " vs " << j;
    }
  }
}

TEST(Colours, SegmentPaletteIsDistinctAndLightEnoughForDarkMarks) {
  std::set<std::string> seen;
  for (int i = 0; i < kNumSegmentColours; ++i) {
    const Colour c = segment_colour(i);
    seen.insert(to_string(c));
    EXPECT_GT(0.299 * c.r + 0.587 * c.g + 0.114 * c.b, 140.0) << to_string(c);
    EXPECT_NE(c, kUnlabelledColour);
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kNumSegmentColours));
  EXPECT_EQ(segment_colour(kNumSegmentColours), segment_colour(0));
}

}  // namespace
}  // namespace magex::viz
