// SPDX-License-Identifier: MIT
#include "magex/exp/learning_curves.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/training_run.hpp"
#include "magex/exp/trial.hpp"
#include "magex/viz/plot.hpp"

namespace magex::exp {
namespace {

namespace fs = std::filesystem;

using CurveKey = std::pair<std::string, int>;

std::string curve_row(const CurvePoint& p, const LearningCurvesConfig& config) {
  return p.mode + "," + std::to_string(p.agents) + "," + std::to_string(config.train.episodes) +
         "," + std::to_string(config.last) + "," + format_number(p.mean_distance) + "," +
         format_number(p.std_distance) + "," + format_number(p.coverage);
}

std::map<CurveKey, CurvePoint> read_finished(const fs::path& csv,
                                             const LearningCurvesConfig& config) {
  std::map<CurveKey, CurvePoint> done;
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  if (line != kFigure5CsvHeader) {
    throw InputError(csv.string(), "unexpected header, expected " + std::string(kFigure5CsvHeader));
  }
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || in.eof())
      continue;  // a torn last line (no newline) is dropped
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');)
      f.push_back(item);
    const std::string where = csv.string() + ":" + std::to_string(line_no);
    if (f.size() != 7) {
      throw InputError(where, "expected 7 columns, found " + std::to_string(f.size()));
    }
    CurvePoint p;
    try {
      p.mode = f[0];
      p.agents = std::stoi(f[1]);
      if (std::stoll(f[2]) != config.train.episodes || std::stoll(f[3]) != config.last) {
        throw InputError(where, "a row for " + f[2] + " episodes (last " + f[3] +
                                    "), the options ask for " +
                                    std::to_string(config.train.episodes) + " (last " +
                                    std::to_string(config.last) + "); use another --out");
      }
      p.mean_distance = std::stod(f[4]);
      p.std_distance = std::stod(f[5]);
      p.coverage = std::stod(f[6]);
    } catch (const std::invalid_argument&) {
      throw InputError(where, "expected numbers in columns 2-7");
    } catch (const std::out_of_range&) {
      throw InputError(where, "a number out of range");
    }
    done[{p.mode, p.agents}] = p;
  }
  return done;
}

}  // namespace

void LearningCurvesConfig::validate() const {
  if (modes.empty())
    throw ConfigError("modes", "(none)", "must name at least one mode");
  if (agents_min < 1 || agents_max < agents_min) {
    throw ConfigError("agents", std::to_string(agents_min) + "-" + std::to_string(agents_max),
                      "must be a range MIN-MAX with 1 <= MIN <= MAX");
  }
  if (train.episodes < 1) {
    throw ConfigError("episodes", std::to_string(train.episodes), "must be >= 1");
  }
  if (threads < 0)
    throw ConfigError("threads", std::to_string(threads), "must be >= 0");
  if (last < 1 || last > train.episodes) {
    throw ConfigError("last", std::to_string(last),
                      "must be in [1, episodes = " + std::to_string(train.episodes) + "]");
  }
  learn::TrainConfig t = train;
  t.agents_min = agents_min;
  t.agents_max = agents_max;
  training_params().validate(t);  // the rows' constraints (a distance prior's feature set)
  t.validate();
  segmentation.validate();
  map.validate();
}

