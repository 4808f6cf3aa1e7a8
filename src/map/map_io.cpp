// SPDX-License-Identifier: MIT
#include "magex/map/map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "map/detail/image_detail.hpp"

namespace magex::map {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

enum class YamlMode { kTrinary, kScale, kRaw };

/// Reads the keys of a ROS map_server YAML file, each with a message naming file, key and line.
class MapYaml {
 public:
  explicit MapYaml(const fs::path& path) : path_(path), name_(path.string()) {
    const std::string text = read_file(path, 1u << 20);
    try {
      root_ = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InputError(name_, "invalid yaml: " + e.msg, e.mark.line + 1, e.mark.column + 1);
    }
    if (!root_.IsMap()) {
      throw InputError(name_,
                       "expected a yaml mapping with the keys image, resolution, origin, "
                       "negate, occupied_thresh and free_thresh");
    }
  }

  const std::string& name() const { return name_; }

  YAML::Node required(const std::string& key, const std::string& expectation) const {
    const YAML::Node node = root_[key];
    if (!node || node.IsNull()) {
      throw InputError(name_, "missing key '" + key + "', expected " + expectation);
    }
    return node;
  }

  [[noreturn]] void bad_value(const YAML::Node& node, const std::string& key,
                              const std::string& expectation) const {
    std::string found;
    if (node.IsScalar()) {
      found = "'" + node.Scalar() + "'";
    } else if (node.IsSequence()) {
      found = "a list of " + std::to_string(node.size()) + " items";
    } else {
      found = "a mapping";
    }
    throw InputError(name_, "key '" + key + "': expected " + expectation + ", found " + found,
                     node.Mark().line + 1, node.Mark().column + 1);
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (node.IsScalar()) {
      try {
        const double value = node.as<double>();
        if (std::isfinite(value))
          return value;
      } catch (const YAML::Exception&) {
        // Reported below with the value found.
      }
    }
    bad_value(node, key, "a number");
  }

  double number(const std::string& key) const { return number(required(key, "a number"), key); }

  /// A number in [lo, hi].
  double number_in(const std::string& key, double lo, double hi) const {
    const YAML::Node node = required(key, "a number");
    const double value = number(node, key);
    if (value < lo || value > hi) {
      bad_value(node, key, "a number in [" + format_number(lo) + ", " + format_number(hi) + "]");
    }
    return value;
  }

  std::string text(const std::string& key) const {
    const YAML::Node node = required(key, "a string");
    if (!node.IsScalar() || node.Scalar().empty())
      bad_value(node, key, "a non-empty string");
    return node.Scalar();
  }

  bool negate() const {
    const YAML::Node node = required("negate", "0 or 1");
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      if (s == "0" || s == "false")
        return false;
      if (s == "1" || s == "true")
        return true;
    }
    bad_value(node, "negate", "0 or 1");
  }

  YamlMode mode() const {
    const YAML::Node node = root_["mode"];
    if (!node || node.IsNull())
      return YamlMode::kTrinary;  // map_server's default
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      if (s == "trinary")
        return YamlMode::kTrinary;
      if (s == "scale")
        return YamlMode::kScale;
      if (s == "raw")
        return YamlMode::kRaw;
    }
    bad_value(node, "mode", "trinary, scale or raw");
  }

  /// origin: [x, y, yaw].
  std::array<double, 3> origin() const {
    const YAML::Node node = required("origin", "a list [x, y, yaw]");
    if (!node.IsSequence() || node.size() != 3)
      bad_value(node, "origin", "a list [x, y, yaw]");
    std::array<double, 3> out{};
    for (std::size_t i = 0; i < 3; ++i)
      out[i] = number(node[i], "origin");
    return out;
  }

  /// The image path, relative paths resolved against the yaml file's folder.
  fs::path image() const {
    const std::string value = text("image");
    fs::path image_path(value);
    if (image_path.is_relative())
      image_path = path_.parent_path() / image_path;
    std::error_code ec;
    if (!fs::is_regular_file(image_path, ec)) {
      throw InputError(name_, "key 'image': file '" + value + "' not found (looked for " +
                                  image_path.string() + ")");
    }
    return image_path;
  }

 private:
  fs::path path_;
  std::string name_;
  YAML::Node root_;
};

