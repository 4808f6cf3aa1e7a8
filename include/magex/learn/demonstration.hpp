// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/env/environment.hpp"
#include "magex/learn/policy.hpp"
#include "magex/learn/scaled_laplacian.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/world.hpp"

namespace magex::learn {

/// Version of the demonstration file format (demos.bin).
inline constexpr int kDemoFormatVersion = 1;

/// One turn of a recorded episode: what the student would see and what the teacher chose.
struct DemoTurn {
  int nodes = 0;                    ///< n
  std::vector<int> agents;          ///< the turn's rows (env::Turn::agents)
  std::vector<std::uint8_t> valid;  ///< n flags, 1 = a row may choose the node
  std::vector<float> observations;  ///< rows x n x F, row-major (Environment::observations)
  /// Per row, the teacher's node, or -1 (the teacher gave none: keep going, or wait).
  std::vector<int> choices;
  /// Optional per-candidate teacher values, per row: value_counts[r] (node, value) pairs in
  /// value_nodes / values, rows in order. Empty value_counts = no values for this turn. A value
  /// is what the teacher says the choice is worth for the team (a rollout teacher: minus the
  /// team's remaining cost when row r's agent heads for the node); larger is better.
  std::vector<int> value_counts;
  std::vector<int> value_nodes;
  std::vector<float> values;
  int rows() const { return static_cast<int>(agents.size()); }
  bool has_values() const { return !value_counts.empty(); }
};

/// One recorded episode.
struct DemoEpisode {
  std::uint64_t episode = 0;  ///< its number in the run (its draws come from the seed and this)
  std::uint32_t map = 0;      ///< an index into DemoHeader::maps
  int agents = 0;
  Cell start;
  double mean_distance = 0.0;      ///< the episode's outcome as played
  std::int64_t student_turns = 0;  ///< turns the student acted on (DAgger), else 0
  std::vector<DemoTurn> turns;
};

/// A map of a demonstration run: its name and the graph operator L~ the network reads.
struct DemoMap {
  std::string name;
  std::shared_ptr<const ScaledLaplacian> graph;
};

/// What every episode of a run shares, written once at the start of demos.bin.
struct DemoHeader {
  std::string feature_set;  ///< env::FeatureSet name
  int features = 0;         ///< F
  std::string decision;     ///< the decision rule of the episodes
  std::string teacher;      ///< the teacher's name
  std::vector<DemoMap> maps;
  /// The target semantics of the episodes (ChebGcnConfig::graph_target, graph_redecide),
  /// recorded after the maps only when not centre, so centre-target files are as they were.
  std::string graph_target = "centre";
  std::string graph_redecide = "seen";
  /// ChebGcnConfig::explored_rule: "cells" or empty, recorded after the target semantics only
  /// when not empty.
  std::string explored_rule;
};

/// A demonstration file: DIR/demos.bin, in magex's binary serialiser (core/binary_io.hpp). A
/// sequence of records, each a uint64 byte count, the record's bytes, then the count again (so
/// a torn last record is recognised): first the header (format "magex-demos", version, feature
/// set, F, decision rule, teacher, per map its name and L~ in CSR form, then, when not centre, the
/// graph target and redecide rule), then one record per
/// episode, appended and flushed to disk as each finishes. A killed run keeps every finished
/// episode; reopening drops a torn tail.
class DemoWriter {
 public:
  /// Starts `path` with `header`; or, when `resume` and the file exists, checks its header
  /// against `header` (refusing a different run: InputError naming the field) and keeps its
  /// complete episodes (a torn tail is cut off). Throws InputError when the file exists and
  /// `resume` is off.
  DemoWriter(const std::filesystem::path& path, const DemoHeader& header, bool resume);
  /// Episodes already in the file (after a resume), i.e. the next episode's number.
  std::uint64_t episodes() const { return episodes_; }
  /// Appends one episode and flushes it to disk.
  void append(const DemoEpisode& episode);

