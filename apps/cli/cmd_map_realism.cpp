// SPDX-License-Identifier: MIT
// `magex map-realism`: how generated training floor plans compare with the shared dataset. Every
// map of the dataset (empty and furnished, trash-bin and ground-truth files skipped) and the
// empty and furnished variants of generated buildings (map::random_training_floorplan) are
// measured with exp::measure_realism; a table of quartiles on stdout and in realism.md, one row
// per map in realism.csv.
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
#include "magex/exp/map_realism.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "magex/map/map_ops.hpp"

namespace magex::cli {
namespace {

namespace fs = std::filesystem;

struct RealismOptions {
  std::string maps_dir = "../shared/maps";
  bool no_dataset = false;
  int downsample = 6;
  int generated = 40;
  std::uint64_t seed = 1;
  int min_side = 60;
  int max_side = 360;
  bool write_maps = false;
  exp::RealismConfig realism;
  std::string out;
};

struct Row {
  std::string source;   // dataset or generated
  std::string name;     // file stem, or generated-<seed>
  std::string variant;  // empty or furnished
  std::string style;    // generated: office, lab, mixed; dataset: empty
  exp::MapRealism m;
  double loss = -1.0;  // furnished rows with an empty twin: free space lost to furniture
};

std::string fmt(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string csv_row(const Row& r) {
  return r.source + "," + r.name + "," + r.variant + "," + r.style + "," +
         std::to_string(r.m.width_cells) + "," + std::to_string(r.m.height_cells) + "," +
         std::to_string(r.m.free_cells) + "," + fmt(r.m.free_share, 4) + "," +
         std::to_string(r.m.segments) + "," + fmt(r.m.segments_per_1000_free, 3) + "," +
         fmt(r.m.centre_visible_share, 4) + "," + fmt(r.m.isovist_share, 4) + "," +
         fmt(r.m.clearance_cells, 3) + "," + (r.loss >= 0.0 ? fmt(r.loss, 4) : std::string());
}

// The working maps of an empty/furnished pair: both cropped to the empty map's content box and
// downsampled, then each keeps its largest component, so the two have the same cells.
std::pair<map::GridMap, map::GridMap> prepare_pair(const map::GridMap& empty,
                                                   const map::GridMap& furnished, int downsample,
                                                   const std::string& name) {
  const map::Box box = map::content_box(empty, 1);
  const auto prepare = [&](const map::GridMap& m) {
    map::MapPrepareConfig p;
    p.downsample = downsample;
    return map::prepare_map(map::crop(m, box), p, name);
  };
  return {prepare(empty), prepare(furnished)};
}

// Wall black, furniture olive, free white; `scale` pixels per cell.
void write_pair_png(const fs::path& path, const map::GridMap& empty, const map::GridMap& furnished,
                    int scale) {
  map::RgbImage image;
  image.width = empty.width() * scale;
  image.height = empty.height() * scale;
  image.pixels.resize(static_cast<std::size_t>(image.width) *
                      static_cast<std::size_t>(image.height) * 3);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Cell c{x / scale, y / scale};
      const bool wall = !empty.is_free(c);
      const bool furniture = !wall && !furnished.is_free(c);
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                             static_cast<std::size_t>(x)) *
                            3;
      image.pixels[i] = wall ? 0 : (furniture ? 150 : 255);
      image.pixels[i + 1] = wall ? 0 : (furniture ? 150 : 255);
      image.pixels[i + 2] = wall ? 0 : (furniture ? 90 : 255);
    }
  }
  map::write_png_rgb(path, image);
}

struct Group {
  std::string label;
  std::vector<const Row*> rows;
};

std::string cell(const std::vector<const Row*>& rows, double (*value)(const Row&), int digits) {
  std::vector<double> v;
  for (const Row* r : rows) {
    const double x = value(*r);
    if (x >= 0.0)
      v.push_back(x);
  }
  if (v.empty())
    return "-";
  const exp::Quartiles q = exp::quartiles(v);
  return fmt(q.median, digits) + " [" + fmt(q.p25, digits) + ", " + fmt(q.p75, digits) + "]";
}

