// SPDX-License-Identifier: MIT
#include "magex/exp/reproduce.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/summary.hpp"
#include "magex/exp/trace_figure.hpp"
#include "magex/exp/trial.hpp"
#include "magex/map/map_io.hpp"
#include "magex/plan/lower_bound.hpp"
#include "magex/seg/graph_io.hpp"
#include "magex/viz/render.hpp"

namespace magex::exp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), pattern, value);
  return buffer;
}

/// Stage 1: every map's working grid, segmentation and Figure 3(d).
StageRecord segment_maps(const ReproduceConfig& config, const fs::path& dir,
                         std::vector<std::string>& names) {
  StageRecord record{"segmentation", 0.0, true};
  const auto t0 = Clock::now();
  for (const auto& source : config.eval.maps) {
    const LoadedMap loaded = load_map(source);
    names.push_back(loaded.name);
    const fs::path map_dir = dir / "maps" / loaded.name;
    if (fs::exists(map_dir / "segments.png") && fs::exists(map_dir / "graph.json")) continue;
    record.reused = false;
    ensure_directory(map_dir);
    const PreparedMap prepared =
        prepare(source, config.eval.segmentation, config.eval.sim.sensor_range_cells);
    write_segmentation_files(map_dir, prepared.name, prepared.map, prepared.graph);
    log_info("reproduce: segmented " + prepared.name + " into " +
             std::to_string(prepared.graph.num_nodes()) + " segments");
  }
  record.wall_s = seconds_since(t0);
  return record;
}

/// Stage 3: Figure 4, the traces of a team from one start, one panel per planner.
StageRecord figure4(const ReproduceConfig& config, const fs::path& dir,
                    const std::vector<std::string>& names, std::string& figure_map) {
  StageRecord record{"figure4", 0.0, false};
  std::size_t index = names.size() > 1 ? 1 : 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == config.figure4_map) index = i;
  }
  figure_map = names[index];
  const fs::path png = dir / "figures" / ("fig4_" + figure_map + ".png");
  if (fs::exists(png)) {
    record.reused = true;
    return record;
  }
  const auto t0 = Clock::now();
  ensure_directory(dir / "figures");
  const PreparedMap prepared =
      prepare(config.eval.maps[index], config.eval.segmentation, config.eval.sim.sensor_range_cells);
  const Cell start = trial_start(prepared.map, prepared.name, config.eval.seed, 0);
  render_trace_figure(prepared, config.figure4_planners, config.eval.planner, config.eval.sim,
                      start, config.figure4_agents, trial_seed(prepared.name, config.eval.seed, 0),
                      png, [&](const std::string& name) {
                        return dir / "figures" / ("fig4_" + figure_map + "_" + name + ".csv");
                      });
  record.wall_s = seconds_since(t0);
  return record;
}

std::string ratio_block(const SummaryTable& ours, bool with_paper) {
  std::string out = "| planner |";
  std::string rule = "|---|";
  for (int a : ours.agents) {
    out += " " + std::to_string(a) + " |";
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  std::size_t ref = ours.planners.size();
  for (std::size_t p = 0; p < ours.planners.size(); ++p) {
    if (ours.planners[p] == "hungarian") ref = p;
  }
  if (ref == ours.planners.size()) return "";
  for (std::size_t p = 0; p < ours.planners.size(); ++p) {
    out += "| " + ours.planners[p] + " (ours) |";
    for (std::size_t a = 0; a < ours.agents.size(); ++a) {
      const Stat& s = ours.cells[p][a];
      const Stat& r = ours.cells[ref][a];
      out += (s.count == 0 || r.count == 0) ? std::string(" – |")
                                            : " " + fmt("%.3f", s.mean / r.mean) + " |";
    }
    out += "\n";
  }
  if (with_paper) {
    const auto& paper = paper_table1();
    const PaperRow* hungarian = nullptr;
    for (const auto& row : paper) {
      if (row.planner == "hungarian") hungarian = &row;
    }
    for (const auto& row : paper) {
      out += "| " + row.label + " (paper) |";
      for (int a : ours.agents) {
        out += (a >= 1 && a <= 10)
                   ? " " + fmt("%.3f", row.distance[a - 1] / hungarian->distance[a - 1]) + " |"
                   : std::string(" – |");
      }
      out += "\n";
    }
  }
  return out;
}

std::string write_report(const ReproduceConfig& config, const fs::path& dir,
                         const std::vector<std::string>& names, const std::string& figure_map,
                         const std::vector<StageRecord>& stages, const EvalOutcome& eval,
                         const std::string& command_line) {
  const auto agents = team_sizes(config.eval);
  const bool pooled = names.size() > 1;
  std::string md = "# magex: MAG-DQN reproduction report\n\n";
  md += std::string(config.quick ? "A **quick** run (reduced trials and team sizes). " : "") +
        "Produced by `" + command_line + "` on " + utc_now_iso8601() + ".\n\n";
  md += "## Table I: distance per agent (cells)\n\n";
  md += "Mean ± standard deviation over " + std::to_string(config.eval.trials) +
        " random starts per map" + (pooled ? " on " + std::to_string(names.size()) + " maps" : "") +
        ", the same starts for every planner. Per-map tables: [eval/summary.md](eval/summary.md); "
        "every trial: [eval/trials.csv](eval/trials.csv).\n\n";
  const auto distance =
      make_summary(eval.rows, Metric::kMeanDistance, "", config.eval.planners, agents);
  md += to_markdown(distance) + "\n";
  md += "Divided by Hungarian at the same team size, beside the paper's Table I divided the same "
        "way (absolute numbers depend on the map scale, which the paper doesn't fix):\n\n";
  md += ratio_block(distance, true) + "\n";
  md += "## Makespan (cells) and its gap to the lower bound\n\n";
  md += to_markdown(make_summary(eval.rows, Metric::kMakespan, "", config.eval.planners, agents)) +
        "\n";
  md += to_markdown(make_summary(eval.rows, Metric::kGap, "", config.eval.planners, agents)) +
        "\n";
  md += "## Figures\n\n";
  for (const auto& name : names) {
    md += "Figure 3(d), " + name + ":\n\n![" + name + " segments](maps/" + name +
          "/segments.png)\n\n";
  }
  md += "Figure 4, " + figure_map + ", " + std::to_string(config.figure4_agents) +
        " agents from one start:\n\n![Figure 4](figures/fig4_" + figure_map + ".png)\n\n";
  md += "## Settings\n\n```json\n" + config.eval.identity().dump(2) + "\n```\n\n";
  md += "## Software and machine\n\n```json\n" + build_info().dump(2) + "\n```\n\n";
  md += "## Stages\n\n| stage | wall time | note |\n|---|---|---|\n";
  for (const auto& s : stages) {
    md += "| " + s.name + " | " + fmt("%.1f s", s.wall_s) + " | " +
          (s.reused ? "reused from an earlier run" : "") + " |\n";
  }
  write_file_atomic(dir / "REPORT.md", md);
  return md;
}

}  // namespace

