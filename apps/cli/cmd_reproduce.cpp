// SPDX-License-Identifier: MIT
// `magex reproduce`: the paper's results in one command, into DIR/REPORT.md.
#include <cstdio>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/exp/reproduce.hpp"

namespace magex::cli {
namespace {

struct ReproduceOptions {
  exp::ReproduceConfig config;
  exp::MapSource shared;
  std::vector<std::filesystem::path> maps;
  bool quick = false;
  bool no_crop = false;
  std::string out;
};

const char* const kPaperMaps[] = {"lab_f_scan.png", "lab_b_scan.png", "lab_intel.png"};

void run(ReproduceOptions& o) {
  auto& eval = o.config.eval;
  o.config.quick = o.quick;
  eval.trials = o.quick ? 3 : 20;
  eval.agents_min = 1;
  eval.agents_max = o.quick ? 4 : 10;
  eval.planners = {"frontier", "graph-frontier", "hungarian", "mtsp"};
  exp::MapSource shared = o.shared;
  shared.prepare.crop = !o.no_crop;
  std::vector<std::filesystem::path> paths = o.maps;
  if (paths.empty()) {
    if (const auto dir = exp::find_shared_maps()) {
      for (const char* name : kPaperMaps) paths.push_back(*dir / name);
    } else if (!o.quick) {
      throw ConfigError(
          "the shared maps were not found (../shared/maps or $MAGEX_SHARED_DIR/maps); give "
          "--map PATH... or --quick to run on the embedded generated map");
    }
  }
  if (paths.empty()) {
    // The embedded default: a generated floor plan, already in cells.
    shared.prepare.crop = false;
    shared.prepare.downsample = 1;
    shared.floorplan.width_cells = 80;
    shared.floorplan.height_cells = 60;
  }
  eval.maps = map_sources(shared, paths);
  const auto dir = prepare_out_dir(o.out, "reproduce", /*allow_existing=*/true);
  const auto stages = exp::run_reproduce(o.config, dir, command_line());
  for (const auto& s : stages) {
    std::printf("%-14s %8.1f s%s\n", s.name.c_str(), s.wall_s, s.reused ? "  (reused)" : "");
  }
  std::printf("report     %s\n", (dir / "REPORT.md").string().c_str());
}

void add_reproduce_command(CLI::App& parent) {
  auto o = std::make_shared<ReproduceOptions>();
  o->shared.prepare.downsample = 6;
  CLI::App* app = parent.add_subcommand(
      "reproduce",
      "reproduce the paper: segmentation and Figure 3(d), Table I, Figure 4, into DIR/REPORT.md");
  add_map_options(*app, o->shared, &o->maps);
  add_sim_options(*app, o->config.eval.sim);
  add_segmentation_options(*app, o->config.eval.segmentation);
  add_planner_options(*app, o->config.eval.planner);
  app->add_flag("--quick", o->quick,
                "a reduced run (3 trials, 1-4 agents) that takes minutes; on the embedded map "
                "when the shared maps are absent");
  app->add_flag("--no-crop", o->no_crop, "keep the full images instead of their content boxes");
  app->add_option("--seed", o->config.eval.seed, "root seed of the starts")->capture_default_str();
  app->add_option("--threads", o->config.eval.threads, "worker threads; 0 = all cores")
      ->capture_default_str();
  app->add_option("--out", o->out,
                  "output folder; a rerun with the same folder reuses finished stages and trials "
                  "(default runs/reproduce-<utc>)")
      ->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("reproduce", add_reproduce_command);

}  // namespace
}  // namespace magex::cli
