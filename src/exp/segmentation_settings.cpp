// SPDX-License-Identifier: MIT
#include "magex/exp/segmentation_settings.hpp"

#include "magex/exp/manifest.hpp"
#include "magex/exp/map_source.hpp"
#include "magex/map/map_io.hpp"
#include "magex/seg/graph_io.hpp"
#include "magex/seg/segmenter.hpp"
#include "magex/viz/render.hpp"

namespace magex::exp {

// The rows leave the fields they do not name at their defaults; GCC before 13 warns of each.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const params::Table<SegmentationSettings>& segmentation_params() {
  using params::Range;
  static const params::Table<SegmentationSettings> table = [] {
    params::Table<SegmentationSettings> t;
    // A name checked by seg::make_segmenter ("unknown segmenter 'x'; known: art, distance").
    t.text(
        {.option = "segmenter",
         .field = "segmenter",
         .help = "segmenter: art (the paper's) or distance",
         .example = "distance"},
        [](auto& c) -> auto& { return c.segmenter; });
    t.number(
        {.option = "seg-density",
         .field = "sampling_density",
         .help = "sigma: share of free cells sampled as dots",
         .range = Range::open_closed(0, 1),
         .example = "0.1"},
        [](auto& c) -> auto& { return c.segmenter_config.sampling_density; });
    t.number(
        {.option = "seg-lower-vigilance",
         .field = "lower_vigilance",
         .help = "lambda: lower ART vigilance",
         .range = Range::open(0, 1),
         .example = "0.7"},
        [](auto& c) -> auto& { return c.segmenter_config.lower_vigilance; });
    t.number(
        {.option = "seg-upper-vigilance",
         .field = "upper_vigilance",
         .help = "gamma: upper ART vigilance",
         .range = Range::open(0, 1),
         .example = "0.2"},
        [](auto& c) -> auto& { return c.segmenter_config.upper_vigilance; });
    t.number(
        {.option = "seg-scale",
         .field = "vigilance_scale_cells",
         .help = "distance at which an ART match value reaches 0",
         .unit = "cells",
         .range = Range::above(0),
         .example = "12"},
        [](auto& c) -> auto& { return c.segmenter_config.vigilance_scale_cells; });
    // A 64-bit seed (text: an integer row holds int64); to_json() records it as a number.
    t.text(
        {.option = "seg-seed",
         .field = "segmenter_seed",
         .help = "seed of the dot sampling, a whole number in [0, 2^64)",
         .example = "3",
         .key = "seed"},
        [](const SegmentationSettings& c) { return std::to_string(c.segmenter_config.seed); },
        [](SegmentationSettings& c, const std::string& text) {
          c.segmenter_config.seed = parse_seed("segmenter_seed", text);
        });
    t.number(
        {.option = "seg-resplit",
         .field = "resplit_min_visible_fraction",
         .help = "split segments less visible than this from their centre; 0 = off",
         .range = Range::closed(0, 1),
         .example = "0.5"},
        [](auto& c) -> auto& { return c.segmenter_config.resplit_min_visible_fraction; });
    t.number(
        {.option = "graph-threshold",
         .field = "distance_threshold",
         .help = "edge sparsity threshold on the normalised centre distance",
         .range = Range::at_least(0),
         .example = "0.3",
         .key = "graph_distance_threshold"},
        [](auto& c) -> auto& { return c.graph.distance_threshold; });
    // The segmenter's tuning: recorded always (the door rows only when not the default, as
    // they were added later), checked here and by the segmenter.
    t.flag(
        {.option = "seg-lower-euclidean-only",
         .field = "lower_needs_line_of_sight",
         .help = "lower ART layer matches on distance alone (the paper's Cri1), without the clear "
                 "line check"},
        [](auto& c) -> auto& { return c.segmenter_config.lower_needs_line_of_sight; },
        /*sets=*/false);
    t.flag(
        {.option = "seg-assign-ignores-doors",
         .field = "assign_respects_doors",
         .help = "grow segments through doors in one pass"},
        [](auto& c) -> auto& { return c.segmenter_config.assign_respects_doors; },
        /*sets=*/false);
    t.number(
        {.option = "seg-sensor-range",
         .field = "segmenter_sensor_range_cells",
         .help = "lidar range for re-splitting and the visible fraction",
         .unit = "cells",
         .range = Range::at_least(1),
         .example = "12",
         .key = "sensor_range_cells"},
        [](auto& c) -> auto& { return c.segmenter_config.sensor_range_cells; });
    t.flag(
        {.option = "seg-centre-at-mean",
         .field = "centre_at_segment_mean",
         .help = "centre = the segment's mean snapped into it (default: the ART centroid)"},
        [](auto& c) -> auto& { return c.segmenter_config.centre_at_segment_mean; });
    t.number(
        {.option = "seg-room-min-area",
         .field = "room_min_area_cells",
         .help = "distance segmenter: least room seed area",
         .unit = "cells",
         .range = Range::at_least(1),
         .example = "8"},
        [](auto& c) -> auto& { return c.segmenter_config.room_min_area_cells; });
    t.number(
        {.option = "seg-room-max-area",
         .field = "room_max_area_cells",
         .help = "distance segmenter: largest counted room seed area (>= --seg-room-min-area)",
         .unit = "cells",
         .range = Range::at_least(1),
         .example = "900"},
        [](auto& c) -> auto& { return c.segmenter_config.room_max_area_cells; });
    t.number(
        {.option = "seg-distance-step",
         .field = "distance_step_cells",
         .help = "distance segmenter: step between the thresholds tried",
         .unit = "cells",
         .cli = false},
        [](auto& c) -> auto& { return c.segmenter_config.distance_step_cells; });
    t.number(
        {.option = "graph-min-rejoin-weight",
         .field = "min_rejoin_weight",
         .help = "least weight of an edge added only to keep the graph connected",
         .key = "graph_min_rejoin_weight",
         .cli = false},
        [](auto& c) -> auto& { return c.graph.min_rejoin_weight; });
    // Door detection (seg::DoorConfig).
    t.flag(
        {.option = "seg-no-doors",
         .field = "door_enabled",
         .help = "skip door detection",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.segmenter_config.door.enabled; }, /*sets=*/false);
    t.number(
        {.option = "seg-door-max-width",
         .field = "door.max_door_width_cells",
         .help = "widest doorway, free cells across",
         .unit = "cells",
         .range = Range::at_least(1),
         .example = "6",
         .key = "door_max_width_cells",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.segmenter_config.door.max_door_width_cells; });
    t.number(
        {.option = "seg-door-min-widening",
         .field = "door.min_widening_cells",
         .help = "clearance rise needed on both sides of a doorway",
         .unit = "cells",
         .range = Range::above(0),
         .example = "2",
         .key = "door_min_widening_cells",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.segmenter_config.door.min_widening_cells; });
    t.number(
        {.option = "seg-door-widening-search",
         .field = "door.widening_search_cells",
         .help = "how far along a doorway's axis its widening is looked for",
         .unit = "cells",
         .range = Range::at_least(1),
         .key = "door_widening_search_cells",
         .recorded_when_default = false,
         .cli = false},
        [](auto& c) -> auto& { return c.segmenter_config.door.widening_search_cells; });
    t.number(
        {.option = "seg-door-neighbourhood",
         .field = "door.neighbourhood_cells",
         .help = "radius of a door site's neighbourhood",
         .unit = "cells",
         .range = Range::at_least(1),
         .key = "door_neighbourhood_cells",
         .recorded_when_default = false,
         .cli = false},
        [](auto& c) -> auto& { return c.segmenter_config.door.neighbourhood_cells; });
    t.number(
        {.option = "seg-door-min-site-angle",
         .field = "door.min_site_angle_deg",
         .help = "least angle between a door site's two wall points",
         .unit = "degrees",
         .range = Range::open_closed(0, 180),
         .key = "door_min_site_angle_deg",
         .recorded_when_default = false,
         .cli = false},
        [](auto& c) -> auto& { return c.segmenter_config.door.min_site_angle_deg; });
    return t;
  }();
  return table;
}
#pragma GCC diagnostic pop

