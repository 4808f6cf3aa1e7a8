// SPDX-License-Identifier: MIT
#include "magex/learn/demonstration.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "magex/core/binary_io.hpp"
#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/rng.hpp"

namespace magex::learn {
namespace {

constexpr const char* kDemoFormat = "magex-demos";
constexpr const char* kWhat = "not a usable demonstration file";
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 31;

std::filesystem::path demo_file(const std::filesystem::path& path) {
  return std::filesystem::is_directory(path) ? path / "demos.bin" : path;
}

std::string header_bytes(const DemoHeader& h) {
  BinaryWriter w;
  w.put_string(kDemoFormat);
  w.put<std::int32_t>(kDemoFormatVersion);
  w.put_string(h.feature_set);
  w.put<std::int32_t>(h.features);
  w.put_string(h.decision);
  w.put_string(h.teacher);
  w.put<std::uint64_t>(h.maps.size());
  for (const DemoMap& m : h.maps) {
    w.put_string(m.name);
    w.put<std::int32_t>(m.graph->nodes());
    w.put_span(m.graph->row_starts());
    w.put_span(m.graph->columns());
    w.put_span(m.graph->values());
  }
  if (h.graph_target != "centre" || h.graph_redecide != "seen" || !h.explored_rule.empty()) {
    w.put_string(h.graph_target);
    w.put_string(h.graph_redecide);
  }
  if (!h.explored_rule.empty())
    w.put_string(h.explored_rule);
  return w.take();
}

std::string episode_bytes(const DemoEpisode& e) {
  BinaryWriter w;
  w.put<std::uint64_t>(e.episode);
  w.put<std::uint32_t>(e.map);
  w.put<std::int32_t>(e.agents);
  w.put<std::int32_t>(e.start.x);
  w.put<std::int32_t>(e.start.y);
  w.put<double>(e.mean_distance);
  w.put<std::int64_t>(e.student_turns);
  w.put<std::uint64_t>(e.turns.size());
  for (const DemoTurn& t : e.turns) {
    w.put<std::int32_t>(t.nodes);
    w.put_vector(t.agents);
    w.put_vector(t.valid);
    w.put_vector(t.observations);
    w.put_vector(t.choices);
    w.put_vector(t.value_counts);
    w.put_vector(t.value_nodes);
    w.put_vector(t.values);
  }
  return w.take();
}

// A record: its byte count, its bytes, the count again.
std::string framed(const std::string& bytes) {
  BinaryWriter w;
  w.put<std::uint64_t>(bytes.size());
  std::string out = w.take();
  out += bytes;
  out.append(out.data(), sizeof(std::uint64_t));
  return out;
}

// The complete records of a file's bytes, and where the last complete one ends.
std::vector<std::string> records(const std::string& bytes, std::size_t& end) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  end = 0;
  while (bytes.size() - pos >= 2 * sizeof(std::uint64_t)) {
    std::uint64_t count = 0;
    std::memcpy(&count, bytes.data() + pos, sizeof count);
    if (count > bytes.size() - pos - 2 * sizeof(std::uint64_t))
      break;
    std::uint64_t trailer = 0;
    std::memcpy(&trailer, bytes.data() + pos + sizeof count + count, sizeof trailer);
    if (trailer != count)
      break;
    out.push_back(bytes.substr(pos + sizeof count, count));
    pos += 2 * sizeof(std::uint64_t) + count;
    end = pos;
  }
  return out;
}

DemoHeader parse_header(std::string bytes, const std::string& source) {
  BinaryReader r(std::move(bytes), source, kWhat);
  if (r.get_string(64) != kDemoFormat)
    r.fail("format is not '" + std::string(kDemoFormat) + "'");
  const auto version = r.get<std::int32_t>();
  if (version != kDemoFormatVersion)
    r.fail("format version " + std::to_string(version) + ", this build reads " +
           std::to_string(kDemoFormatVersion));
  DemoHeader h;
  h.feature_set = r.get_string(256);
  h.features = r.get<std::int32_t>();
  h.decision = r.get_string(64);
  h.teacher = r.get_string(256);
  const auto maps = r.get<std::uint64_t>();
  if (maps > 1'000'000)
    r.fail("implausible map count " + std::to_string(maps));
  for (std::uint64_t i = 0; i < maps; ++i) {
    DemoMap m;
    m.name = r.get_string(4096);
    const auto n = r.get<std::int32_t>();
    const auto starts = r.get_vector<int>(kMaxCount);
    const auto cols = r.get_vector<int>(kMaxCount);
    const auto vals = r.get_vector<float>(kMaxCount);
    if (n < 1 || starts.size() != static_cast<std::size_t>(n) + 1 || cols.size() != vals.size() ||
        starts.back() != static_cast<int>(cols.size()))
      r.fail("map '" + m.name + "': inconsistent graph operator");
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
    for (int v = 0; v < n; ++v) {
      for (int k = starts[v]; k < starts[v + 1]; ++k) {
        if (k < 0 || cols[k] < 0 || cols[k] >= n)
          r.fail("map '" + m.name + "': inconsistent graph operator");
        dense(v, cols[k]) = vals[k];
      }
    }
    m.graph = std::make_shared<const ScaledLaplacian>(dense);
    h.maps.push_back(std::move(m));
  }
  if (!r.at_end()) {  // the target semantics, recorded when not centre
    h.graph_target = r.get_string(64);
    h.graph_redecide = r.get_string(64);
    if ((h.graph_target != "centre" && h.graph_target != "frontier" && h.graph_target != "view") ||
        (h.graph_redecide != "seen" && h.graph_redecide != "explored"))
      r.fail("unknown target semantics '" + h.graph_target + "/" + h.graph_redecide + "'");
  }
  if (!r.at_end()) {  // the explored rule, recorded when cells
    h.explored_rule = r.get_string(64);
    if (h.explored_rule != "cells")
      r.fail("unknown explored rule '" + h.explored_rule + "'");
  }
  if (!r.at_end())
    r.fail("bytes left over after the header");
  return h;
}

DemoEpisode parse_episode(std::string bytes, const std::string& source, const DemoHeader& h) {
  BinaryReader r(std::move(bytes), source, kWhat);
  DemoEpisode e;
  e.episode = r.get<std::uint64_t>();
  e.map = r.get<std::uint32_t>();
  if (e.map >= h.maps.size())
    r.fail("episode " + std::to_string(e.episode) + ": map index out of range");
  e.agents = r.get<std::int32_t>();
  e.start.x = r.get<std::int32_t>();
  e.start.y = r.get<std::int32_t>();
  e.mean_distance = r.get<double>();
  e.student_turns = r.get<std::int64_t>();
  const auto turns = r.get<std::uint64_t>();
  if (turns > kMaxCount)
    r.fail("implausible turn count");
  const int n = h.maps[e.map].graph->nodes();
  for (std::uint64_t i = 0; i < turns; ++i) {
    DemoTurn t;
    t.nodes = r.get<std::int32_t>();
    t.agents = r.get_vector<int>(kMaxCount);
    t.valid = r.get_vector<std::uint8_t>(kMaxCount);
    t.observations = r.get_vector<float>(kMaxCount);
    t.choices = r.get_vector<int>(kMaxCount);
    t.value_counts = r.get_vector<int>(kMaxCount);
    t.value_nodes = r.get_vector<int>(kMaxCount);
    t.values = r.get_vector<float>(kMaxCount);
    const std::size_t rows = t.agents.size();
    bool ok = t.nodes == n && t.valid.size() == static_cast<std::size_t>(n) &&
              t.observations.size() == rows * static_cast<std::size_t>(n) * h.features &&
              t.choices.size() == rows &&
              (t.value_counts.empty() || t.value_counts.size() == rows) &&
              t.value_nodes.size() == t.values.size();
    std::size_t total = 0;
    for (int c : t.value_counts) {
      ok = ok && c >= 0;
      total += static_cast<std::size_t>(std::max(c, 0));
    }
    ok = ok && total == t.values.size();
    for (int c : t.choices)
      ok = ok && c >= -1 && c < n;
    for (int v : t.value_nodes)
      ok = ok && v >= 0 && v < n;
    if (!ok)
      r.fail("episode " + std::to_string(e.episode) + ", turn " + std::to_string(i) +
             ": sizes do not fit the graph and the feature count");
    e.turns.push_back(std::move(t));
  }
  if (!r.at_end())
    r.fail("bytes left over in episode " + std::to_string(e.episode));
  return e;
}

void append_durable(const std::filesystem::path& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(path.string(),
                     std::string("cannot open for appending: ") + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0) {
      if (errno == EINTR)
        continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      throw InputError(path.string(), "cannot write: " + reason);
    }
    done += static_cast<std::size_t>(k);
  }
  ::fdatasync(fd);
  ::close(fd);
}

