// SPDX-License-Identifier: MIT
#include "magex/exp/eval_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/summary.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/product_model.hpp"
#include "magex/plan/lower_bound.hpp"

namespace magex::exp {
namespace {

using Clock = std::chrono::steady_clock;
using Key = std::tuple<std::string, std::string, int, int>;  // map, planner, agents, trial

Key key_of(const TrialRow& row) { return {row.map, row.planner, row.agents, row.trial}; }

std::string describe_difference(const nlohmann::json& old_config, const nlohmann::json& config) {
  // Named by the option that sets the key (--frontier-beta for frontier_beta, --seg-density
  // inside the segmentation, --downsample inside a map).
  const auto d = first_difference(old_config, config);
  if (!d)
    return "they differ";
  if (!d->before)
    return d->option + " is new";
  if (!d->now)
    return d->option + " is gone";
  return d->option + " was " + d->before->dump() + ", now " + d->now->dump();
}

std::string format_duration(double s) {
  char buffer[32];
  if (s < 90) {
    std::snprintf(buffer, sizeof(buffer), "%.0fs", s);
  } else if (s < 5400) {
    std::snprintf(buffer, sizeof(buffer), "%.1fmin", s / 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1fh", s / 3600);
  }
  return buffer;
}

}  // namespace

std::vector<int> team_sizes(const EvalConfig& config) {
  if (!config.agents_list.empty())
    return config.agents_list;
  std::vector<int> out;
  for (int a = config.agents_min; a <= config.agents_max; ++a) out.push_back(a);
  return out;
}

void EvalConfig::validate() const {
  if (maps.empty()) throw ConfigError("map", "(none)", "give at least one map");
  for (const auto& m : maps) m.validate();
  if (agents_min < 1) {
    throw ConfigError("agents", std::to_string(agents_min) + "-" + std::to_string(agents_max),
                      "the smallest team must have at least 1 agent");
  }
  if (agents_max < agents_min) {
    throw ConfigError("agents", std::to_string(agents_min) + "-" + std::to_string(agents_max),
                      "an inverted range; expected MIN-MAX with MIN <= MAX");
  }
  for (std::size_t i = 0; i < agents_list.size(); ++i) {
    if (agents_list[i] < agents_min || agents_list[i] > agents_max ||
        (i > 0 && agents_list[i] <= agents_list[i - 1])) {
      throw ConfigError("agents", std::to_string(agents_list[i]),
                        "the team sizes must ascend within " + std::to_string(agents_min) + "-" +
                            std::to_string(agents_max));
    }
  }
  if (trials < 1) throw ConfigError("trials", std::to_string(trials), "must be >= 1");
  if (planners.empty()) throw ConfigError("planners", "(none)", "give at least one planner");
  const auto& registry = planner_registry();
  std::set<std::string> seen;
  for (const auto& p : planners) {
    if (!registry.contains(p)) registry.create(p, planner);  // throws the unknown-planner error
    if (!seen.insert(p).second) throw ConfigError("planners", p, "listed twice");
  }
  if (threads < 0) throw ConfigError("threads", std::to_string(threads), "must be >= 0");
  sim.validate();
  planner.validate();
  segmentation.validate();
}

nlohmann::json EvalConfig::identity() const {
  nlohmann::json maps_json = nlohmann::json::array();
  for (const auto& m : maps) {
    // The map table's rows, with the generated plan's size as [width, height].
    nlohmann::json map_json = {{"path", m.path ? m.path->string() : std::string("(generated)")}};
    add_settings(map_json, map_params().identity(m));
    map_json[map_params().find("map-size")->spec.record_key()] = {m.floorplan.width_cells,
                                                                  m.floorplan.height_cells};
    map_json[map_params().find("map-seed")->spec.record_key()] = m.floorplan_seed;  // a number
    maps_json.push_back(std::move(map_json));
  }
  nlohmann::json identity = {
      {"maps", maps_json}, {"agents", {agents_min, agents_max}},
      {"trials", trials},  {"planners", planners},
      {"seed", seed},      {"segmentation", segmentation.to_json()},
  };
  // A list of team sizes (not a whole range) is recorded as such: [4, 6] is the range 4-6.
  if (!agents_list.empty())
    identity["agents"] = {{"sizes", agents_list}};
  // The option tables' identity rows (sensor_range_cells ... model).
  add_settings(identity, sim::sim_params().identity(sim));
  add_settings(identity, plan::planner_params().identity(planner));
  // Without --model a learned planner loads the product model: recorded as the file it loads.
  // A sweep without a learned planner keeps "" (so the classical results' files stay the same).
  if (planner.model_path.empty()) {
    const params::Param<plan::PlannerConfig>* model = plan::planner_params().find("model");
    for (const auto& name : planners) {
      if (model != nullptr && model->spec.read_by(name)) {
        identity[model->spec.record_key()] = learn::product_model_path().string();
        break;
      }
    }
  }
  // Written only when asked for, so results made before the team bound existed keep their
  // identity.
  if (team_lower_bound)
    identity["lower_bound"] = "team";
  return identity;
}

EvalSweep::EvalSweep(const EvalConfig& config) : config_(config) {
  config_.validate();
  for (const auto& source : config_.maps) {
    const auto t0 = Clock::now();
    maps_.push_back(prepare(source, config_.segmentation, config_.sim.sensor_range_cells));
    log_info("eval: map " + maps_.back().name + " " + std::to_string(maps_.back().map.width()) +
             "x" + std::to_string(maps_.back().map.height()) + " cells, " +
             std::to_string(maps_.back().graph.num_nodes()) + " segments (" +
             format_duration(std::chrono::duration<double>(Clock::now() - t0).count()) + ")");
  }
  std::set<std::string> names;
  for (const auto& m : maps_) {
    if (!names.insert(m.name).second) {
      throw ConfigError("map", m.name, "given twice; each map must have its own name");
    }
  }
  starts_.resize(maps_.size());
  for (std::size_t m = 0; m < maps_.size(); ++m) {
    for (int t = 0; t < config_.trials; ++t) {
      const Cell start = trial_start(maps_[m].map, maps_[m].name, config_.seed, t);
      starts_[m].push_back(
          {start,
           plan::makespan_lower_bound(*maps_[m].context, start, config_.sim.coverage_target),
           {}});
      if (config_.team_lower_bound) {
        for (int a : team_sizes(config_)) {
          starts_[m].back().team_bounds.push_back(
              plan::team_makespan_lower_bound(*maps_[m].context, start, a,
                                              config_.sim.coverage_target)
                  .bound);
        }
      }
    }
  }
  for (std::size_t m = 0; m < maps_.size(); ++m) {
    for (const auto& p : config_.planners) {
      for (int a : team_sizes(config_)) {
        for (int t = 0; t < config_.trials; ++t) jobs_.push_back({m, p, a, t});
      }
    }
  }
}

std::vector<std::size_t> EvalSweep::unfinished(const std::vector<TrialRow>& rows) const {
  std::set<Key> done;
  for (const auto& row : rows) done.insert(key_of(row));
  std::vector<std::size_t> todo;
  for (std::size_t j = 0; j < jobs_.size(); ++j) {
    const Job& job = jobs_[j];
    if (!done.count({maps_[job.map_index].name, job.planner, job.agents, job.trial})) {
      todo.push_back(j);
    }
  }
  return todo;
}

TrialRow EvalSweep::run(std::size_t j) const {
  const Job& job = jobs_.at(j);
  const PreparedMap& pm = maps_[job.map_index];
  const StartInfo& si = starts_[job.map_index][static_cast<std::size_t>(job.trial)];
  sim::SimConfig sim_config = config_.sim;
  sim_config.record_trace = false;
  TrialRow row;
  const auto t0 = Clock::now();
  try {
    const auto result = run_trial(pm, job.planner, config_.planner, sim_config, si.start,
                                  job.agents, trial_seed(pm.name, config_.seed, job.trial));
    row = make_trial_row(pm.name, job.planner, job.agents, job.trial, config_.seed, si.start,
                         result.episode, result.explored_rule);
  } catch (const std::exception& e) {
    row = make_trial_row(pm.name, job.planner, job.agents, job.trial, config_.seed, si.start,
                         sim::EpisodeResult{}, config_.planner.explored_rule);
    row.status = std::string("error:") + e.what();
  }
  row.lower_bound = si.lower_bound;
  if (config_.team_lower_bound)
    row.lower_bound = si.team_bounds.at(static_cast<std::size_t>(job.agents - config_.agents_min));
  if (config_.wall_time) row.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return row;
}

void EvalSweep::run_pool(const std::vector<std::size_t>& jobs, int threads,
                         const std::function<void(const TrialRow&)>& on_row,
                         std::atomic<bool>& stop) const {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;  // an I/O error while recording a row: stop everything
  auto worker = [&] {
    try {
      while (!stop.load()) {
        const std::size_t i = next.fetch_add(1);
        if (i >= jobs.size()) return;
        on_row(run(jobs[i]));
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      stop.store(true);
    }
  };
  {
    std::vector<std::jthread> pool;
    const int n = std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, jobs.size())));
    for (int t = 0; t < n; ++t) pool.emplace_back(worker);
  }
  if (failure) std::rethrow_exception(failure);
}