std::string markdown(const std::vector<Group>& groups, int range) {
  std::ostringstream md;
  md << "Median [25th, 75th percentile] over the maps of each group; lidar range " << range
     << " cells.\n\n";
  md << "| maps | n | cells (w x h) | free share | segments / 1000 free | centre-visible share | "
        "isovist share | clearance (cells) | free space lost to furniture |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Group& g : groups) {
    if (g.rows.empty())
      continue;
    md << "| " << g.label << " | " << g.rows.size() << " | "
       << cell(
              g.rows, [](const Row& r) { return static_cast<double>(r.m.width_cells); }, 0)
       << " x "
       << cell(
              g.rows, [](const Row& r) { return static_cast<double>(r.m.height_cells); }, 0)
       << " | "
       << cell(
              g.rows, [](const Row& r) { return r.m.free_share; }, 3)
       << " | "
       << cell(
              g.rows, [](const Row& r) { return r.m.segments_per_1000_free; }, 2)
       << " | "
       << cell(
              g.rows, [](const Row& r) { return r.m.centre_visible_share; }, 3)
       << " | "
       << cell(
              g.rows, [](const Row& r) { return r.m.isovist_share; }, 3)
       << " | "
       << cell(
              g.rows, [](const Row& r) { return r.m.clearance_cells; }, 2)
       << " | "
       << cell(
              g.rows, [](const Row& r) { return r.loss; }, 3)
       << " |\n";
  }
  return md.str();
}

std::vector<std::string> dataset_maps(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir.string(),
                     "not a folder; expected the shared maps folder (or give "
                     "--no-dataset)");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (ext != ".png" && ext != ".pgm")
      continue;
    if (file.find("_gt_segmentation") != std::string::npos)
      continue;
    if (file.find("_trashbins") != std::string::npos)
      continue;
    files.push_back(file);
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(dir.string(), "no .png or .pgm maps found");
  return files;
}

void run(const RealismOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  exp::Manifest manifest;
  manifest.command = "map-realism";
  manifest.command_line = command_line();
  manifest.started_utc = exp::utc_now_iso8601();
  o.realism.validate();
  if (o.downsample < 1) {
    throw ConfigError("downsample", std::to_string(o.downsample), "must be an integer >= 1");
  }
  if (o.generated < 0) {
    throw ConfigError("generated", std::to_string(o.generated), "must be >= 0");
  }
  (void)map::random_training_floorplan(o.seed, o.min_side, o.max_side);  // checks the sides
  const fs::path maps_dir(o.maps_dir);
  const std::vector<std::string> files =
      o.no_dataset ? std::vector<std::string>{} : dataset_maps(maps_dir);
  const auto out_dir = prepare_out_dir(o.out, "map-realism");
  if (o.write_maps)
    ensure_directory(out_dir / "maps");

  const std::string header =
      "source,name,variant,style,width,height,free_cells,free_share,segments,"
      "segments_per_1000_free,centre_visible_share,isovist_share,clearance_cells,furniture_loss";
  write_file_atomic(out_dir / "realism.csv", header + "\n");
  std::vector<Row> rows;
  rows.reserve(files.size() + 2 * static_cast<std::size_t>(o.generated));
  const auto add = [&](Row row) {
    append_line_durable(out_dir / "realism.csv", csv_row(row));
    rows.push_back(std::move(row));
  };

  const std::string furnished_suffix = "_furnitures";
  for (const std::string& file : files) {
    const fs::path path = maps_dir / file;
    const std::string stem = path.stem().string();
    if (stem.ends_with(furnished_suffix))
      continue;  // measured with its empty twin
    const fs::path twin = maps_dir / (stem + furnished_suffix + path.extension().string());
    const map::GridMap raw = map::read_map(path);
    Row empty{"dataset", stem, "empty", "", {}, -1.0};
    if (std::find(files.begin(), files.end(), twin.filename().string()) != files.end()) {
      const map::GridMap raw_twin = map::read_map(twin);
      if (raw_twin.width() != raw.width() || raw_twin.height() != raw.height()) {
        throw InputError(twin.string(), "furnished map of " + std::to_string(raw_twin.width()) +
                                            " x " + std::to_string(raw_twin.height()) +
                                            " pixels, expected the size of " + path.string());
      }
      const auto [e, f] = prepare_pair(raw, raw_twin, o.downsample, path.string());
      empty.m = exp::measure_realism(e, o.realism);
      add(empty);
      Row furnished{"dataset",
                    stem,
                    "furnished",
                    "",
                    exp::measure_realism(f, o.realism),
                    exp::furniture_loss(e, f)};
      add(furnished);
    } else {
      map::MapPrepareConfig p;
      p.crop = true;
      p.downsample = o.downsample;
      empty.m = exp::measure_realism(map::prepare_map(raw, p, path.string()), o.realism);
      add(empty);
    }
    std::fprintf(stderr, "measured %s\n", stem.c_str());
  }
  for (int k = 0; k < o.generated; ++k) {
    const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
    map::FloorplanConfig config = map::random_training_floorplan(seed, o.min_side, o.max_side);
    config.furnished = false;
    const map::GridMap raw_empty = map::generate_floorplan(config, seed);
    config.furnished = true;
    const map::GridMap raw_furnished = map::generate_floorplan(config, seed);
    const std::string name = "generated-" + std::to_string(seed);
    const auto [e, f] = prepare_pair(raw_empty, raw_furnished, 1, name);
    const std::string style = map::building_style_name(config.style);
    add(Row{"generated", name, "empty", style, exp::measure_realism(e, o.realism), -1.0});
    add(Row{"generated", name, "furnished", style, exp::measure_realism(f, o.realism),
            exp::furniture_loss(e, f)});
    if (o.write_maps)
      write_pair_png(out_dir / "maps" / (name + ".png"), e, f, 4);
  }

  std::vector<Group> groups = {{"dataset, empty", {}},          {"dataset, furnished", {}},
                               {"generated, empty", {}},        {"generated, furnished", {}},
                               {"generated office, empty", {}}, {"generated lab, empty", {}},
                               {"generated mixed, empty", {}}};
  for (const Row& r : rows) {
    const bool dataset = r.source == "dataset";
    const bool empty = r.variant == "empty";
    groups[(dataset ? 0 : 2) + (empty ? 0 : 1)].rows.push_back(&r);
    if (!dataset && empty) {
      const std::size_t s = r.style == "office" ? 4 : (r.style == "lab" ? 5 : 6);
      groups[s].rows.push_back(&r);
    }
  }
  const std::string md = markdown(groups, o.realism.sensor_range_cells);
  std::fputs(md.c_str(), stdout);
  write_file_atomic(out_dir / "realism.md", "Produced by: `" + command_line() +
                                                "`\n\nHost: " + host_description() + "\n\n" + md);
  manifest.config["maps_dir"] = o.no_dataset ? std::string() : maps_dir.string();
  manifest.config["maps"] = files;
  manifest.config["downsample"] = o.downsample;
  manifest.config["generated"] = o.generated;
  manifest.config["seed"] = o.seed;
  manifest.config["min_side"] = o.min_side;
  manifest.config["max_side"] = o.max_side;
  manifest.config["sensor_range_cells"] = o.realism.sensor_range_cells;
  manifest.config["isovist_samples"] = o.realism.isovist_samples;
  manifest.config["segmentation"] = o.realism.segmentation.to_json();
  manifest.finished_utc = exp::utc_now_iso8601();
  manifest.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  exp::write_manifest(out_dir, manifest);
}