std::mutex& teacher_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, TeacherFactory>& teacher_factories() {
  static std::map<std::string, TeacherFactory> f;
  return f;
}

}  // namespace

DemoWriter::DemoWriter(const std::filesystem::path& path, const DemoHeader& header, bool resume)
    : path_(demo_file(path)) {
  const std::string head = header_bytes(header);
  if (std::filesystem::exists(path_)) {
    if (!resume)
      throw InputError(path_.string(), "already exists; pass --resume to continue it");
    std::string bytes = read_file(path_, std::uint64_t{1} << 40);
    std::size_t end = 0;
    const std::vector<std::string> recs = records(bytes, end);
    if (recs.empty()) {
      std::filesystem::resize_file(path_, 0);
    } else {
      if (recs.front() != head) {
        const DemoHeader old = parse_header(recs.front(), path_.string());
        std::string field = "maps";
        if (old.feature_set != header.feature_set)
          field = "feature set ('" + old.feature_set + "' and '" + header.feature_set + "')";
        else if (old.decision != header.decision)
          field = "decision rule ('" + old.decision + "' and '" + header.decision + "')";
        else if (old.teacher != header.teacher)
          field = "teacher ('" + old.teacher + "' and '" + header.teacher + "')";
        else if (old.graph_target != header.graph_target ||
                 old.graph_redecide != header.graph_redecide ||
                 old.explored_rule != header.explored_rule)
          field = "target semantics ('" + old.graph_target + "/" + old.graph_redecide + "' and '" +
                  header.graph_target + "/" + header.graph_redecide + "')";
        throw InputError(path_.string(), "was recorded with another " + field +
                                             " than this run's; use another --out");
      }
      episodes_ = recs.size() - 1;
      if (end != bytes.size())
        std::filesystem::resize_file(path_, end);  // a torn tail
      return;
    }
  }
  append_durable(path_, framed(head));
}