GridMap read_map_yaml(const fs::path& path) {
  const MapYaml yaml(path);
  const fs::path image_path = yaml.image();
  const double resolution = yaml.number("resolution");
  if (!(resolution > 0.0)) {
    yaml.bad_value(yaml.required("resolution", "a number"), "resolution", "a number > 0");
  }
  const std::array<double, 3> origin = yaml.origin();
  const bool negate = yaml.negate();
  const double occupied_thresh = yaml.number_in("occupied_thresh", 0.0, 1.0);
  const double free_thresh = yaml.number_in("free_thresh", 0.0, 1.0);
  const YamlMode mode = yaml.mode();

  // map_server averages the colour channels (alpha excluded) rather than taking the luma.
  const std::string bytes = read_file(image_path);
  std::vector<double> mean;
  int width = 0;
  int height = 0;
  if (detail::looks_like_png(bytes)) {
    const RgbImage rgb = detail::decode_png_rgb(image_path.string(), bytes);
    width = rgb.width;
    height = rgb.height;
    mean.resize(rgb.pixels.size() / 3);
    for (std::size_t i = 0; i < mean.size(); ++i) {
      mean[i] = (rgb.pixels[3 * i] + rgb.pixels[3 * i + 1] + rgb.pixels[3 * i + 2]) / 3.0;
    }
  } else {
    const GrayImage gray = detail::decode_gray_image(image_path.string(), bytes);
    width = gray.width;
    height = gray.height;
    mean.assign(gray.pixels.begin(), gray.pixels.end());
  }

  GridMap map(width, height, Occupancy::kObstacle);
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    const double v = negate ? 255.0 - mean[i] : mean[i];
    bool is_free = false;
    if (mode == YamlMode::kRaw) {
      // The pixel value is the occupancy value itself; 0 is free.
      is_free = v < 1.0;
    } else {
      const double p = (255.0 - v) / 255.0;
      if (p > occupied_thresh) {
        is_free = false;
      } else if (p < free_thresh) {
        is_free = true;
      } else {
        ++unknown;  // unknown (trinary) or partly occupied (scale): not safe to drive through
      }
    }
    if (is_free)
      map.set(i, Occupancy::kFree);
  }
  if (unknown > 0) {
    log_warning(yaml.name() + ": " + std::to_string(unknown) + " unknown cells read as obstacle");
  }
  map.set_resolution_m(resolution);
  map.set_origin_m(origin[0], origin[1]);
  if (origin[2] != 0.0) {
    log_warning(yaml.name() + ": origin yaw " + format_number(origin[2]) +
                " rad ignored; the map is used unrotated");
  }
  return map;
}

}  // namespace

void MapReadConfig::validate() const {
  if (free_threshold < 1 || free_threshold > 255) {
    throw ConfigError("free_threshold", std::to_string(free_threshold), "must be in 1..255");
  }
}

GridMap threshold_image(const GrayImage& image, int free_threshold) {
  GridMap map(image.width, image.height, Occupancy::kObstacle);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    if (image.pixels[i] >= free_threshold)
      map.set(i, Occupancy::kFree);
  }
  return map;
}

GrayImage to_gray_image(const GridMap& map) {
  GrayImage image;
  image.width = map.width();
  image.height = map.height();
  image.pixels.resize(map.size());
  for (std::size_t i = 0; i < map.size(); ++i)
    image.pixels[i] = map.is_free(i) ? 255 : 0;
  return image;
}

void write_map(const fs::path& path, const GridMap& map) {
  const std::string ext = lower_extension(path);
  if (ext != ".png" && ext != ".pgm") {
    throw InputError(path.string(),
                     "unsupported map extension '" + ext + "', expected .png or .pgm");
  }
  if (map.empty()) {
    throw InputError(path.string(), "cannot write an empty map (" + std::to_string(map.width()) +
                                        " x " + std::to_string(map.height()) + " cells)");
  }
  const GrayImage image = to_gray_image(map);
  if (ext == ".png") {
    write_png_gray(path, image);
  } else {
    write_pgm(path, image);
  }
}

GridMap read_map(const fs::path& path, const MapReadConfig& config) {
  config.validate();
  const std::string ext = lower_extension(path);
  if (ext == ".yaml" || ext == ".yml")
    return read_map_yaml(path);
  return threshold_image(read_gray_image(path), config.free_threshold);
}

}  // namespace magex::map