void add_map_realism_command(CLI::App& parent) {
  auto options = std::make_shared<RealismOptions>();
  CLI::App* app = parent.add_subcommand(
      "map-realism",
      "compare generated training floor plans with the shared maps (free share, segments, "
      "visibility, clearance, furniture); writes realism.csv, realism.md");
  app->add_option("--maps-dir", options->maps_dir, "folder of the shared maps")
      ->type_name("DIR")
      ->capture_default_str();
  app->add_flag("--no-dataset", options->no_dataset, "measure generated maps only");
  app->add_option("--downsample", options->downsample,
                  "integer factor for the dataset maps, min-pooled (generated maps are already "
                  "at 0.3 m cells)")
      ->capture_default_str();
  app->add_option("--generated", options->generated,
                  "generated buildings, each empty and furnished")
      ->capture_default_str();
  app->add_option("--seed", options->seed, "seed of the first generated building (then +1, ...)")
      ->capture_default_str();
  app->add_option("--min-side", options->min_side, "least side of a generated map, cells")
      ->capture_default_str();
  app->add_option("--max-side", options->max_side, "largest side of a generated map, cells")
      ->capture_default_str();
  app->add_option("--sensor-range", options->realism.sensor_range_cells, "lidar range, cells")
      ->capture_default_str();
  app->add_option("--isovist-samples", options->realism.isovist_samples,
                  "free cells sampled per map for the isovist share")
      ->capture_default_str();
  app->add_flag("--write-maps", options->write_maps,
                "also write each generated pair as maps/generated-<seed>.png (furniture olive)");
  app->add_option("--out", options->out, "output folder (default runs/map-realism-<utc time>)")
      ->type_name("DIR");
  app->callback([options] { run(*options); });
}

const CommandRegistrar registrar("map-realism", add_map_realism_command);

}  // namespace
}  // namespace magex::cli