void DemoWriter::append(const DemoEpisode& episode) {
  append_durable(path_, framed(episode_bytes(episode)));
  ++episodes_;
}

Demonstrations read_demonstrations(const std::filesystem::path& path) {
  const std::filesystem::path file = demo_file(path);
  const std::string source = file.string();
  const std::string bytes = read_file(file, std::uint64_t{1} << 40);
  std::size_t end = 0;
  std::vector<std::string> recs = records(bytes, end);
  if (recs.empty())
    throw InputError(source, std::string(kWhat) + ": no header");
  Demonstrations out;
  out.header = parse_header(std::move(recs.front()), source);
  for (std::size_t i = 1; i < recs.size(); ++i)
    out.episodes.push_back(parse_episode(std::move(recs[i]), source, out.header));
  return out;
}

PlannerTeacher::PlannerTeacher(const std::string& planner, const plan::PlannerConfig& config)
    : name_(planner),
      planner_(plan::PlannerRegistry::instance().create(planner, config)),
      plan_for_all_idle_(config.graph_target != plan::GraphTarget::kCentre &&
                         config.graph_redecide == plan::GraphRedecide::kExplored) {
  controller_ = std::make_unique<plan::PlannerController>(*planner_);
}

void PlannerTeacher::reset(const plan::Problem& problem) {
  graph_ = problem.graph;
  planner_->reset(problem);
}

void PlannerTeacher::label(const env::Environment& environment, TeacherLabels& labels) {
  const env::Turn& turn = environment.turn();
  labels.choices.assign(turn.agents.size(), -1);
  labels.values.clear();
  std::vector<int> idle(turn.idle.begin(), turn.idle.end());
  if (plan_for_all_idle_) {
    // The simulator's idle agents, as the planner would be asked for them (the environment
    // retargets those it keeps on their region without a turn; the planner does the same).
    idle.clear();
    for (int j = 0; j < environment.world().num_agents(); ++j) {
      if (!environment.world().agent(j).target)
        idle.push_back(j);
    }
  }
  const plan::PlanResult targets = planner_->plan(environment.world(), idle);
  std::vector<std::uint8_t> taken(turn.valid.size(), 0);
  for (const sim::Assignment& a : targets.assignments) {
    const auto row = std::find(turn.agents.begin(), turn.agents.end(), a.agent);
    if (row == turn.agents.end())
      continue;
    int node = environment.tracker().node_at_centre(a.target);
    if (node < 0 && graph_ != nullptr && a.target.x >= 0 && a.target.y >= 0 &&
        a.target.x < graph_->width && a.target.y < graph_->height)
      node = graph_->label(a.target);
    if (node < 0 || turn.valid[static_cast<std::size_t>(node)] == 0)
      continue;
    if (turn.distinct && taken[static_cast<std::size_t>(node)] != 0)
      continue;
    taken[static_cast<std::size_t>(node)] = 1;
    labels.choices[static_cast<std::size_t>(row - turn.agents.begin())] = node;
  }
  // A busy agent the planner left alone keeps its target: under the team rule that is a choice
  // too (its current node), and it is labelled as one when the turn offers the node.
  for (std::size_t r = 0; r < turn.agents.size(); ++r) {
    if (labels.choices[r] >= 0)
      continue;
    const std::optional<Cell>& target = environment.world().agent(turn.agents[r]).target;
    if (!target)
      continue;
    // Its node: the one whose centre it heads for, else (frontier targets: an undetected cell)
    // the segment holding the cell.
    int node = environment.tracker().node_at_centre(*target);
    if (node < 0 && graph_ != nullptr && target->x >= 0 && target->y >= 0 &&
        target->x < graph_->width && target->y < graph_->height)
      node = graph_->label(*target);
    if (node < 0 || turn.valid[static_cast<std::size_t>(node)] == 0)
      continue;
    if (turn.distinct && taken[static_cast<std::size_t>(node)] != 0)
      continue;
    taken[static_cast<std::size_t>(node)] = 1;
    labels.choices[r] = node;
  }
}

