// SPDX-License-Identifier: MIT
#include "magex/exp/segmentation_settings.hpp"

#include "magex/map/map_io.hpp"
#include "magex/seg/graph_io.hpp"
#include "magex/seg/segmenter.hpp"
#include "magex/viz/render.hpp"

namespace magex::exp {

void SegmentationSettings::validate() const {
  (void)seg::make_segmenter(segmenter, segmenter_config);  // validates, and checks the name
  graph.validate();
}

nlohmann::json SegmentationSettings::to_json() const {
  const auto& c = segmenter_config;
  return {
      {"segmenter", segmenter},
      {"sampling_density", c.sampling_density},
      {"lower_vigilance", c.lower_vigilance},
      {"upper_vigilance", c.upper_vigilance},
      {"vigilance_scale_cells", c.vigilance_scale_cells},
      {"lower_needs_line_of_sight", c.lower_needs_line_of_sight},
      {"seed", c.seed},
      {"assign_respects_doors", c.assign_respects_doors},
      {"resplit_min_visible_fraction", c.resplit_min_visible_fraction},
      {"sensor_range_cells", c.sensor_range_cells},
      {"centre_at_segment_mean", c.centre_at_segment_mean},
      {"room_min_area_cells", c.room_min_area_cells},
      {"room_max_area_cells", c.room_max_area_cells},
      {"distance_step_cells", c.distance_step_cells},
      {"graph_distance_threshold", graph.distance_threshold},
      {"graph_min_rejoin_weight", graph.min_rejoin_weight},
  };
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
