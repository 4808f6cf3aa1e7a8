// SPDX-License-Identifier: MIT
#include "magex/exp/map_source.hpp"

#include <charconv>
#include <regex>

#include "magex/core/error.hpp"

namespace magex::exp {

std::uint64_t parse_seed(const std::string& field, const std::string& text) {
  std::uint64_t x = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw ConfigError(field, text, "expected a seed, a whole number in [0, 2^64)");
  return x;
}

// The rows leave the fields they do not name at their defaults; GCC before 13 warns of each.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const params::Table<MapSource>& map_params() {
  using params::Range;
  static const params::Table<MapSource> table = [] {
    params::Table<MapSource> t;
    // The file (empty: generated). Not an identity row: eval records it as each map's "path"
    // (with "(generated)"), a training by the map's name; commands that take several files
    // declare their own list (add_map_options).
    t.text(
        {.option = "map",
         .field = "path",
         .help = "map file: PNG, PGM or ROS map_server YAML (default: a generated office floor "
                 "plan)",
         .identity = false},
        [](const MapSource& c) { return c.path ? c.path->string() : std::string(); },
        [](MapSource& c, const std::string& text) {
          if (text.empty())
            throw ConfigError("path", "''", "expected a map file (PNG, PGM or ROS YAML)");
          c.path = text;
        });
    t.number(
        {.option = "downsample",
         .field = "downsample",
         .help = "integer factor, min-pooled: a cell is an obstacle if any of its pixels is",
         .range = Range::closed(1, 1000),
         .example = "2"},
        [](auto& c) -> auto& { return c.prepare.downsample; });
    t.flag(
        {.option = "crop", .field = "crop", .help = "crop to the free space's bounding box first"},
        [](auto& c) -> auto& { return c.prepare.crop; });
    t.number(
        {.option = "free-threshold",
         .field = "free_threshold",
         .help = "gray level at or above which a pixel is free (PNG/PGM)",
         .range = Range::closed(1, 255),
         .example = "200"},
        [](auto& c) -> auto& { return c.read.free_threshold; });
    // A 64-bit seed (text: an integer row holds int64); recorded as a number by its users.
    t.text(
        {.option = "map-seed",
         .field = "floorplan_seed",
         .help = "seed of the generated floor plan, a whole number in [0, 2^64)",
         .example = "7"},
        [](const MapSource& c) { return std::to_string(c.floorplan_seed); },
        [](MapSource& c, const std::string& text) {
          c.floorplan_seed = parse_seed("floorplan_seed", text);
        });
    t.text(
        {.option = "map-size",
         .field = "map_size",
         .help = "size of the generated floor plan, WIDTHxHEIGHT cells",
         .example = "60x50",
         .key = "floorplan_size"},
        [](const MapSource& c) {
          return std::to_string(c.floorplan.width_cells) + "x" +
                 std::to_string(c.floorplan.height_cells);
        },
        [](MapSource& c, const std::string& text) {
          static const std::regex pattern(R"((\d{1,4})x(\d{1,4}))");
          std::smatch m;
          if (!std::regex_match(text, m, pattern))
            throw ConfigError("map_size", text, "expected WIDTHxHEIGHT in cells, e.g. 120x100");
          c.floorplan.width_cells = std::stoi(m[1]);
          c.floorplan.height_cells = std::stoi(m[2]);
        });
    return t;
  }();
  return table;
}
#pragma GCC diagnostic pop

void MapSource::validate() const {
  map_params().validate(*this);
  read.validate();
  prepare.validate();
  if (!path) floorplan.validate();
}

LoadedMap load_map(const MapSource& source, std::optional<Cell> start) {
  source.validate();
  LoadedMap out;
  map::GridMap raw;
  std::string origin;
  if (source.path) {
    raw = map::read_map(*source.path, source.read);
    out.name = source.path->stem().string();
    origin = source.path->string();
  } else {
    raw = map::generate_floorplan(source.floorplan, source.floorplan_seed);
    out.name = "generated-" + std::to_string(source.floorplan_seed) + "-" +
               std::to_string(source.floorplan.width_cells) + "x" +
               std::to_string(source.floorplan.height_cells);
    origin = out.name;
  }
  if (!start) {
    out.map = map::prepare_map(raw, source.prepare, origin);
    return out;
  }
  map::GridMap working = raw;
  if (source.prepare.crop) {
    working = map::crop(working, map::content_box(working, source.prepare.crop_margin_cells));
  }
  working = map::downsample_min_pool(working, source.prepare.downsample);
  const std::string where = "(" + std::to_string(start->x) + ", " + std::to_string(start->y) + ")";
  if (!working.in_bounds(*start)) {
    throw PlanningError("start " + where + " is off the map '" + origin + "' of " +
                        std::to_string(working.width()) + "x" + std::to_string(working.height()) +
                        " cells");
  }
  if (!working.is_free(*start)) {
    throw PlanningError("start " + where + " is inside a wall of the map '" + origin +
                        "'; expected a free cell");
  }
  out.map = map::keep_component(working, *start);
  return out;
}

}  // namespace magex::exp
