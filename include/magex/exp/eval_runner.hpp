// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "magex/exp/map_source.hpp"
#include "magex/exp/trial.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/plan/planner.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/sim/sim_config.hpp"

namespace magex::exp {

/// An evaluation sweep: every planner on every map for every team size, `trials` random starts
/// each (the same starts for every planner and team size).
struct EvalConfig {
  std::vector<MapSource> maps;
  int agents_min = 1;
  int agents_max = 10;
  /// The team sizes when not every size of agents_min..agents_max (e.g. 4, 6, 8, 10); ascending,
  /// within the range. Empty: the whole range.
  std::vector<int> agents_list;
  int trials = 20;
  std::vector<std::string> planners = {"frontier", "graph-frontier", "hungarian", "mtsp"};
  std::uint64_t seed = 0;
  sim::SimConfig sim;
  plan::PlannerConfig planner;
  SegmentationSettings segmentation;
  int threads = 0;          ///< 0: all cores; results do not depend on it
  bool wall_time = true;    ///< fill trials.csv's wall_s (the only column that varies run to run)
  bool fail_fast = false;   ///< stop at the first failed trial instead of recording it
  /// Write plan::team_makespan_lower_bound (per start and team size) to trials.csv's
  /// lower_bound column instead of the any-team plan::makespan_lower_bound.
  bool team_lower_bound = false;
  /// Throws ConfigError: empty or inverted agent range, zero trials, unknown or no planners.
  void validate() const;
  /// Everything that determines the results (not threads): compared on resume.
  nlohmann::json identity() const;
};

/// What a sweep did.
struct EvalOutcome {
  std::vector<TrialRow> rows;  ///< every trial, in job order (map, planner, agents, trial)
  int ran = 0;                 ///< trials run now
  int reused = 0;              ///< trials found finished in the output folder
  double wall_s = 0.0;
};

/// The jobs of a sweep in job order (map, planner, agents, trial) with what they share prepared:
/// maps, segmentations, region graphs, starts and lower bounds. Every process of a distributed
/// sweep (magex::dist) prepares its own, identically, and runs its share of the jobs.
class EvalSweep {
 public:
  /// Validates `config` and prepares its maps (logged at info level). Throws ConfigError for a
  /// map given twice, and what exp::prepare throws.
  explicit EvalSweep(const EvalConfig& config);
  const EvalConfig& config() const { return config_; }
  const std::vector<PreparedMap>& maps() const { return maps_; }
  /// The number of jobs: maps x planners x team sizes x trials.
  std::size_t num_jobs() const { return jobs_.size(); }
  /// The jobs (ascending indices) whose trial is not among `rows` (matched by map, planner,
  /// agents and trial): what a resumed sweep still has to run.
  std::vector<std::size_t> unfinished(const std::vector<TrialRow>& rows) const;
  /// Runs job j: a failed trial is a row with status error:<message>. Thread-safe.
  TrialRow run(std::size_t j) const;
  /// Runs `jobs` on up to `threads` threads, calling on_row (possibly from several threads at
  /// once) as each finishes. Takes no new job once `stop` is set; an exception thrown by on_row
  /// sets `stop` and is rethrown once the pool has drained.
  void run_pool(const std::vector<std::size_t>& jobs, int threads,
                const std::function<void(const TrialRow&)>& on_row, std::atomic<bool>& stop) const;
  /// The rows among `rows` of this sweep's jobs, in job order (one per job at most).
  std::vector<TrialRow> in_job_order(const std::vector<TrialRow>& rows) const;

 private:
  struct Job {
    std::size_t map_index;
    std::string planner;
    int agents;
    int trial;
  };
  struct StartInfo {
    Cell start;
    double lower_bound;
    std::vector<double> team_bounds;  // per team size from agents_min, when asked for
  };
  EvalConfig config_;
  std::vector<PreparedMap> maps_;
  std::vector<std::vector<StartInfo>> starts_;  // per map, per trial
  std::vector<Job> jobs_;
};

/// Runs a sweep's unfinished trials somewhere else than a plain thread pool: magex::dist spreads
/// them over MPI ranks. run_eval calls dispatch() once, with everything prepared.
class TrialDispatcher {
 public:
  virtual ~TrialDispatcher() = default;
  /// Runs the jobs `todo` of `sweep` (ascending job indices) and passes every finished row to
  /// `record` (thread-safe; it may throw an I/O error, which must reach the caller). Stops
  /// handing out jobs once `stop` is set (--fail-fast, an I/O error). `threads`: this process's
  /// thread count.
  virtual void dispatch(const EvalSweep& sweep, const std::vector<std::size_t>& todo, int threads,
                        const std::function<void(const TrialRow&)>& record,
                        std::atomic<bool>& stop) = 0;
  /// What the manifest records about the dispatch (e.g. {"mpi_ranks": 3}).
  virtual nlohmann::json describe() const = 0;
};

/// Runs the sweep into `out_dir`: trials.csv (each row appended as its trial finishes, rewritten
/// in job order at the end), summary.md, summary.csv, eval_config.json, manifest.json. Rerunning
/// with the same folder skips finished trials; a folder holding results of another
/// configuration is refused (InputError). Progress goes to stderr. With a `dispatcher` the
/// unfinished trials are run through it (the files are the same), else on a thread pool here.
EvalOutcome run_eval(const EvalConfig& config, const std::filesystem::path& out_dir,
                     const std::string& command_line = "",
                     TrialDispatcher* dispatcher = nullptr);

/// The agent counts of a config: agents_list, or agents_min..agents_max when it is empty.
std::vector<int> team_sizes(const EvalConfig& config);

}  // namespace magex::exp