void SegmentationSettings::validate() const {
  segmentation_params().validate(*this);
  (void)seg::make_segmenter(segmenter, segmenter_config);  // validates, and checks the name
  graph.validate();
}

nlohmann::json SegmentationSettings::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  // The identity: every row, less the door rows at their default (added after results were
  // recorded with this object).
  add_settings(out, segmentation_params().identity(*this));
  out["seed"] = segmenter_config.seed;  // the number, not the text of its row
  return out;
}

nlohmann::json SegmentationSettings::segmenter_json() const {
  nlohmann::json out = to_json();
  add_settings(out, segmentation_params().values(*this), /*if_absent=*/true);
  out.erase("segmenter");
  return out;
}

void SegmentationSettings::annotate(seg::RegionGraph& region_graph,
                                    const std::string& segmenter_name) const {
  const auto& c = segmenter_config;
  region_graph.segmenter = segmenter_name;
  region_graph.params["seed"] = static_cast<double>(c.seed);
  region_graph.params["sampling_density"] = c.sampling_density;
  region_graph.params["lower_vigilance"] = c.lower_vigilance;
  region_graph.params["upper_vigilance"] = c.upper_vigilance;
  region_graph.params["vigilance_scale_cells"] = c.vigilance_scale_cells;
  region_graph.params["resplit_min_visible_fraction"] = c.resplit_min_visible_fraction;
}

void write_segmentation_files(const std::filesystem::path& dir, const std::string& map_name,
                              const map::GridMap& map, const seg::RegionGraph& graph) {
  seg::write_labels_png(dir / "labels.png", graph.width, graph.height, graph.labels);
  seg::write_graph_json(dir / "graph.json", graph);
  map::write_map(dir / "map.pgm", map);
  viz::RenderOptions render;
  render.title = map_name + ": " + std::to_string(graph.num_nodes()) + " segments (" +
                 graph.segmenter + ")";
  viz::render_segments(dir / "segments.png", map, graph, render);
}

}  // namespace magex::exp