 private:
  std::filesystem::path path_;
  std::uint64_t episodes_ = 0;
};

/// Everything in a demonstration file.
struct Demonstrations {
  DemoHeader header;
  std::vector<DemoEpisode> episodes;
};
/// Reads DIR/demos.bin (or a file path). A torn last record is ignored; anything else wrong is
/// one InputError naming the file.
Demonstrations read_demonstrations(const std::filesystem::path& path);

/// A teacher's answer at one turn: per row a node or -1, and optionally per-candidate values.
struct TeacherLabels {
  std::vector<int> choices;
  /// Per row, (node, value) pairs; empty = the teacher gives no values.
  std::vector<std::vector<std::pair<int, float>>> values;
};

/// A teacher that labels the environment's turns. The recorder calls reset() at the episode's
/// start, shows it every step through watcher(), and asks label() at every turn, whoever acts.
/// A teacher that can say what each candidate is worth (a rollout planner's per-(agent, region)
/// team cost) fills TeacherLabels::values; the file format and the trainer take them as they are.
class Teacher {
 public:
  virtual ~Teacher() = default;
  virtual std::string name() const = 0;
  /// Starts an episode on `problem` (the map, graph, start, team).
  virtual void reset(const plan::Problem& problem) = 0;
  /// Shown every cell an agent enters (env::Environment::set_watcher); null for none.
  virtual sim::Controller* watcher() = 0;
  /// Labels the current turn of `environment` (not done): labels.choices gets one entry per row,
  /// each a node the turn allows or -1.
  virtual void label(const env::Environment& environment, TeacherLabels& labels) = 0;
};

/// Any registered planner as a teacher (plan::PlannerRegistry): at a turn it plans for the
/// turn's idle agents on the environment's World, and each assignment's target cell becomes its
/// agent's node (the node whose centre it is, else the segment holding it); a node the turn does
/// not allow, or one another row took, becomes -1. No values.
class PlannerTeacher final : public Teacher {
 public:
  PlannerTeacher(const std::string& planner, const plan::PlannerConfig& config);
  std::string name() const override { return name_; }
  void reset(const plan::Problem& problem) override;
  sim::Controller* watcher() override { return controller_.get(); }
  void label(const env::Environment& environment, TeacherLabels& labels) override;

 private:
  std::string name_;
  std::unique_ptr<plan::Planner> planner_;
  std::unique_ptr<plan::PlannerController> controller_;
  /// Frontier targets with redecide explored: the planner is asked for every idle agent of the
  /// event (those the environment keeps on their region get no turn but are idle to it).
  bool plan_for_all_idle_ = false;
  const seg::RegionGraph* graph_ = nullptr;
};

/// Makes a teacher by name.
using TeacherFactory =
    std::function<std::unique_ptr<Teacher>(const std::string& name, const plan::PlannerConfig&)>;
/// Registers a teacher that is not just a planner (one that gives values, say) under `name`; it
/// takes precedence over a planner of the same name. Thread-safe.
void register_teacher(const std::string& name, TeacherFactory factory);
/// The teacher `name`: a registered teacher, else a PlannerTeacher on the planner of that name
/// (ConfigError "unknown planner" otherwise).
std::unique_ptr<Teacher> make_teacher(const std::string& name, const plan::PlannerConfig& config);

/// Settings of a demonstration run.
struct DemoConfig {
  env::EnvConfig environment;  ///< features, decision rule (team for Hungarian), explored rule
  int agents_min = 1;
  int agents_max = 10;
  std::int64_t episodes = 100;
  std::uint64_t seed = 1;
  /// DAgger (Ross, Gordon and Bagnell 2011, "A reduction of imitation learning and structured
  /// prediction to no-regret online learning", AISTATS): at each turn the student acts with
  /// probability beta (and the teacher still labels the turn); 0 = the teacher always acts.
  double beta = 0.0;
  void validate() const;
};

/// Records demonstrations: episode e draws (from the seed and e alone) a map, a team size and a
/// start cell, plays through env::Environment with the teacher's labels (or, with probability
/// beta per turn, the student's greedy choices) and returns the recorded episode.
/// Deterministic for a seed.
class DemoRecorder {
 public:
  /// `student` is needed when config.beta > 0 (the student must read config's feature set).
  DemoRecorder(const DemoConfig& config, std::vector<env::EnvMap> maps,
               std::vector<std::shared_ptr<const ScaledLaplacian>> operators, Teacher& teacher,
               Policy* student = nullptr);
  DemoEpisode record(std::uint64_t episode);

 private:
  DemoConfig config_;
  std::vector<env::EnvMap> maps_;
  std::vector<std::shared_ptr<const ScaledLaplacian>> operators_;
  Teacher* teacher_;
  Policy* student_;
};

}  // namespace magex::learn
