// SPDX-License-Identifier: MIT
// `magex segment-eval`: every shared map with a ground-truth segmentation, every segmenter:
// precision and recall (Bormann et al. 2016), segments per room, the share of each segment the
// lidar sees from its centre, and the time; a Markdown table on stdout, results.csv and
// results.md in the output folder.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/version.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"
#include "magex/seg/evaluation.hpp"
#include "magex/seg/region_graph_builder.hpp"
#include "magex/seg/segmenter.hpp"
#include "params_cli.hpp"

namespace magex::cli {

namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  std::string maps_dir = "../shared/maps";
  int downsample = 6;
  bool crop = true;
  std::vector<std::string> segmenters = {"art", "art-resplit", "distance"};
  double resplit_fraction = 0.9;
  int repeats = 3;
  exp::SegmentationSettings settings;  ///< the segmenter's and the graph's rows (not the name)
  std::string out;
};

struct Row {
  std::string map;
  std::string segmenter;
  int width = 0;
  int height = 0;
  std::size_t free_cells = 0;
  seg::SegmentationScore score;
  int segments = 0;
  double visible_mean = 0.0;
  double visible_worst = 0.0;
  double seg_ms = 0.0;
  double graph_ms = 0.0;
};

// "art-resplit" is the ART segmenter with re-splitting by visibility.
std::unique_ptr<seg::Segmenter> make(const std::string& name, const EvalOptions& o) {
  seg::SegmenterConfig c = o.settings.segmenter_config;
  if (name == "art-resplit") {
    c.resplit_min_visible_fraction = o.resplit_fraction;
    return seg::make_segmenter("art", c);
  }
  return seg::make_segmenter(name, c);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string fmt(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string markdown(const std::vector<Row>& rows, const std::vector<std::string>& segmenters) {
  std::ostringstream md;
  md << "| map | cells | segmenter | rooms | segments | segments/room | precision | recall | "
        "visible mean | visible worst | time ms |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    md << "| " << r.map << " | " << r.width << "x" << r.height << " | " << r.segmenter << " | "
       << r.score.num_rooms << " | " << r.segments << " | " << fmt(r.score.segments_per_room(), 2)
       << " | " << fmt(r.score.precision, 3) << " | " << fmt(r.score.recall, 3) << " | "
       << fmt(r.visible_mean, 3) << " | " << fmt(r.visible_worst, 3) << " | "
       << fmt(r.seg_ms + r.graph_ms, 1) << " |\n";
  }
  for (const std::string& s : segmenters) {
    double n = 0, spr = 0, p = 0, rc = 0, vm = 0, vw = 1.0, t = 0;
    for (const Row& r : rows) {
      if (r.segmenter != s) continue;
      ++n;
      spr += r.score.segments_per_room();
      p += r.score.precision;
      rc += r.score.recall;
      vm += r.visible_mean;
      vw = std::min(vw, r.visible_worst);
      t += r.seg_ms + r.graph_ms;
    }
    if (n == 0) continue;
    md << "| **mean** | | **" << s << "** | | | " << fmt(spr / n, 2) << " | " << fmt(p / n, 3)
       << " | " << fmt(rc / n, 3) << " | " << fmt(vm / n, 3) << " | " << fmt(vw, 3) << " (min) | "
       << fmt(t / n, 1) << " |\n";
  }
  return md.str();
}

void run(const EvalOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  exp::Manifest manifest;
  manifest.command = "segment-eval";
  manifest.command_line = command_line();
  manifest.started_utc = exp::utc_now_iso8601();
  o.settings.validate();
  if (o.repeats < 1) throw ConfigError("repeats", std::to_string(o.repeats), "must be >= 1");
  for (const std::string& s : o.segmenters) make(s, o);  // unknown names fail before any work
  const fs::path maps_dir = fs::path(o.maps_dir);
  std::error_code ec;
  if (!fs::is_directory(maps_dir, ec)) {
    throw InputError(maps_dir.string(), "not a folder; expected the shared maps folder");
  }
  std::vector<std::string> names;
  const std::string suffix = "_gt_segmentation.png";
  for (const auto& entry : fs::directory_iterator(maps_dir)) {
    const std::string file = entry.path().filename().string();
    if (file.size() > suffix.size() && file.ends_with(suffix)) {
      const std::string name = file.substr(0, file.size() - suffix.size());
      if (fs::exists(maps_dir / (name + ".png"))) names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) {
    throw InputError(maps_dir.string(), "no *_gt_segmentation.png with a matching map found");
  }
  const auto out_dir = prepare_out_dir(o.out, "segment-eval");

  map::MapPrepareConfig prepare;
  prepare.downsample = o.downsample;
  prepare.crop = o.crop;
  prepare.validate();
  std::vector<Row> rows;
  const std::string header =
      "map,segmenter,width,height,free_cells,rooms,segments,segments_per_room,precision,recall,"
      "visible_mean,visible_worst,segmentation_ms,graph_ms";
  write_file_atomic(out_dir / "results.csv", header + "\n");
  for (const std::string& name : names) {
    const fs::path map_path = maps_dir / (name + ".png");
    const fs::path gt_path = maps_dir / (name + suffix);
    const map::GridMap raw = map::read_map(map_path);
    const map::GridMap working = map::prepare_map(raw, prepare, map_path.string());
    const std::vector<int> rooms = seg::ground_truth_on_map(
        map::read_gray_image(gt_path), raw, prepare, seg::GroundTruthConfig{}, gt_path.string());
    if (rooms.size() != working.size()) {
      throw InputError(gt_path.string(), "ground truth pooled to " + std::to_string(rooms.size()) +
                                             " cells, the map has " +
                                             std::to_string(working.size()));
    }
    for (const std::string& s : o.segmenters) {
      const auto segmenter = make(s, o);
      std::vector<double> seg_times;
      std::vector<double> graph_times;
      seg::Segmentation segmentation;
      for (int k = 0; k < o.repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        segmentation = segmenter->segment(working);
        const auto t1 = std::chrono::steady_clock::now();
        const seg::RegionGraph g = seg::build_region_graph(working, segmentation, o.settings.graph);
        const auto t2 = std::chrono::steady_clock::now();
        seg_times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        graph_times.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      }
      Row row;
      row.map = name;
      row.segmenter = s;
      row.width = working.width();
      row.height = working.height();
      row.free_cells = working.count_free();
      row.score = seg::score_segmentation(segmentation.labels, rooms);
      row.segments = segmentation.num_segments();
      const seg::SegmentVisibility v = seg::segment_visibility(
          working, segmentation, o.settings.segmenter_config.sensor_range_cells);
      row.visible_mean = v.mean;
      row.visible_worst = v.worst;
      row.seg_ms = median(seg_times);
      row.graph_ms = median(graph_times);
      append_line_durable(
          out_dir / "results.csv",
          row.map + "," + row.segmenter + "," + std::to_string(row.width) + "," +
              std::to_string(row.height) + "," + std::to_string(row.free_cells) + "," +
              std::to_string(row.score.num_rooms) + "," + std::to_string(row.segments) + "," +
              fmt(row.score.segments_per_room(), 4) + "," + fmt(row.score.precision, 4) + "," +
              fmt(row.score.recall, 4) + "," + fmt(row.visible_mean, 4) + "," +
              fmt(row.visible_worst, 4) + "," + fmt(row.seg_ms, 3) + "," + fmt(row.graph_ms, 3));
      rows.push_back(row);
    }
  }
  const std::string md = markdown(rows, o.segmenters);
  std::fputs(md.c_str(), stdout);
  write_file_atomic(out_dir / "results.md",
                    "Produced by: `" + command_line() + "`\n\nHost: " + host_description() +
                        "\n\n" + md);
  manifest.config = o.settings.segmenter_json();
  manifest.config["maps_dir"] = maps_dir.string();
  manifest.config["maps"] = names;
  manifest.config["segmenters"] = o.segmenters;
  manifest.config["downsample"] = o.downsample;
  manifest.config["crop"] = o.crop;
  manifest.config["resplit_fraction"] = o.resplit_fraction;
  manifest.config["repeats"] = o.repeats;
  manifest.finished_utc = exp::utc_now_iso8601();
  manifest.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  exp::write_manifest(out_dir, manifest);
}

void add_segment_eval_command(CLI::App& parent) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* app = parent.add_subcommand(
      "segment-eval",
      "score every segmenter against the ground truth of every shared map; writes results.csv, "
      "results.md");
  app->add_option("--maps-dir", options->maps_dir,
                  "folder with X.png and X_gt_segmentation.png")
      ->type_name("DIR")
      ->capture_default_str();
  app->add_option("--downsample", options->downsample, "integer factor, min-pooled")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app->add_flag("!--no-crop", options->crop, "keep the full image instead of its content box");
  app->add_option("--segmenters", options->segmenters,
                  "segmenters to score: art, distance, and art-resplit (art with --resplit-fraction)")
      ->delimiter(',')
      ->capture_default_str();
  app->add_option("--resplit-fraction", options->resplit_fraction,
                  "visible share art-resplit splits to")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--repeats", options->repeats, "timing repeats (median reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  // The segmentation table's rows but the segmenter's name (--segmenters names them) and
  // --seg-resplit (--resplit-fraction sets it for art-resplit).
  add_params(*app, exp::segmentation_params(), options->settings,
             ParamFilter{.reader = "", .only = {}, .except = {"segmenter", "seg-resplit"}});
  app->add_option("--out", options->out, "output folder (default runs/segment-eval-<utc time>)")
      ->type_name("DIR");
  app->callback([options] { run(*options); });
}

const CommandRegistrar registrar("segment-eval", add_segment_eval_command);

}  // namespace
}  // namespace magex::cli