std::vector<CurvePoint> run_learning_curves(const LearningCurvesConfig& config,
                                            const fs::path& dir, const std::string& command_line) {
  config.validate();
  const auto started = std::chrono::steady_clock::now();
  const PreparedMap prepared =
      prepare(config.map, config.segmentation, config.train.sim.sensor_range_cells);
  const std::vector<learn::TrainingMap> maps = {{prepared.name, &prepared.map, &prepared.graph}};

  Manifest manifest;
  manifest.command = "learning-curves";
  manifest.command_line = command_line;
  manifest.config = training_identity(config.train);
  manifest.config["agents"] =
      std::to_string(config.agents_min) + "-" + std::to_string(config.agents_max);
  manifest.config["mode"] = nlohmann::json::array();
  for (learn::TrainMode mode : config.modes)
    manifest.config["mode"].push_back(learn::to_string(mode));
  manifest.config["last"] = config.last;
  manifest.config["map"] = prepared.name;
  manifest.config["segmentation"] = config.segmentation.to_json();
  manifest.started_utc = utc_now_iso8601();

  const fs::path csv = dir / "figure5.csv";
  std::map<CurveKey, CurvePoint> done;
  if (fs::exists(csv)) {
    // The rows kept must come from the same settings; a row is per mode and team size, so those
    // two may change.
    check_resumed_config(dir / "manifest.json", manifest.config, {"agents", "mode"});
    done = read_finished(csv, config);
    // Rewritten without a torn tail, so the rows appended next start on a line of their own.
    std::string text = std::string(kFigure5CsvHeader) + "\n";
    for (const auto& [key, p] : done)
      text += curve_row(p, config) + "\n";
    write_file_atomic(csv, text);
  } else {
    write_file_atomic(csv, std::string(kFigure5CsvHeader) + "\n");
  }
  write_manifest(dir, manifest);
  std::vector<std::pair<learn::TrainMode, int>> pending;
  for (learn::TrainMode mode : config.modes) {
    for (int n = config.agents_min; n <= config.agents_max; ++n) {
      if (!done.count({learn::to_string(mode), n}))
        pending.emplace_back(mode, n);
    }
  }
  std::mutex mutex;  // guards done, the CSV and the first error
  std::exception_ptr error;
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < pending.size(); i = next++) {
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (error)
          return;
      }
      try {
        const auto [mode, n] = pending[i];
        const auto t0 = std::chrono::steady_clock::now();
        learn::TrainConfig tc = config.train;
        tc.mode = mode;
        tc.agents_min = tc.agents_max = n;
        learn::Trainer trainer(tc, maps);
        double sum = 0.0;
        double sum_sq = 0.0;
        double coverage = 0.0;
        while (trainer.episode() < tc.episodes) {
          const learn::EpisodeLog log = trainer.run_episode();
          if (log.episode >= tc.episodes - config.last) {
            sum += log.mean_distance;
            sum_sq += log.mean_distance * log.mean_distance;
            coverage += log.coverage;
          }
        }
        const auto k = static_cast<double>(config.last);
        CurvePoint p;
        p.mode = learn::to_string(mode);
        p.agents = n;
        p.mean_distance = sum / k;
        p.std_distance = std::sqrt(std::max(sum_sq / k - p.mean_distance * p.mean_distance, 0.0));
        p.coverage = coverage / k;
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::lock_guard<std::mutex> lock(mutex);
        append_line_durable(csv, curve_row(p, config));
        done[{p.mode, n}] = p;
        log_info("figure 5 [" + std::to_string(++finished) + "/" + std::to_string(pending.size()) +
                 "] " + p.mode + " with " + std::to_string(n) + " agents: mean distance " +
                 format_number(p.mean_distance) + " over the last " + std::to_string(config.last) +
                 " episodes (" + format_number(wall) + " s)");
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error)
          error = std::current_exception();
      }
    }
  };
  const int threads = config.threads > 0
                          ? config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(threads, static_cast<int>(pending.size())); ++t)
    pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool)
    t.join();
  if (error)
    std::rethrow_exception(error);
  // In a fixed order, whatever order the trainings finished in.
  std::string text = std::string(kFigure5CsvHeader) + "\n";
  for (learn::TrainMode mode : config.modes) {
    for (int n = config.agents_min; n <= config.agents_max; ++n) {
      text += curve_row(done.at({learn::to_string(mode), n}), config) + "\n";
    }
  }
  write_file_atomic(csv, text);
  viz::LinePlot plot;
  plot.title = "MAG-DQN on " + prepared.name + ": mean distance of the last " +
               std::to_string(config.last) + " of " + std::to_string(config.train.episodes) +
               " episodes";
  plot.x_label = "agents";
  plot.y_label = "distance per agent (cells)";
  plot.y_includes_zero = true;
  std::vector<CurvePoint> points;
  for (learn::TrainMode mode : config.modes) {
    viz::Series s;
    s.name = learn::to_string(mode);
    std::vector<double> err;
    for (int n = config.agents_min; n <= config.agents_max; ++n) {
      const CurvePoint& p = done.at({s.name, n});
      points.push_back(p);
      s.xs.push_back(n);
      s.ys.push_back(p.mean_distance);
      err.push_back(p.std_distance);
    }
    s.y_err = err;
    plot.series.push_back(std::move(s));
  }
  viz::render_line_plot(dir / "figure5.png", plot);
  manifest.finished_utc = utc_now_iso8601();
  manifest.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  write_manifest(dir, manifest);
  return points;
}

}  // namespace magex::exp