const std::vector<PaperRow>& paper_table1() {
  static const std::vector<PaperRow> rows = {
      {"frontier", "Frontier",
       {1121.26, 654.15, 494.42, 412.03, 362.95, 333.72, 302.24, 282.54, 266.25, 263.59}},
      {"graph-frontier", "Graph-based Frontier",
       {846.73, 454.8, 370.37, 308.62, 276.67, 263.59, 245.07, 227.23, 223.29, 205.99}},
      {"hungarian", "Hungarian",
       {846.73, 431.36, 339.38, 293.52, 270.26, 247.21, 226.66, 222.49, 214.07, 201.88}},
      {"magdqn", "MAG-DQN",
       {951.23, 517.23, 372.83, 287.83, 266.91, 243.39, 218.54, 210.31, 197.34, 188.89}},
  };
  return rows;
}

void ReproduceConfig::validate() const {
  eval.validate();
  if (figure4_agents < 1) {
    throw ConfigError("figure4_agents", std::to_string(figure4_agents), "must be >= 1");
  }
  if (figure4_planners.empty()) {
    throw ConfigError("figure4_planners", "(none)", "give at least one planner");
  }
  for (const auto& p : figure4_planners) (void)planner_registry().create(p, eval.planner);
}

std::optional<fs::path> find_shared_maps() {
  if (const char* env = std::getenv("MAGEX_SHARED_DIR"); env != nullptr && *env != '\0') {
    const fs::path dir = fs::path(env) / "maps";
    if (fs::is_directory(dir)) return dir;
  }
  const fs::path dir = fs::path("..") / "shared" / "maps";
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return dir;
  return std::nullopt;
}

std::vector<StageRecord> run_reproduce(const ReproduceConfig& config, const fs::path& out_dir,
                                       const std::string& command_line) {
  config.validate();
  const auto started = Clock::now();
  Manifest manifest;
  manifest.command = "reproduce";
  manifest.command_line = command_line;
  manifest.started_utc = utc_now_iso8601();
  ensure_directory(out_dir);
  std::vector<StageRecord> stages;
  std::vector<std::string> names;

  log_info("reproduce: stage 1/3, segmentation and Figure 3(d) of " +
           std::to_string(config.eval.maps.size()) + " map(s)");
  stages.push_back(segment_maps(config, out_dir, names));

  log_info("reproduce: stage 2/3, Table I sweep (" + std::to_string(config.eval.planners.size()) +
           " planners, agents " + std::to_string(config.eval.agents_min) + "-" +
           std::to_string(config.eval.agents_max) + ", " + std::to_string(config.eval.trials) +
           " trials)");
  const auto t_eval = Clock::now();
  const EvalOutcome eval = run_eval(config.eval, out_dir / "eval", command_line);
  stages.push_back({"table1", seconds_since(t_eval), eval.ran == 0});

  log_info("reproduce: stage 3/3, Figure 4");
  std::string figure_map;
  stages.push_back(figure4(config, out_dir, names, figure_map));

  write_report(config, out_dir, names, figure_map, stages, eval, command_line);
  manifest.config = config.eval.identity();
  manifest.config["quick"] = config.quick;
  for (const auto& s : stages) manifest.stages[s.name] = s.wall_s;
  manifest.finished_utc = utc_now_iso8601();
  manifest.wall_s = seconds_since(started);
  write_manifest(out_dir, manifest);
  log_info("reproduce: report in " + (out_dir / "REPORT.md").string());
  return stages;
}

}  // namespace magex::exp
