// SPDX-License-Identifier: MIT
#include "magex/exp/reproduce.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <thread>
#include <optional>
#include <sstream>
#include <utility>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/learning_curves.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/summary.hpp"
#include "magex/exp/trace_figure.hpp"
#include "magex/exp/training_run.hpp"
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

std::size_t figure_map_index(const std::vector<std::string>& names, const std::string& wanted) {
  std::size_t index = names.size() > 1 ? 1 : 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == wanted) index = i;
  }
  return index;
}

/// Stage 2: MAG-DQN trained once per mode on the maps and the generated plans; resumes from the
/// stage's checkpoints.
StageRecord train_models(const ReproduceConfig& config, const fs::path& dir,
                         const std::string& command_line) {
  StageRecord record{"training", 0.0, true};
  const auto t0 = Clock::now();
  std::vector<TrainingRunConfig> runs;
  for (learn::TrainMode mode : {learn::TrainMode::kCentralised, learn::TrainMode::kDecentralised}) {
    TrainingRunConfig run;
    run.train = config.train;
    run.train.mode = mode;
    run.train.agents_min = 1;
    run.train.agents_max = config.eval.agents_max;
    run.maps = config.eval.maps;
    for (const MapSource& m : generated_training_maps(config.train.seed, config.train_generated))
      run.maps.push_back(m);
    run.segmentation = config.eval.segmentation;
    run.checkpoint_every = std::max<std::int64_t>(1, config.train.episodes / 20);
    run.eval_every = config.train_eval_every;
    run.eval_trials = 3;
    run.eval_agents.clear();
    for (int a = 1; a <= config.eval.agents_max; a += std::max(1, config.eval.agents_max / 3))
      run.eval_agents.push_back(a);
    run.resume = true;
    run.manifest_config = training_identity(run.train);
    runs.push_back(run);
  }
  // The two trainings are independent (each depends only on the seed): one thread each when
  // there are cores for it.
  std::vector<TrainingRunResult> results(runs.size());
  std::vector<std::exception_ptr> errors(runs.size());
  const auto train = [&](std::size_t i) {
    try {
      const std::string mode = learn::to_string(runs[i].train.mode);
      const fs::path out = dir / "train" / mode;
      ensure_directory(out);
      log_info("reproduce: training " + mode + " MAG-DQN, " +
               std::to_string(runs[i].train.episodes) + " episodes on " +
               std::to_string(runs[i].maps.size()) + " maps, into " + out.string());
      results[i] = run_training(runs[i], out, command_line);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  const int threads = config.eval.threads > 0
                          ? config.eval.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (threads >= 2) {
    std::thread other(train, 1);
    train(0);
    other.join();
  } else {
    train(0);
    train(1);
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  for (const auto& r : results) {
    if (r.ran > 0) record.reused = false;
  }
  record.wall_s = seconds_since(t0);
  return record;
}

/// Stage 3: Figure 5, centralised against decentralised learning on one map per team size.
StageRecord figure5(const ReproduceConfig& config, const fs::path& dir,
                    const std::vector<std::string>& names, std::vector<CurvePoint>& points,
                    std::string& figure_map, const std::string& command_line) {
  StageRecord record{"figure5", 0.0, false};
  const std::size_t index = figure_map_index(names, config.figure5_map);
  figure_map = names[index];
  const auto t0 = Clock::now();
  LearningCurvesConfig curves;
  curves.train = config.train;
  curves.train.episodes = config.figure5_episodes;
  curves.map = config.eval.maps[index];
  curves.segmentation = config.eval.segmentation;
  curves.agents_min = 1;
  curves.agents_max = config.figure5_agents_max;
  curves.last = config.figure5_last;
  curves.threads = config.eval.threads;
  const fs::path out = dir / "figure5";
  ensure_directory(out);
  record.reused = fs::exists(out / "figure5.png");
  points = run_learning_curves(curves, out, command_line);
  record.wall_s = seconds_since(t0);
  return record;
}

/// Stage 5: Figure 4, the traces of a team from one start, one panel per planner.
StageRecord figure4(const ReproduceConfig& config, const fs::path& dir,
                    const std::vector<std::string>& names, std::string& figure_map) {
  StageRecord record{"figure4", 0.0, false};
  const std::size_t index = figure_map_index(names, config.figure4_map);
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

/// The last greedy evaluation in a training folder's eval.csv: (episode, MAG-DQN / Hungarian
/// summed distance), or nothing when there is none.
std::optional<std::pair<long long, double>> last_training_eval(const fs::path& csv) {
  if (!fs::exists(csv)) return std::nullopt;
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  std::map<long long, std::pair<double, double>> sums;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');) f.push_back(item);
    if (f.size() != 7) continue;
    auto& [m, h] = sums[std::stoll(f[0])];
    m += std::stod(f[4]);
    h += std::stod(f[5]);
  }
  if (sums.empty() || sums.rbegin()->second.second <= 0.0) return std::nullopt;
  const auto& [episode, mh] = *sums.rbegin();
  return std::make_pair(episode, mh.first / mh.second);
}

std::string write_report(const ReproduceConfig& config, const fs::path& dir,
                         const std::vector<std::string>& names, const std::string& figure_map,
                         const std::vector<StageRecord>& stages, const EvalOutcome& eval,
                         const std::vector<CurvePoint>& curves, const std::string& curves_map,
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
  if (config.train.episodes > 0) {
    md += "## MAG-DQN training\n\n";
    md += "Trained by this run on " + std::to_string(names.size()) + " map(s) and " +
          std::to_string(config.train_generated) + " generated floor plans, " +
          std::to_string(config.train.episodes) + " episodes per mode, team sizes 1-" +
          std::to_string(config.eval.agents_max) + " drawn per episode, features `" +
          config.train.network.feature_set + "`" +
          (config.train.network.input_prior.empty() ? "" : " with the distance prior") +
          ", decision rule `" + config.train.network.decision + "`" +
          (config.train.train_decision.empty() ||
                   config.train.train_decision == config.train.network.decision
               ? std::string()
               : " (trained under `" + config.train.train_decision + "`)") +
          ", reward `" + learn::to_string(config.train.reward) + "`" +
          (config.train.n_step == 1   ? std::string()
           : config.train.n_step == 0 ? std::string(", Monte Carlo returns")
                                      : ", " + std::to_string(config.train.n_step) +
                                            "-step returns") +
          ". Table I's `magdqn` row is " +
          (config.table_model.empty() ? std::string("the centralised model")
                                      : "`" + config.table_model + "`") +
          ". Logs: `train/<mode>/train.csv`.\n\n";
    md += "| mode | model | greedy MAG-DQN / Hungarian during training |\n|---|---|---|\n";
    for (const char* mode : {"centralised", "decentralised"}) {
      const fs::path train_dir = dir / "train" / mode;
      const auto last = last_training_eval(train_dir / "eval.csv");
      md += std::string("| ") + mode + " | [model.json](train/" + mode + "/model.json) | " +
            (last ? fmt("%.3f", last->second) + " after " + std::to_string(last->first) +
                        " episodes (held-out starts)"
                  : std::string("not evaluated")) +
            " |\n";
    }
    md += "\n";
  }
  if (!curves.empty()) {
    md += "## Figure 5: centralised against decentralised learning\n\n";
    md += "On " + curves_map + ", one network trained from scratch per team size and mode, " +
          std::to_string(config.figure5_episodes) + " episodes, mean ± standard deviation of the "
          "distance per agent (cells) over the last " + std::to_string(config.figure5_last) +
          " (exploring with the schedule's epsilon):\n\n";
    std::string head = "| mode |";
    std::string rule = "|---|";
    std::map<std::string, std::string> rows;
    for (const CurvePoint& p : curves) {
      if (rows.find(p.mode) == rows.end()) rows[p.mode] = "| " + p.mode + " |";
      rows[p.mode] += " " + fmt("%.1f", p.mean_distance) + " ± " + fmt("%.1f", p.std_distance) +
                      " |";
    }
    for (int a = 1; a <= config.figure5_agents_max; ++a) {
      head += " " + std::to_string(a) + " |";
      rule += "---|";
    }
    md += head + "\n" + rule + "\n";
    for (const auto& [mode, row] : rows) md += row + "\n";
    md += "\n![Figure 5](figure5/figure5.png)\n\n";
  }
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
  if (!table_model.empty() && !std::filesystem::exists(table_model)) {
    throw InputError(table_model, "no such model file (the model of Table I's magdqn row)");
  }
  if (train.episodes > 0) {
    learn::TrainConfig t = train;
    t.agents_min = 1;
    t.agents_max = eval.agents_max;
    t.validate();
    if (train_generated < 0) {
      throw ConfigError("train_generated", std::to_string(train_generated), "must be >= 0");
    }
    if (figure5_episodes < 1) {
      throw ConfigError("figure5_episodes", std::to_string(figure5_episodes), "must be >= 1");
    }
    if (figure5_last < 1 || figure5_last > figure5_episodes) {
      throw ConfigError("figure5_last", std::to_string(figure5_last),
                        "must be in [1, figure5_episodes = " + std::to_string(figure5_episodes) +
                            "]");
    }
    if (figure5_agents_max < 1) {
      throw ConfigError("figure5_agents_max", std::to_string(figure5_agents_max), "must be >= 1");
    }
  }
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
  // Every map is read before anything is written, so a bad --map is one error and leaves no
  // folder that the corrected command would be refused from.
  for (const MapSource& source : config.eval.maps) (void)load_map(source);
  ensure_directory(out_dir);
  // A folder holds one configuration: its stages are reused only by the same one.
  const fs::path identity_file = out_dir / "reproduce_config.json";
  const nlohmann::json identity = config.identity();
  if (fs::exists(identity_file)) {
    nlohmann::json recorded;
    try {
      recorded = nlohmann::json::parse(read_file(identity_file));
    } catch (const nlohmann::json::parse_error&) {
      throw InputError(identity_file.string(), "not valid JSON; remove it or use another --out");
    }
    if (recorded != identity) {
      throw InputError(identity_file.string(),
                       "the folder holds a run of another configuration; use another --out");
    }
  } else {
    write_file_atomic(identity_file, identity.dump(2) + "\n");
  }
  const bool learned = config.train.episodes > 0;
  const int total = learned ? 5 : 3;
  int stage = 0;
  const auto announce = [&](const std::string& what) {
    log_info("reproduce: stage " + std::to_string(++stage) + "/" + std::to_string(total) + ", " +
             what);
  };
  std::vector<StageRecord> stages;
  std::vector<std::string> names;

  announce("segmentation and Figure 3(d) of " + std::to_string(config.eval.maps.size()) +
           " map(s)");
  stages.push_back(segment_maps(config, out_dir, names));

  ReproduceConfig run = config;
  std::vector<CurvePoint> curves;
  std::string curves_map;
  if (learned) {
    announce("MAG-DQN training, centralised and decentralised");
    stages.push_back(train_models(config, out_dir, command_line));
    announce("Figure 5, " + std::to_string(config.figure5_episodes) +
             " episodes per team size and mode");
    stages.push_back(figure5(config, out_dir, names, curves, curves_map, command_line));
    run.eval.planners.push_back("magdqn");
    run.eval.planner.model_path =
        config.table_model.empty()
            ? (out_dir / "train" / "centralised" / "model.json").string()
            : config.table_model;
    run.figure4_planners.push_back("magdqn");
  }

  announce("Table I sweep (" + std::to_string(run.eval.planners.size()) + " planners, agents " +
           std::to_string(run.eval.agents_min) + "-" + std::to_string(run.eval.agents_max) + ", " +
           std::to_string(run.eval.trials) + " trials)");
  const auto t_eval = Clock::now();
  const EvalOutcome eval = run_eval(run.eval, out_dir / "eval", command_line);
  stages.push_back({"table1", seconds_since(t_eval), eval.ran == 0});

  announce("Figure 4");
  std::string figure_map;
  stages.push_back(figure4(run, out_dir, names, figure_map));

  write_report(run, out_dir, names, figure_map, stages, eval, curves, curves_map, command_line);
  manifest.config = identity;
  for (const auto& s : stages) manifest.stages[s.name] = s.wall_s;
  manifest.finished_utc = utc_now_iso8601();
  manifest.wall_s = seconds_since(started);
  write_manifest(out_dir, manifest);
  log_info("reproduce: report in " + (out_dir / "REPORT.md").string());
  return stages;
}

nlohmann::json ReproduceConfig::identity() const {
  nlohmann::json j;
  j["eval"] = eval.identity();
  j["quick"] = quick;
  j["figure4"] = {{"map", figure4_map}, {"agents", figure4_agents}, {"planners", figure4_planners}};
  if (train.episodes > 0) {
    j["train"] = training_identity(train);
    j["train"].erase("mode");
    j["train"].erase("agents");
    j["train_generated"] = train_generated;
    j["train_eval_every"] = train_eval_every;
    j["table_model"] = table_model;
    j["figure5"] = {{"map", figure5_map},
                    {"episodes", figure5_episodes},
                    {"last", figure5_last},
                    {"agents_max", figure5_agents_max}};
  }
  return j;
}

}  // namespace magex::exp
