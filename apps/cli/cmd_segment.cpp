// SPDX-License-Identifier: MIT
// `magex segment`: segments one map (Algorithm 1 or the distance-transform reference), builds
// the region graph, and writes labels.png, graph.json, map.pgm, segments.png and manifest.json.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/map/map_io.hpp"
#include "magex/seg/evaluation.hpp"
#include "magex/seg/graph_io.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"
#include "magex/viz/render.hpp"

namespace magex::cli {

namespace {

struct SegmentOptions {
  exp::MapSource source;
  exp::SegmentationSettings settings;
  std::string out;
};

void run(const SegmentOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  exp::Manifest manifest;
  manifest.command = "segment";
  manifest.command_line = command_line();
  manifest.started_utc = exp::utc_now_iso8601();
  o.settings.validate();
  const seg::SegmenterConfig& config = o.settings.segmenter_config;
  const auto segmenter = seg::make_segmenter(o.settings.segmenter, config);
  const exp::LoadedMap loaded = exp::load_map(o.source);
  const auto out_dir = prepare_out_dir(o.out, "segment");

  const auto t0 = std::chrono::steady_clock::now();
  const seg::Segmentation segmentation = segmenter->segment(loaded.map);
  const auto t1 = std::chrono::steady_clock::now();
  seg::RegionGraph graph = seg::build_region_graph(loaded.map, segmentation, o.settings.graph);
  const auto t2 = std::chrono::steady_clock::now();
  o.settings.annotate(graph, segmenter->name());
  const double seg_s = std::chrono::duration<double>(t1 - t0).count();
  const double graph_s = std::chrono::duration<double>(t2 - t1).count();
  const seg::SegmentVisibility visibility =
      seg::segment_visibility(loaded.map, segmentation, config.sensor_range_cells);

  exp::write_segmentation_files(out_dir, loaded.name, loaded.map, graph);

  std::printf("map        %s (%d x %d cells, %zu free)\n", loaded.name.c_str(),
              loaded.map.width(), loaded.map.height(), loaded.map.count_free());
  std::printf("segmenter  %s: %d segments, %zu edges\n", segmenter->name().c_str(),
              graph.num_nodes(), graph.edges.size());
  std::printf("visible    from the centre with a %d-cell lidar: mean %.3f, worst %.3f\n",
              config.sensor_range_cells, visibility.mean, visibility.worst);
  std::printf("time       segmentation %.1f ms, graph %.1f ms\n", seg_s * 1e3, graph_s * 1e3);
  std::printf("output     %s/{labels.png,graph.json,map.pgm,segments.png,manifest.json}\n",
              out_dir.string().c_str());

  manifest.config = o.settings.segmenter_json();
  manifest.config["segmenter"] = segmenter->name();
  manifest.config["map"] = o.source.path ? o.source.path->string() : std::string("(generated)");
  manifest.config["map_name"] = loaded.name;
  manifest.config["map_cells"] = {loaded.map.width(), loaded.map.height()};
  manifest.config["downsample"] = o.source.prepare.downsample;
  manifest.config["crop"] = o.source.prepare.crop;
  manifest.config["map_seed"] = o.source.floorplan_seed;
  manifest.config["segments"] = graph.num_nodes();
  manifest.config["visible_fraction_mean"] = visibility.mean;
  manifest.config["visible_fraction_worst"] = visibility.worst;
  manifest.stages["segmentation"] = seg_s;
  manifest.stages["graph"] = graph_s;
  manifest.finished_utc = exp::utc_now_iso8601();
  manifest.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  exp::write_manifest(out_dir, manifest);
}

void add_segment_command(CLI::App& parent) {
  auto options = std::make_shared<SegmentOptions>();
  CLI::App* app = parent.add_subcommand(
      "segment",
      "segment a map into regions and write labels.png, graph.json, map.pgm and a picture");
  add_map_options(*app, options->source);
  add_segmentation_options(*app, options->settings);
  app->add_option("--out", options->out, "output folder (default runs/segment-<utc time>)")
      ->type_name("DIR");
  app->callback([options] { run(*options); });
}

const CommandRegistrar registrar("segment", add_segment_command);

}  // namespace
}  // namespace magex::cli
