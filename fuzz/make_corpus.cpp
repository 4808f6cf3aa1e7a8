// SPDX-License-Identifier: MIT
// Writes the fuzzers' seed corpora: small valid files made with magex's own writers (and, for the
// PNG variants magex never writes, with libpng through the tests' helper). Usage:
//   magex_fuzz_make_corpus OUT_DIR   (writes OUT_DIR/<target>/*)
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "magex/exp/training_run.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/learn/cheb_gcn.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/map/floorplan.hpp"
#include "magex/map/image.hpp"
#include "magex/map/map_io.hpp"
#include "magex/seg/graph_io.hpp"
#include "magex/seg/region_graph.hpp"
#include "map_test_util.hpp"

namespace fs = std::filesystem;
using namespace magex;

namespace {

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

map::GrayImage small_gray() {
  map::GrayImage image;
  image.width = 6;
  image.height = 4;
  image.pixels = {0, 0,   0,   0,   0,   0,  //
                  0, 255, 255, 250, 128, 0,  //
                  0, 255, 0,   255, 255, 0,  //
                  0, 0,   0,   0,   0,   0};
  return image;
}

void png_corpus(const fs::path& dir) {
  const map::GrayImage gray = small_gray();
  map::write_png_gray(dir / "gray8.png", gray);
  map::RgbImage rgb;
  rgb.width = 3;
  rgb.height = 2;
  rgb.pixels = {255, 0, 0, 0, 255, 0, 0, 0, 255, 1, 0, 0, 2, 0, 0, 0, 0, 0};
  map::write_png_rgb(dir / "rgb8.png", rgb);
  seg::write_labels_png(dir / "labels.png", 3, 2, {-1, 0, 1, 1, 2, -1});

  // The colour types and depths magex reads but never writes.
  using map::test::PngSpec;
  auto spec = [](int w, int h, int type, int depth, std::vector<std::uint8_t> rows) {
    PngSpec s;
    s.width = w;
    s.height = h;
    s.color_type = type;
    s.bit_depth = depth;
    s.rows = std::move(rows);
    return s;
  };
  map::test::write_png_spec(dir / "gray1.png", spec(8, 2, PNG_COLOR_TYPE_GRAY, 1, {0xA5, 0x5A}));
  map::test::write_png_spec(dir / "gray4.png", spec(2, 1, PNG_COLOR_TYPE_GRAY, 4, {0x0F}));
  map::test::write_png_spec(dir / "gray16.png",
                            spec(2, 1, PNG_COLOR_TYPE_GRAY, 16, {0x12, 0x34, 0xFF, 0xFF}));
  map::test::write_png_spec(dir / "ga8.png",
                            spec(2, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {200, 255, 10, 0}));
  map::test::write_png_spec(dir / "rgba16.png", spec(1, 1, PNG_COLOR_TYPE_RGB_ALPHA, 16,
                                                     {0xFF, 0, 0, 0, 0, 0, 0xFF, 0xFF}));
  PngSpec pal = spec(4, 1, PNG_COLOR_TYPE_PALETTE, 8, {0, 1, 2, 1});
  pal.palette = {{255, 0, 0}, {0, 255, 0}, {250, 250, 250}};
  pal.trans_alpha = {255, 128};
  map::test::write_png_spec(dir / "palette8.png", pal);
  PngSpec pal2 = spec(4, 1, PNG_COLOR_TYPE_PALETTE, 2, {0x1B});
  pal2.palette = {{0, 0, 0}, {85, 85, 85}, {170, 170, 170}, {255, 255, 255}};
  map::test::write_png_spec(dir / "palette2.png", pal2);
  PngSpec grey_trns = spec(2, 1, PNG_COLOR_TYPE_GRAY, 8, {7, 9});
  grey_trns.has_trans_color = true;
  grey_trns.trans_color.gray = 7;
  map::test::write_png_spec(dir / "gray_trns.png", grey_trns);
  std::vector<std::uint8_t> rows(9 * 9);
  for (std::size_t i = 0; i < rows.size(); ++i)
    rows[i] = static_cast<std::uint8_t>(i * 3);
  PngSpec inter = spec(9, 9, PNG_COLOR_TYPE_GRAY, 8, rows);
  inter.interlaced = true;
  map::test::write_png_spec(dir / "interlaced.png", inter);
}

void pgm_corpus(const fs::path& dir) {
  map::write_pgm(dir / "p5.pgm", small_gray());
  map::GridMap grid = map::generate_floorplan(
      [] {
        map::FloorplanConfig c;
        c.width_cells = 40;
        c.height_cells = 40;
        c.max_room_side_cells = 14;
        return c;
      }(),
      1);
  map::write_map(dir / "floorplan.pgm", grid);
  write_text(dir / "p2.pgm", "P2\n# a comment\n3 2\n255\n0 128 255\n250 1 0\n");
  write_text(dir / "p5_16bit.pgm", std::string("P5 2 1 65535\n\x12\x34\xff\xff", 17));
  write_text(dir / "p2_16bit.pgm", "P2 2 2 65535 0 65535 1000 40000\n");
}

void yaml_corpus(const fs::path& dir) {
  const std::string keys =
      "resolution: 0.05\norigin: [-1.0, 2.5, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  write_text(dir / "pgm.yaml", "image: map.pgm\n" + keys);
  write_text(dir / "png.yaml", "image: map.png\n" + keys + "mode: trinary\n");
  write_text(dir / "scale.yaml", "image: map.pgm\n" + keys + "mode: scale\n");
  write_text(dir / "raw.yaml",
             "image: map.png\nresolution: 1\norigin: [0, 0, 0.5]\nnegate: 1\n"
             "occupied_thresh: 0.9\nfree_thresh: 0.1\nmode: raw\n");
  write_text(dir / "flow.yaml",
             "{image: \"map.pgm\", resolution: 0.1, origin: [0, 0, 0], negate: false, "
             "occupied_thresh: 0.5, free_thresh: 0.2}\n");
}

void graph_corpus(const fs::path& dir) {
  seg::RegionGraph g;
  g.width = 12;
  g.height = 8;
  g.segmenter = "art";
  g.params = {{"rho", 0.75}, {"door_width_cells", 3.0}};
  g.nodes = {{0, {2, 2}, 10}, {1, {8, 2}, 12}, {2, {5, 6}, 7}};
  g.edges = {{0, 1, 6.0, 1.0}, {1, 2, 4.41, 0.5}};
  seg::write_graph_json(dir / "graph3.json", g);
  seg::RegionGraph one;
  one.width = 1;
  one.height = 1;
  one.segmenter = "distance";
  one.nodes = {{0, {0, 0}, 1}};
  seg::write_graph_json(dir / "graph1.json", one);
}

void model_corpus(const fs::path& dir) {
  learn::ChebGcnConfig c;
  c.layer_widths = {2};
  c.chebyshev_order = 2;
  learn::save_model(dir / "paper_k2_w2.json", learn::ChebGcn(c, 1));
  learn::ChebGcnConfig d;
  d.feature_set = "custom";
  d.input_features = 1;
  d.chebyshev_order = 1;
  d.layer_widths = {1, 1};
  learn::save_model(dir / "custom_tiny.json", learn::ChebGcn(d, 2));
}

void trials_corpus(const fs::path& dir) {
  const fs::path path = dir / "trials.csv";
  std::error_code ec;
  fs::remove(path, ec);
  exp::TrialsCsvWriter writer(path);
  exp::TrialRow row;
  row.map = "generated";
  row.planner = "hungarian";
  row.agents = 4;
  row.trial = 0;
  row.seed = 12345678901234ull;
  row.start_x = 3;
  row.start_y = 7;
  row.mean_distance = 101.25;
  row.makespan = 140.5;
  row.lower_bound = 90.0;
  row.coverage = 0.99;
  row.decisions = 37;
  row.explored_rule = "centre";
  writer.append(row);
  row.map = "lab, \"b\"";
  row.trial = 1;
  row.lower_bound.reset();
  row.wall_s = 0.125;
  row.status = "error:start inside a wall";
  writer.append(row);
  const fs::path header_only = dir / "header_only.csv";
  fs::remove(header_only, ec);
  exp::TrialsCsvWriter empty(header_only);
}

void train_csv_corpus(const fs::path& dir) {
  std::string train = std::string(exp::kTrainCsvHeader) + "\n";
  learn::EpisodeLog log;
  for (int e = 0; e < 5; ++e) {
    log.episode = e;
    log.map = e % 2 == 0 ? "generated-1" : "lab_b_scan";
    log.agents = 2 + e;
    log.epsilon = 1.0 - 0.1 * e;
    log.episode_return = -12.5 + e;
    log.mean_distance = 80.25 + e;
    log.coverage = 0.99;
    log.loss = 0.0625;
    log.transitions = 10 * e;
    log.updates = 3 * e;
    train += exp::train_csv_row(log) + "\n";
  }
  write_text(dir / "train.csv", train);
  write_text(dir / "train_torn.csv", train + "5,generated-1,3,0.5");
  write_text(dir / "eval.csv",
             std::string(exp::kTrainEvalCsvHeader) +
                 "\n0,generated-1,4,0,101.5,99.25,1\n2,lab_b_scan,2,1,88,90,0.99\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const fs::path out = argv[1];
  const std::pair<const char*, void (*)(const fs::path&)> corpora[] = {
      {"png", png_corpus},
      {"pgm", pgm_corpus},
      {"ros_yaml", yaml_corpus},
      {"graph_json", graph_corpus},
      {"model", model_corpus},
      {"trials_csv", trials_corpus},
      {"train_csv", train_csv_corpus}};
  for (const auto& [name, make] : corpora) {
    fs::create_directories(out / name);
    make(out / name);
  }
  return 0;
}