std::vector<TrialRow> EvalSweep::in_job_order(const std::vector<TrialRow>& rows) const {
  std::map<Key, const TrialRow*> by_key;
  for (const auto& row : rows) by_key[key_of(row)] = &row;  // a later row replaces an earlier
  std::vector<TrialRow> out;
  for (const Job& job : jobs_) {
    const auto it = by_key.find({maps_[job.map_index].name, job.planner, job.agents, job.trial});
    if (it != by_key.end()) out.push_back(*it->second);
  }
  return out;
}

EvalOutcome run_eval(const EvalConfig& config, const std::filesystem::path& out_dir,
                     const std::string& command_line, TrialDispatcher* dispatcher) {
  config.validate();
  const auto started = Clock::now();
  Manifest manifest;
  manifest.command = "eval";
  manifest.command_line = command_line;
  manifest.started_utc = utc_now_iso8601();

  ensure_directory(out_dir);
  const auto config_path = out_dir / "eval_config.json";
  const auto csv_path = out_dir / "trials.csv";
  const nlohmann::json identity = config.identity();
  std::vector<TrialRow> finished;
  if (std::filesystem::exists(config_path)) {
    nlohmann::json old_identity;
    try {
      old_identity = nlohmann::json::parse(read_file(config_path));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(config_path.string(), std::string("not valid JSON: ") + e.what());
    }
    if (old_identity != identity) {
      throw InputError(out_dir.string(),
                       "holds results of a different configuration (" +
                           describe_difference(old_identity, identity) +
                           "); give a new --out rather than mixing them");
    }
    if (std::filesystem::exists(csv_path)) {
      finished = read_trials_csv(csv_path);
      // Drops a line torn by a crash, so that the rows appended next start on a line of their own.
      std::string kept = trials_csv_header() + "\n";
      for (const TrialRow& row : finished) kept += to_csv_line(row) + "\n";
      write_file_atomic(csv_path, kept);
    }
  } else if (std::filesystem::exists(csv_path)) {
    throw InputError(out_dir.string(), "holds a trials.csv without eval_config.json; give a new "
                                       "--out rather than mixing results");
  }

  // Stage 1: maps, graphs, starts and lower bounds (shared by every planner and team size).
  const EvalSweep sweep(config);
  // Recorded once the maps have loaded, so that a map error leaves no folder a corrected rerun
  // would be refused from.
  if (!std::filesystem::exists(config_path)) {
    write_file_atomic(config_path, identity.dump(2) + "\n");
  }

  // Stage 2: the trials not finished yet, run in parallel (here or through the dispatcher).
  const std::vector<std::size_t> todo = sweep.unfinished(finished);
  EvalOutcome outcome;
  outcome.reused = static_cast<int>(sweep.num_jobs() - todo.size());
  if (outcome.reused > 0) {
    log_info("eval: resuming, " + std::to_string(outcome.reused) + " of " +
             std::to_string(sweep.num_jobs()) + " trials already finished");
  }

  TrialsCsvWriter writer(csv_path);
  std::mutex mutex;
  std::atomic<bool> stop{false};
  std::size_t completed = 0;
  std::string first_error;
  std::vector<TrialRow> rows = finished;  // the reused rows, then each new one as it finishes
  auto last_report = Clock::now();
  const auto stage2_start = Clock::now();
  auto record = [&](const TrialRow& row) {
    std::lock_guard lock(mutex);
    writer.append(row);
    rows.push_back(row);
    ++completed;
    if (row.status.rfind("error:", 0) == 0 && first_error.empty()) {
      first_error = row.map + " " + row.planner + " agents " + std::to_string(row.agents) +
                    " trial " + std::to_string(row.trial) + ": " + row.status.substr(6);
      if (config.fail_fast) stop.store(true);
    }
    const auto now = Clock::now();
    if (now - last_report > std::chrono::seconds(2) || completed == todo.size()) {
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - stage2_start).count();
      const double rate = static_cast<double>(completed) / std::max(elapsed, 1e-9);
      const double eta = static_cast<double>(todo.size() - completed) / std::max(rate, 1e-9);
      char line[256];
      std::snprintf(line, sizeof(line), "eval: %zu/%zu trials (%.0f%%), %.1f trials/s, eta %s",
                    completed, todo.size(), 100.0 * static_cast<double>(completed) /
                                                static_cast<double>(todo.size()),
                    rate, format_duration(eta).c_str());
      log_info(line);
    }
  };
  const int threads = config.threads > 0
                          ? config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (dispatcher != nullptr) {
    dispatcher->dispatch(sweep, todo, threads, record, stop);
  } else {
    sweep.run_pool(todo, threads, record, stop);
  }
  outcome.ran = static_cast<int>(completed);
  if (config.fail_fast && !first_error.empty()) {
    throw PlanningError("trial failed (--fail-fast): " + first_error);
  }
  if (!first_error.empty()) log_warning("eval: some trials failed; first: " + first_error);

  // Stage 3: trials.csv in job order, so that it is the same whatever the thread count, then the
  // summaries.
  outcome.rows = sweep.in_job_order(rows);
  std::string csv = trials_csv_header() + "\n";
  for (const TrialRow& row : outcome.rows) csv += to_csv_line(row) + "\n";
  write_file_atomic(csv_path, csv);

  const auto& maps = sweep.maps();
  const auto agents = team_sizes(config);
  std::string md = "# Evaluation summary\n\n";
  std::string summary_csv;
  bool header = true;
  std::vector<std::string> scopes;
  if (maps.size() > 1) scopes.push_back("");
  for (const auto& m : maps) scopes.push_back(m.name);
  const std::string ratio_to =
      std::find(config.planners.begin(), config.planners.end(), "hungarian") != config.planners.end()
          ? "hungarian"
          : "";
  for (const auto& scope : scopes) {
    for (Metric metric : {Metric::kMeanDistance, Metric::kMakespan, Metric::kGap}) {
      const auto table = make_summary(outcome.rows, metric, scope, config.planners, agents);
      md += "## " + (scope.empty() ? std::string("all maps") : scope) + ": " +
            (metric == Metric::kMeanDistance ? "distance per agent (cells)"
             : metric == Metric::kMakespan   ? "makespan (cells)"
                                             : "makespan gap to the lower bound") +
            "\n\n" + to_markdown(table, metric == Metric::kGap ? "" : ratio_to) + "\n";
      summary_csv += to_csv(table, header);
      header = false;
    }
  }
  write_file_atomic(out_dir / "summary.md", md);
  write_file_atomic(out_dir / "summary.csv", summary_csv);

  outcome.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  manifest.config = identity;
  manifest.config["threads"] = threads;
  if (dispatcher != nullptr) manifest.config["dispatch"] = dispatcher->describe();
  manifest.finished_utc = utc_now_iso8601();
  manifest.wall_s = outcome.wall_s;
  manifest.stages["trials"] = std::chrono::duration<double>(Clock::now() - stage2_start).count();
  double seg_s = 0.0;
  for (const auto& m : maps) seg_s += m.segmentation_s;
  manifest.stages["segmentation"] = seg_s;
  write_manifest(out_dir, manifest);
  return outcome;
}

}  // namespace magex::exp
