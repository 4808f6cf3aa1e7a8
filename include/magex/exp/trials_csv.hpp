// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace magex::exp {

/// One row of trials.csv (FORMATS.md): a finished trial.
struct TrialRow {
  std::string map;
  std::string planner;
  int agents = 0;
  int trial = 0;
  std::uint64_t seed = 0;
  int start_x = 0;
  int start_y = 0;
  double mean_distance = 0.0;
  double makespan = 0.0;
  std::optional<double> lower_bound;  ///< empty until computed
  double coverage = 0.0;
  std::int64_t decisions = 0;
  std::optional<double> wall_s;       ///< empty when timing is left out (deterministic output)
  std::string status = "ok";          ///< ok, step_cap, stalled or error:<message>
  /// When a region node counted as explored (plan::to_string(ExploredRule)): one rule shared by
  /// every graph planner of a run, recorded with each result (column added after FORMATS.md's).
  std::string explored_rule;
};

/// The header line of trials.csv.
std::string trials_csv_header();
/// A row as one CSV line (no newline). Floats are printed with fixed precision so that equal
/// results give equal bytes; text fields are quoted when they need it.
std::string to_csv_line(const TrialRow& row);
/// Parses a data line written by to_csv_line. Throws InputError(path, ..., line) when malformed.
TrialRow parse_trial_row(const std::string& line, const std::string& path, int line_number);
/// Reads every row of a trials.csv (header checked). A last line without its newline (a write
/// cut short by a crash) is ignored with a warning. Throws InputError on a wrong header or a
/// malformed complete row.
std::vector<TrialRow> read_trials_csv(const std::filesystem::path& path);

/// Appends rows to trials.csv, each flushed to disk as soon as it is written; writes the header
/// when the file is new or empty.
class TrialsCsvWriter {
 public:
  explicit TrialsCsvWriter(std::filesystem::path path);
  void append(const TrialRow& row);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace magex::exp
