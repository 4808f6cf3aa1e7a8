// SPDX-License-Identifier: MIT
#include "magex/exp/map_source.hpp"

#include "magex/core/error.hpp"

namespace magex::exp {

void MapSource::validate() const {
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
