// SPDX-License-Identifier: MIT
#include "magex/seg/graph_io.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"

namespace magex::seg {

std::array<std::uint8_t, 3> encode_label(int id) {
  MAGEX_CHECK(id >= -1 && id <= kMaxLabelId);
  const std::uint32_t v = static_cast<std::uint32_t>(id + 1);
  return {static_cast<std::uint8_t>(v & 0xFF), static_cast<std::uint8_t>((v >> 8) & 0xFF),
          static_cast<std::uint8_t>((v >> 16) & 0xFF)};
}

int decode_label(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return static_cast<int>(r) + 256 * static_cast<int>(g) + 65536 * static_cast<int>(b) - 1;
}

map::RgbImage labels_to_rgb(int width, int height, const std::vector<int>& labels) {
  MAGEX_CHECK_EQ(labels.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  map::RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(labels.size() * 3);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto rgb = encode_label(labels[i]);
    image.pixels[3 * i] = rgb[0];
    image.pixels[3 * i + 1] = rgb[1];
    image.pixels[3 * i + 2] = rgb[2];
  }
  return image;
}

void write_labels_png(const std::filesystem::path& path, int width, int height,
                      const std::vector<int>& labels) {
  map::write_png_rgb(path, labels_to_rgb(width, height, labels));
}

LabelImage read_labels_png(const std::filesystem::path& path) {
  const map::RgbImage image = map::read_png_rgb(path);
  LabelImage out;
  out.width = image.width;
  out.height = image.height;
  out.labels.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  for (std::size_t i = 0; i < out.labels.size(); ++i) {
    out.labels[i] =
        decode_label(image.pixels[3 * i], image.pixels[3 * i + 1], image.pixels[3 * i + 2]);
  }
  return out;
}

void write_graph_json(const std::filesystem::path& path, const RegionGraph& graph) {
  nlohmann::ordered_json j;
  j["nodes"] = nlohmann::ordered_json::array();
  for (const RegionNode& n : graph.nodes) {
    j["nodes"].push_back({{"id", n.id}, {"x", n.centre.x}, {"y", n.centre.y}, {"cells", n.cells}});
  }
  j["edges"] = nlohmann::ordered_json::array();
  for (const RegionEdge& e : graph.edges) {
    j["edges"].push_back({{"source", e.source},
                          {"target", e.target},
                          {"distance", e.distance},
                          {"weight", e.weight}});
  }
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  params["segmenter"] = graph.segmenter;
  params["width"] = graph.width;
  params["height"] = graph.height;
  for (const auto& [key, value] : graph.params) {
    if (key == "width" || key == "height") continue;
    params[key] = value;
  }
  j["params"] = params;
  write_file_atomic(path, j.dump(2) + "\n");
}

namespace {

const nlohmann::json& field(const nlohmann::json& object, const char* key,
                            const std::string& where, const std::string& path) {
  if (!object.is_object() || !object.contains(key)) {
    throw InputError(path, where + ": missing field '" + key + "'");
  }
  return object.at(key);
}

int int_field(const nlohmann::json& object, const char* key, const std::string& where,
              const std::string& path) {
  const nlohmann::json& v = field(object, key, where, path);
  if (!v.is_number_integer()) {
    throw InputError(path, where + "." + key + ": expected an integer, found " + v.dump());
  }
  const auto x = v.get<long long>();
  if (x < -(1LL << 31) || x >= (1LL << 31)) {
    throw InputError(path, where + "." + key + ": " + v.dump() + " is out of range");
  }
  return static_cast<int>(x);
}

double number_field(const nlohmann::json& object, const char* key, const std::string& where,
                    const std::string& path) {
  const nlohmann::json& v = field(object, key, where, path);
  if (!v.is_number()) {
    throw InputError(path, where + "." + key + ": expected a number, found " + v.dump());
  }
  return v.get<double>();
}

}  // namespace

RegionGraph read_graph_json(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = read_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(p, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(p, "expected a JSON object at the top level");
  RegionGraph g;
  const nlohmann::json& nodes = field(j, "nodes", "graph", p);
  if (!nodes.is_array()) throw InputError(p, "nodes: expected an array");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = "nodes[" + std::to_string(i) + "]";
    RegionNode n;
    n.id = int_field(nodes[i], "id", where, p);
    if (n.id != static_cast<int>(i)) {
      throw InputError(p, where + ".id: expected " + std::to_string(i) + " (ids 0..n-1 in order), found " +
                              std::to_string(n.id));
    }
    n.centre = {int_field(nodes[i], "x", where, p), int_field(nodes[i], "y", where, p)};
    n.cells = int_field(nodes[i], "cells", where, p);
    if (n.cells < 1) throw InputError(p, where + ".cells: expected >= 1, found " + std::to_string(n.cells));
    g.nodes.push_back(n);
  }
  const nlohmann::json& edges = field(j, "edges", "graph", p);
  if (!edges.is_array()) throw InputError(p, "edges: expected an array");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string where = "edges[" + std::to_string(i) + "]";
    RegionEdge e;
    e.source = int_field(edges[i], "source", where, p);
    e.target = int_field(edges[i], "target", where, p);
    e.distance = number_field(edges[i], "distance", where, p);
    e.weight = number_field(edges[i], "weight", where, p);
    const int n = g.num_nodes();
    if (e.source < 0 || e.source >= n || e.target < 0 || e.target >= n) {
      throw InputError(p, where + ": edge " + std::to_string(e.source) + "-" +
                              std::to_string(e.target) + " names a node outside 0.." +
                              std::to_string(n - 1));
    }
    if (e.source == e.target) {
      throw InputError(p, where + ": self-loop at node " + std::to_string(e.source));
    }
    if (!(e.weight >= 0.0 && e.weight <= 1.0)) {
      throw InputError(p, where + ".weight: expected a value in [0, 1], found " +
                              edges[i].at("weight").dump());
    }
    if (!(e.distance >= 0.0) || !std::isfinite(e.distance)) {
      throw InputError(p, where + ".distance: expected a finite value >= 0, found " +
                              edges[i].at("distance").dump());
    }
    g.edges.push_back(e);
  }
  if (j.contains("params")) {
    const nlohmann::json& params = j.at("params");
    if (!params.is_object()) throw InputError(p, "params: expected an object");
    for (const auto& [key, value] : params.items()) {
      if (key == "segmenter" && value.is_string()) {
        g.segmenter = value.get<std::string>();
      } else if (key == "width" && value.is_number_integer()) {
        g.width = value.get<int>();
      } else if (key == "height" && value.is_number_integer()) {
        g.height = value.get<int>();
      } else if (value.is_number()) {
        g.params[key] = value.get<double>();
      }
    }
  }
  return g;
}

}  // namespace magex::seg