void register_teacher(const std::string& name, TeacherFactory factory) {
  const std::lock_guard<std::mutex> lock(teacher_mutex());
  teacher_factories()[name] = std::move(factory);
}

std::unique_ptr<Teacher> make_teacher(const std::string& name, const plan::PlannerConfig& config) {
  {
    const std::lock_guard<std::mutex> lock(teacher_mutex());
    const auto it = teacher_factories().find(name);
    if (it != teacher_factories().end())
      return it->second(name, config);
  }
  return std::make_unique<PlannerTeacher>(name, config);
}

void DemoConfig::validate() const {
  environment.validate();
  if (agents_min < 1 || agents_max < agents_min)
    throw ConfigError("agents", std::to_string(agents_min) + "-" + std::to_string(agents_max),
                      "must be MIN-MAX with 1 <= MIN <= MAX");
  if (episodes < 1)
    throw ConfigError("episodes", std::to_string(episodes), "must be >= 1");
  if (!(beta >= 0.0 && beta <= 1.0))
    throw ConfigError("beta", std::to_string(beta), "must be in [0, 1]");
}

DemoRecorder::DemoRecorder(const DemoConfig& config, std::vector<env::EnvMap> maps,
                           std::vector<std::shared_ptr<const ScaledLaplacian>> operators,
                           Teacher& teacher, Policy* student)
    : config_(config),
      maps_(std::move(maps)),
      operators_(std::move(operators)),
      teacher_(&teacher),
      student_(student) {
  config_.validate();
  MAGEX_CHECK(!maps_.empty());
  MAGEX_CHECK_EQ(maps_.size(), operators_.size());
  if (config_.beta > 0.0 && student_ == nullptr)
    throw ConfigError("beta", std::to_string(config_.beta), "needs a student model (--student)");
}

DemoEpisode DemoRecorder::record(std::uint64_t episode) {
  Rng rng(mix_seed(config_.seed, {hash_string("demo-episode"), episode}));
  DemoEpisode out;
  out.episode = episode;
  out.map = static_cast<std::uint32_t>(rng.uniform_index(maps_.size()));
  const env::EnvMap& map = maps_[out.map];
  out.agents = static_cast<int>(rng.uniform_int(config_.agents_min, config_.agents_max));
  const std::vector<Cell> starts = env::start_cells(map);
  if (starts.empty())
    throw PlanningError("map '" + map.name + "' has no start cell");
  out.start = starts[rng.uniform_index(starts.size())];
  const std::uint64_t planner_seed = rng.next_u64();

  plan::Problem problem;
  problem.map = map.map;
  problem.graph = map.graph;
  problem.start = out.start;
  problem.num_agents = out.agents;
  problem.seed = planner_seed;
  problem.sim = config_.environment.sim;  // a rollout teacher plays the episode's simulator
  teacher_->reset(problem);
  env::EnvConfig setting = config_.environment;
  setting.keep_observations = false;
  env::Environment environment(setting);
  environment.set_watcher(teacher_->watcher());
  environment.reset(map, out.agents, out.start);
  if (student_ != nullptr)
    student_->reset(out.agents, environment.num_nodes());
  TeacherLabels labels;
  std::vector<int> acted;
  while (!environment.done()) {
    const env::Turn& turn = environment.turn();
    teacher_->label(environment, labels);
    MAGEX_CHECK_EQ(labels.choices.size(), turn.agents.size());
    DemoTurn t;
    t.nodes = environment.num_nodes();
    t.agents = turn.agents;
    t.valid = turn.valid;
    t.observations.assign(environment.observations().begin(), environment.observations().end());
    t.choices = labels.choices;
    if (!labels.values.empty()) {
      MAGEX_CHECK_EQ(labels.values.size(), turn.agents.size());
      for (const auto& row : labels.values) {
        t.value_counts.push_back(static_cast<int>(row.size()));
        for (const auto& [node, value] : row) {
          t.value_nodes.push_back(node);
          t.values.push_back(value);
        }
      }
    }
    out.turns.push_back(std::move(t));
    const bool student_acts = config_.beta > 0.0 && rng.bernoulli(config_.beta);
    if (student_acts) {
      student_->act(turn, environment.observations(), environment.feature_count(),
                    *operators_[out.map], acted);
      ++out.student_turns;
      environment.step(acted);
    } else {
      environment.step(labels.choices);
    }
  }
  out.mean_distance = environment.result().mean_distance;
  return out;
}

}  // namespace magex::learn
