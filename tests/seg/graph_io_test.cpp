// SPDX-License-Identifier: MIT
#include "magex/seg/graph_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"
#include "seg_test_util.hpp"
#include "test_support.hpp"

namespace magex::seg {
namespace {

using ::testing::HasSubstr;

TEST(LabelColours, EncodeAndDecodeUseAllThreeChannels) {
  EXPECT_EQ(encode_label(-1), (std::array<std::uint8_t, 3>{0, 0, 0}));
  EXPECT_EQ(encode_label(0), (std::array<std::uint8_t, 3>{1, 0, 0}));
  EXPECT_EQ(encode_label(255), (std::array<std::uint8_t, 3>{0, 1, 0}));
  EXPECT_EQ(encode_label(65535), (std::array<std::uint8_t, 3>{0, 0, 1}));
  for (int id : {-1, 0, 1, 254, 255, 256, 65534, 65535, 70000, kMaxLabelId}) {
    const auto c = encode_label(id);
    EXPECT_EQ(decode_label(c[0], c[1], c[2]), id);
  }
  // Colours sharing a channel are different labels.
  EXPECT_NE(decode_label(1, 0, 0), decode_label(1, 1, 0));
  EXPECT_NE(decode_label(0, 7, 0), decode_label(0, 7, 3));
}

TEST(LabelsPng, RoundTrips) {
  const auto dir = magex::testing::make_temp_dir("labels");
  const std::vector<int> labels{-1, 0, 255, 256, 65535, 70000};
  write_labels_png(dir / "labels.png", 3, 2, labels);
  const LabelImage back = read_labels_png(dir / "labels.png");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.labels, labels);
}

TEST(GraphJson, RoundTripsAGraph) {
  const map::GridMap m = testing::floorplan(70, 50, 5);
  RegionGraph g = build_region_graph(m, make_segmenter("art", {})->segment(m));
  g.segmenter = "art";
  const auto dir = magex::testing::make_temp_dir("graph");
  write_graph_json(dir / "graph.json", g);
  const RegionGraph back = read_graph_json(dir / "graph.json");
  ASSERT_EQ(back.num_nodes(), g.num_nodes());
  for (int i = 0; i < g.num_nodes(); ++i) {
    EXPECT_EQ(back.nodes[static_cast<std::size_t>(i)].centre, g.nodes[static_cast<std::size_t>(i)].centre);
    EXPECT_EQ(back.nodes[static_cast<std::size_t>(i)].cells, g.nodes[static_cast<std::size_t>(i)].cells);
  }
  ASSERT_EQ(back.edges.size(), g.edges.size());
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    EXPECT_EQ(back.edges[e].source, g.edges[e].source);
    EXPECT_EQ(back.edges[e].target, g.edges[e].target);
    EXPECT_DOUBLE_EQ(back.edges[e].distance, g.edges[e].distance);
    EXPECT_DOUBLE_EQ(back.edges[e].weight, g.edges[e].weight);
  }
  EXPECT_EQ(back.segmenter, "art");
  EXPECT_EQ(back.width, 70);
  EXPECT_EQ(back.height, 50);
  EXPECT_DOUBLE_EQ(back.params.at("distance_threshold"), 0.15);
  // The key names are the contract of FORMATS.md.
  const std::string text = read_file(dir / "graph.json");
  for (const char* key : {"\"nodes\"", "\"id\"", "\"x\"", "\"y\"", "\"cells\"", "\"edges\"",
                          "\"source\"", "\"target\"", "\"distance\"", "\"weight\"", "\"params\""}) {
    EXPECT_THAT(text, HasSubstr(key));
  }
}

void expect_bad_graph(const std::string& json, const std::string& message) {
  const auto dir = magex::testing::make_temp_dir("badgraph");
  const auto path = dir / "graph.json";
  write_file_atomic(path, json);
  try {
    read_graph_json(path);
    FAIL() << "expected InputError for " << json;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    EXPECT_THAT(e.what(), HasSubstr(message)) << json;
  }
}

TEST(GraphJson, RejectsMalformedFiles) {
  expect_bad_graph("{\"nodes\": [", "malformed JSON");
  expect_bad_graph("[]", "expected a JSON object");
  expect_bad_graph("{\"edges\": []}", "missing field 'nodes'");
  expect_bad_graph("{\"nodes\": [{\"id\": 0, \"x\": 1, \"cells\": 3}], \"edges\": []}",
                   "nodes[0]: missing field 'y'");
  expect_bad_graph("{\"nodes\": [{\"id\": 1, \"x\": 1, \"y\": 1, \"cells\": 3}], \"edges\": []}",
                   "nodes[0].id: expected 0");
  expect_bad_graph("{\"nodes\": [{\"id\": 0, \"x\": \"a\", \"y\": 1, \"cells\": 3}], \"edges\": []}",
                   "nodes[0].x: expected an integer");
  const std::string two =
      "{\"nodes\": [{\"id\": 0, \"x\": 1, \"y\": 1, \"cells\": 3}, {\"id\": 1, \"x\": 2, \"y\": 1, "
      "\"cells\": 3}], \"edges\": [";
  expect_bad_graph(two + "{\"source\": 0, \"target\": 5, \"distance\": 1, \"weight\": 1}]}",
                   "edges[0]: edge 0-5 names a node outside 0..1");
  expect_bad_graph(two + "{\"source\": 1, \"target\": 1, \"distance\": 1, \"weight\": 1}]}",
                   "self-loop");
  expect_bad_graph(two + "{\"source\": 0, \"target\": 1, \"distance\": 1, \"weight\": 2}]}",
                   "edges[0].weight: expected a value in [0, 1]");
  expect_bad_graph(two + "{\"source\": 0, \"target\": 1, \"distance\": 1}]}",
                   "edges[0]: missing field 'weight'");
}

TEST(GraphJson, MissingFileIsAnInputError) {
  EXPECT_THROW(read_graph_json("/nonexistent/graph.json"), InputError);
  EXPECT_THROW(read_labels_png("/nonexistent/labels.png"), InputError);
}

}  // namespace
}  // namespace magex::seg
