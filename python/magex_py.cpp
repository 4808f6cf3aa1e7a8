// SPDX-License-Identifier: MIT
// The Python module `magex` (docs/python.md): a thin pybind11 layer over the libraries. Maps and
// their region graphs (arrays that view the C++ buffers), the learning environment with
// Gymnasium's names, every planner by name acting on the environment's state, trials as the CLI
// runs them, and a vector environment stepped over threads with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/rng.hpp"
#include "magex/core/version.hpp"
#include "magex/env/environment.hpp"
#include "magex/exp/episode_io.hpp"
#include "magex/exp/map_source.hpp"
#include "magex/exp/segmentation_settings.hpp"
#include "magex/exp/trial.hpp"
#include "magex/exp/trials_csv.hpp"
#include "magex/graph/laplacian.hpp"
#include "magex/learn/product_model.hpp"
#include "magex/plan/lower_bound.hpp"
#include "magex/seg/region_graph_builder.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace magex::python {
namespace {

// ---------------------------------------------------------------------------------------------
// Errors: magex.Error (a RuntimeError) and its subclasses InputError, ConfigError (also a
// ValueError) and PlanningError, carrying the CLI's message.

PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_config_error = nullptr;
PyObject* g_planning_error = nullptr;

// The CLI names the option that set a configuration field (apps/cli/main.cpp); the keywords of
// this module are those options without the dashes, '-' written '_'. The fields below are the
// ones whose option is not the field's name.
constexpr std::pair<const char*, const char*> kOptionOfField[] = {
    {"sensor_range_cells", "--sensor-range"},
    {"coverage_target", "--coverage"},
    {"sampling_density", "--seg-density"},
    {"lower_vigilance", "--seg-lower-vigilance"},
    {"upper_vigilance", "--seg-upper-vigilance"},
    {"vigilance_scale_cells", "--seg-scale"},
    {"resplit_min_visible_fraction", "--seg-resplit"},
    {"distance_threshold", "--graph-threshold"},
    {"frontier_discount_radius_cells", "--frontier-radius"},
    {"width_cells", "--map-size"},
    {"height_cells", "--map-size"},
    {"num_agents", "--agents"},
    {"feature_set", "--features"},
};
// Fields whose option is the field's name (with '-' for '_').
constexpr const char* kFieldsNamedAsOptions[] = {
    "explored_fraction", "frontier_beta", "mtsp_iterations", "free_threshold",  "downsample",
    "segmenter",         "agents",        "decision",        "reward",          "features",
    "max_steps",         "max_decisions", "explored_rule",   "coverage_weight", "terminal_bonus"};

std::string config_message(const ConfigError& e) {
  if (e.key().empty())
    return e.what();
  for (const auto& [field, option] : kOptionOfField) {
    if (e.key() == field)
      return "option '" + std::string(option) + "' = " + e.value() + ": " + e.expectation();
  }
  for (const char* field : kFieldsNamedAsOptions) {
    if (e.key() == field) {
      std::string option = "--" + e.key();
      std::replace(option.begin(), option.end(), '_', '-');
      return "option '" + option + "' = " + e.value() + ": " + e.expectation();
    }
  }
  return e.what();
}

void raise(PyObject* type, const std::string& message, const py::dict& attributes) {
  py::object error = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [key, value] : attributes)
    error.attr(key) = value;
  PyErr_SetObject(type, error.ptr());
}

void translate_errors(std::exception_ptr p) {
  try {
    if (p)
      std::rethrow_exception(p);
  } catch (const ConfigError& e) {
    raise(g_config_error, config_message(e),
          py::dict("key"_a = e.key(), "value"_a = e.value(), "expectation"_a = e.expectation()));
  } catch (const InputError& e) {
    raise(g_input_error, e.what(), py::dict("path"_a = e.path()));
  } catch (const PlanningError& e) {
    raise(g_planning_error, e.what(), py::dict());
  } catch (const Error& e) {
    raise(g_error, e.what(), py::dict());
  }
}

// ---------------------------------------------------------------------------------------------
// Arrays

// A read-only array over memory owned by `owner` (kept alive by the array).
template <typename T>
py::array_t<T> view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array_t<T> a(shape, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <typename T>
py::array_t<T> copy(const std::vector<T>& values) {
  py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::tuple cell_tuple(Cell c) {
  return py::make_tuple(c.x, c.y);
}

// ---------------------------------------------------------------------------------------------
// Maps

/// A working map with its segmentation and region graph (exp::PreparedMap).
struct Map {
  std::shared_ptr<exp::PreparedMap> prepared;
  const map::GridMap& grid() const { return prepared->map; }
  const seg::RegionGraph& graph() const { return prepared->graph; }
  env::EnvMap env_map() const { return {prepared->name, &prepared->map, &prepared->graph}; }
};

struct MapOptions {
  std::optional<std::string> path;
  int downsample = 1;
  bool crop = false;
  int free_threshold = 250;
  std::uint64_t map_seed = 1;
  std::optional<std::pair<int, int>> map_size;
  std::string segmenter = "art";
  std::optional<double> seg_density, seg_lower_vigilance, seg_upper_vigilance, seg_scale,
      seg_resplit, graph_threshold;
  std::uint64_t seg_seed = 0;
  int sensor_range = 10;
};

Map load_map(const MapOptions& o) {
  exp::MapSource source;
  if (o.path)
    source.path = *o.path;
  source.prepare.downsample = o.downsample;
  source.prepare.crop = o.crop;
  source.read.free_threshold = o.free_threshold;
  source.floorplan_seed = o.map_seed;
  if (o.map_size) {
    source.floorplan.width_cells = o.map_size->first;
    source.floorplan.height_cells = o.map_size->second;
  }
  source.validate();
  exp::SegmentationSettings s;
  s.segmenter = o.segmenter;
  auto& c = s.segmenter_config;
  if (o.seg_density)
    c.sampling_density = *o.seg_density;
  if (o.seg_lower_vigilance)
    c.lower_vigilance = *o.seg_lower_vigilance;
  if (o.seg_upper_vigilance)
    c.upper_vigilance = *o.seg_upper_vigilance;
  if (o.seg_scale)
    c.vigilance_scale_cells = *o.seg_scale;
  if (o.seg_resplit)
    c.resplit_min_visible_fraction = *o.seg_resplit;
  if (o.graph_threshold)
    s.graph.distance_threshold = *o.graph_threshold;
  c.seed = o.seg_seed;
  sim::SimConfig sim;
  sim.sensor_range_cells = o.sensor_range;
  sim.validate();
  Map out;
  out.prepared = std::make_shared<exp::PreparedMap>(exp::prepare(source, s, o.sensor_range));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Settings shared by the environment, the planners and trials (the CLI's option names).

struct Settings {
  std::string features = "paper";
  std::string decision = "sequential";
  std::string reward = "distance";
  double coverage_weight = 1.0;
  double terminal_bonus = 1.0;
  std::string explored_rule = "segment";
  double explored_fraction = 1.0;
  int sensor_range = 10;
  double coverage = 1.0;
  std::int64_t max_steps = 0;
  std::int64_t max_decisions = 0;

  plan::PlannerConfig planner() const {
    plan::PlannerConfig p;
    p.explored_rule = plan::parse_explored_rule(explored_rule);
    p.explored_fraction = explored_fraction;
    p.validate();
    return p;
  }
  sim::SimConfig sim() const {
    sim::SimConfig s;
    s.sensor_range_cells = sensor_range;
    s.coverage_target = coverage;
    s.max_steps = max_steps;
    s.max_decisions = max_decisions;
    s.record_trace = false;
    s.validate();
    return s;
  }
  env::EnvConfig env() const {
    env::EnvConfig c;
    c.features = env::parse_feature_set(features);
    c.decision = env::parse_decision_rule(decision);
    c.reward.kind = env::parse_reward(reward);
    c.reward.coverage_weight = coverage_weight;
    c.reward.terminal_bonus = terminal_bonus;
    c.planner = planner();
    c.sim = sim();
    c.keep_observations = false;
    c.validate();
    return c;
  }
};

Settings settings_from(const py::kwargs& kw, std::initializer_list<const char*> allowed) {
  Settings s;
  for (const auto& [key_handle, value] : kw) {
    const std::string key = py::str(key_handle);
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
        allowed.end()) {
      std::string known;
      for (const char* a : allowed)
        known += (known.empty() ? "" : ", ") + std::string(a);
      throw ConfigError("unknown keyword '" + key + "'; known: " + known);
    }
    if (key == "features")
      s.features = value.cast<std::string>();
    if (key == "decision")
      s.decision = value.cast<std::string>();
    if (key == "reward")
      s.reward = value.cast<std::string>();
    if (key == "coverage_weight")
      s.coverage_weight = value.cast<double>();
    if (key == "terminal_bonus")
      s.terminal_bonus = value.cast<double>();
    if (key == "explored_rule")
      s.explored_rule = value.cast<std::string>();
    if (key == "explored_fraction")
      s.explored_fraction = value.cast<double>();
    if (key == "sensor_range")
      s.sensor_range = value.cast<int>();
    if (key == "coverage")
      s.coverage = value.cast<double>();
    if (key == "max_steps")
      s.max_steps = value.cast<std::int64_t>();
    if (key == "max_decisions")
      s.max_decisions = value.cast<std::int64_t>();
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Results

py::dict result_dict(const sim::EpisodeResult& r) {
  return py::dict("status"_a = sim::to_string(r.status), "end_time"_a = r.end_time,
                  "agent_distance"_a = copy(r.agent_distance), "mean_distance"_a = r.mean_distance,
                  "makespan"_a = r.makespan, "coverage"_a = r.coverage, "steps"_a = r.steps,
                  "decisions"_a = r.decisions);
}

py::dict row_dict(const exp::TrialRow& row) {
  py::dict d("map"_a = row.map, "planner"_a = row.planner, "agents"_a = row.agents,
             "trial"_a = row.trial, "seed"_a = row.seed, "start_x"_a = row.start_x,
             "start_y"_a = row.start_y, "mean_distance"_a = row.mean_distance,
             "makespan"_a = row.makespan, "lower_bound"_a = py::none(), "coverage"_a = row.coverage,
             "decisions"_a = row.decisions, "wall_s"_a = py::none(), "status"_a = row.status,
             "explored_rule"_a = row.explored_rule);
  if (row.lower_bound)
    d["lower_bound"] = *row.lower_bound;
  if (row.wall_s)
    d["wall_s"] = *row.wall_s;
  d["csv"] = exp::to_csv_line(row);
  return d;
}

// ---------------------------------------------------------------------------------------------
// The environment

class Planner;

// Shows every agent step to the planners acting on an environment (Environment::set_watcher).
class Watchers final : public sim::Controller {
 public:
  void decide(const sim::World&, std::span<const int>, std::vector<sim::Assignment>&) override {}
  bool should_replan(const sim::World& world, int agent) override {
    for (sim::Controller* c : controllers)
      c->should_replan(world, agent);
    return false;
  }
  std::vector<sim::Controller*> controllers;
};

/// One environment: env::Environment with the map it runs on and the planners acting on it.
struct Env {
  explicit Env(const env::EnvConfig& config) : environment(config) {
    environment.set_watcher(&watchers);
  }
  env::Environment environment;
  Map map;
  Cell start;
  std::uint64_t seed = 0;
  Watchers watchers;
  std::vector<Planner*> planners;
  /// Counts the turns handed out (every reset and step): a planner answers each turn once.
  std::uint64_t turn_number = 0;

  /// Takes the current turn's choices (env::Environment::step).
  void step(std::span<const int> choices, bool shared = false) {
    environment.step(choices, shared);
    ++turn_number;
  }

  /// Resets on `m` from `start` (or a start drawn as Environment::reset(map, n, seed) draws it).
  void reset(const Map& m, int agents, std::optional<std::uint64_t> reset_seed,
             std::optional<Cell> start_cell);
  /// What step() gives Python; holds no Python objects (built without the GIL).
  struct StepOut {
    std::vector<float> observations;
    std::vector<double> rewards;
    std::vector<std::uint8_t> terminated, truncated;
  };
  StepOut outcome() const {
    StepOut o;
    o.observations.assign(environment.observations().begin(), environment.observations().end());
    if (environment.done())
      o.observations.clear();
    const auto n = static_cast<std::size_t>(environment.num_agents());
    o.rewards.assign(n, 0.0);
    o.terminated.assign(n, 0);
    o.truncated.assign(n, 0);
    for (const env::EnvTransition& t : environment.closed()) {
      const auto a = static_cast<std::size_t>(t.agent);
      o.rewards[a] += t.reward;
      o.terminated[a] |= t.terminated ? 1 : 0;
      o.truncated[a] |= t.truncated ? 1 : 0;
    }
    return o;
  }
};

/// A planner from the registry acting on an environment's state: it watches every step of the
/// environment's episodes and, asked at a turn, gives its node per row of the turn.
class Planner {
 public:
  Planner(py::object env_object, const std::string& name, const std::string& model,
          std::uint64_t seed)
      : env_object_(std::move(env_object)), env_(env_object_.cast<Env*>()), seed_(seed) {
    if (!env_->environment.done()) {
      throw PlanningError("planner '" + name +
                          "': make it before the environment's reset(), so that it sees the "
                          "whole episode");
    }
    plan::PlannerConfig config = env_->environment.config().planner;
    config.model_path = model;
    // The environment fixes the target semantics: a model trained under others is refused.
    config.graph_target_given = config.graph_redecide_given = true;
    planner_ = exp::planner_registry().create(name, config);
    controller_ = std::make_unique<plan::PlannerController>(*planner_);
    env_->planners.push_back(this);
    env_->watchers.controllers.push_back(controller_.get());
  }
  ~Planner() {
    auto& p = env_->planners;
    p.erase(std::remove(p.begin(), p.end(), this), p.end());
    auto& c = env_->watchers.controllers;
    c.erase(std::remove(c.begin(), c.end(), controller_.get()), c.end());
  }
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  std::string name() const { return planner_->name(); }

  void reset(const Env& e, int agents) {
    plan::Problem problem;
    problem.map = &e.map.grid();
    problem.graph = &e.map.graph();
    problem.start = e.start;
    problem.num_agents = agents;
    problem.seed = seed_;
    problem.sim = e.environment.config().sim;
    planner_->reset(problem);
    ready_ = true;
    planned_ = false;
  }

  /// The planner's targets for the current turn's idle agents (busy ones may be retargeted).
  /// Planned once per turn: asking again (act() after assignments()) gives the same answer, as
  /// a planner's state (rollout's copy of the episode, mtsp's tours) moves with each plan().
  const std::vector<sim::Assignment>& assignments() {
    check_turn();
    if (!planned_ || planned_turn_ != env_->turn_number) {
      const env::Turn& turn = env_->environment.turn();
      planned_assignments_ = planner_->plan(env_->environment.world(), turn.idle).assignments;
      planned_turn_ = env_->turn_number;
      planned_ = true;
    }
    return planned_assignments_;
  }

  /// Per row of the current turn, the node of the planner's target (the node whose centre it is,
  /// else the segment it lies in) or -1 when the planner gave the row's agent no target.
  std::vector<int> act() {
    const std::vector<sim::Assignment>& targets = assignments();
    const env::Turn& turn = env_->environment.turn();
    std::vector<int> choices(turn.agents.size(), -1);
    for (const sim::Assignment& a : targets) {
      const auto it = std::find(turn.agents.begin(), turn.agents.end(), a.agent);
      if (it == turn.agents.end())
        continue;
      int node = env_->environment.tracker().node_at_centre(a.target);
      if (node < 0)
        node = env_->map.graph().label(a.target);
      choices[static_cast<std::size_t>(it - turn.agents.begin())] = node;
    }
    return choices;
  }

 private:
  void check_turn() const {
    if (env_->environment.done() || !ready_)
      throw PlanningError("planner '" + planner_->name() +
                          "': the environment has no turn (call reset(), and not after the end)");
  }
  py::object env_object_;
  Env* env_;
  std::uint64_t seed_;
  std::unique_ptr<plan::Planner> planner_;
  std::unique_ptr<plan::PlannerController> controller_;
  bool ready_ = false;
  bool planned_ = false;
  std::uint64_t planned_turn_ = 0;
  std::vector<sim::Assignment> planned_assignments_;
};

void Env::reset(const Map& m, int agents, std::optional<std::uint64_t> reset_seed,
                std::optional<Cell> start_cell) {
  if (agents < 1)
    throw ConfigError("num_agents", std::to_string(agents), "must be >= 1");
  const env::EnvMap em = m.env_map();
  if (start_cell) {
    start = *start_cell;
    // The messages of `magex run --start` (exp::load_map) for the same map.
    const std::string where = "(" + std::to_string(start.x) + ", " + std::to_string(start.y) + ")";
    if (!m.grid().in_bounds(start)) {
      throw PlanningError("start " + where + " is off the map '" + m.prepared->name + "' of " +
                          std::to_string(m.grid().width()) + "x" +
                          std::to_string(m.grid().height()) + " cells");
    }
    if (!m.grid().is_free(start)) {
      throw PlanningError("start " + where + " is inside a wall of the map '" + m.prepared->name +
                          "'; expected a free cell");
    }
  } else {
    // As env::Environment::reset(map, n, seed) draws it; drawn here so that the planners
    // acting on the environment are reset with the start before the episode runs.
    const std::vector<Cell> cells = env::start_cells(em);
    if (cells.empty())
      throw PlanningError("map '" + em.name + "' has no start cell");
    Rng rng(reset_seed.value_or(0));
    start = cells[rng.uniform_index(cells.size())];
  }
  map = m;
  seed = reset_seed.value_or(0);
  // The planners are reset on the new episode first: they watch it from its first step.
  for (Planner* p : planners)
    p->reset(*this, agents);
  environment.reset(em, agents, start);
  ++turn_number;
}

// Observations as a new array of shape (rows, n, F).
py::array_t<float> observations_array(const Env& e, std::vector<float>&& values) {
  const auto n = static_cast<py::ssize_t>(e.environment.num_nodes());
  const auto f = static_cast<py::ssize_t>(e.environment.feature_count());
  const py::ssize_t rows = n * f == 0 ? 0 : static_cast<py::ssize_t>(values.size()) / (n * f);
  py::array_t<float> a({rows, n, f});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::dict info_dict(const Env& e) {
  const env::Environment& env = e.environment;
  py::list closed;
  for (const env::EnvTransition& t : env.closed()) {
    closed.append(py::dict("agent"_a = t.agent, "action"_a = t.action,
                           "start_time"_a = t.start_time, "end_time"_a = t.end_time,
                           "reward"_a = t.reward, "terminated"_a = t.terminated,
                           "truncated"_a = t.truncated));
  }
  py::dict info("closed"_a = closed, "time"_a = env.world().time(),
                "coverage"_a = env.world().coverage(), "done"_a = env.done());
  if (!env.done()) {
    const env::Turn& turn = env.turn();
    info["agents"] = copy(turn.agents);
    info["idle"] = copy(turn.idle);
    py::array_t<bool> valid(static_cast<py::ssize_t>(turn.valid.size()));
    std::transform(turn.valid.begin(), turn.valid.end(), valid.mutable_data(),
                   [](std::uint8_t v) { return v != 0; });
    info["valid"] = valid;
    info["distinct"] = turn.distinct;
    info["pending"] = copy(turn.pending);
  } else {
    info["result"] = result_dict(env.result());
  }
  return info;
}

py::tuple step_tuple(const Env& e, Env::StepOut&& out) {
  const auto n = static_cast<py::ssize_t>(out.rewards.size());
  py::array_t<bool> terminated(n), truncated(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    terminated.mutable_data()[i] = out.terminated[static_cast<std::size_t>(i)] != 0;
    truncated.mutable_data()[i] = out.truncated[static_cast<std::size_t>(i)] != 0;
  }
  return py::make_tuple(observations_array(e, std::move(out.observations)), copy(out.rewards),
                        terminated, truncated, info_dict(e));
}

std::vector<int> choices_from(const py::handle& actions) {
  return py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(actions)
      .cast<std::vector<int>>();
}

void check_stepable(const Env& e) {
  if (e.environment.done())
    throw PlanningError("environment: no turn to step (call reset() first, and not after the end)");
}

// ---------------------------------------------------------------------------------------------
// The vector environment: several environments, stepped at once over threads.

struct VectorEnv {
  std::vector<std::unique_ptr<Env>> envs;
  int threads = 0;

  // Runs f(i) for every environment index i over up to `threads` threads (0: one per core).
  template <typename F>
  void for_each(std::vector<std::size_t> indices, F f) {
    int t = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
    t = std::max(1, std::min<int>(t, static_cast<int>(indices.size())));
    std::vector<std::exception_ptr> errors(indices.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t k = next++; k < indices.size(); k = next++) {
        try {
          f(indices[k]);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      }
    };
    {
      py::gil_scoped_release release;
      std::vector<std::thread> pool;
      for (int i = 1; i < t; ++i)
        pool.emplace_back(worker);
      worker();
      for (auto& th : pool)
        th.join();
    }
    for (auto& e : errors) {
      if (e)
        std::rethrow_exception(e);  // the first environment's error, in index order
    }
  }
};

}  // namespace
}  // namespace magex::python

PYBIND11_MODULE(magex, m) {
  using namespace magex;
  using namespace magex::python;
  m.doc() =
      "magex: multi-agent collaborative exploration of known indoor maps (MAG-DQN and baselines). "
      "See docs/python.md.";
  m.attr("__version__") = magex::version();

  g_error = PyErr_NewExceptionWithDoc("magex.Error", "Base of every error magex reports.",
                                      PyExc_RuntimeError, nullptr);
  g_input_error = PyErr_NewExceptionWithDoc(
      "magex.InputError", "Bad input from a file (the message starts with the path).", g_error,
      nullptr);
  {
    py::tuple bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
    g_config_error = PyErr_NewExceptionWithDoc(
        "magex.ConfigError", "A configuration value out of range: option 'key' = value: expected.",
        bases.ptr(), nullptr);
  }
  g_planning_error = PyErr_NewExceptionWithDoc(
      "magex.PlanningError", "A problem that cannot be planned (a start in a wall, no free cell).",
      g_error, nullptr);
  m.attr("Error") = py::handle(g_error);
  m.attr("InputError") = py::handle(g_input_error);
  m.attr("ConfigError") = py::handle(g_config_error);
  m.attr("PlanningError") = py::handle(g_planning_error);
  py::register_exception_translator(&translate_errors);

  // --- maps --------------------------------------------------------------------------------
  py::class_<Map>(m, "Map",
                  "A working map with its segmentation and region graph. Arrays marked 'view' "
                  "share the map's memory (read-only, the map is kept alive); the others are "
                  "copies.")
      .def_property_readonly("name", [](const Map& x) { return x.prepared->name; })
      .def_property_readonly("width", [](const Map& x) { return x.grid().width(); })
      .def_property_readonly("height", [](const Map& x) { return x.grid().height(); })
      .def_property_readonly("resolution_m", [](const Map& x) { return x.grid().resolution_m(); })
      .def_property_readonly("free_count", [](const Map& x) { return x.grid().count_free(); })
      .def_property_readonly(
          "grid",
          [](py::object self) {
            const Map& x = self.cast<const Map&>();
            static_assert(sizeof(map::Occupancy) == 1);
            return view(reinterpret_cast<const std::uint8_t*>(x.grid().cells().data()),
                        {x.grid().height(), x.grid().width()}, self);
          },
          "uint8 (height, width), 1 free, 0 obstacle, row-major (y, x); a view")
      .def_property_readonly(
          "labels",
          [](py::object self) {
            const Map& x = self.cast<const Map&>();
            return view(x.graph().labels.data(), {x.graph().height, x.graph().width}, self);
          },
          "int32 (height, width): the segment (region-graph node) of each cell, -1 for "
          "obstacles and unreachable cells; a view")
      .def_property_readonly("num_nodes", [](const Map& x) { return x.graph().num_nodes(); })
      .def_property_readonly(
          "node_centres",
          [](const Map& x) {
            py::array_t<int> a({static_cast<py::ssize_t>(x.graph().num_nodes()), py::ssize_t{2}});
            for (int i = 0; i < x.graph().num_nodes(); ++i) {
              a.mutable_at(i, 0) = x.graph().nodes[static_cast<std::size_t>(i)].centre.x;
              a.mutable_at(i, 1) = x.graph().nodes[static_cast<std::size_t>(i)].centre.y;
            }
            return a;
          },
          "int32 (n, 2): each node's centre cell (x, y); a copy")
      .def_property_readonly(
          "node_cells",
          [](const Map& x) {
            std::vector<int> cells;
            for (const auto& node : x.graph().nodes)
              cells.push_back(node.cells);
            return copy(cells);
          },
          "int32 (n,): each segment's cell count; a copy")
      .def_property_readonly(
          "edges",
          [](const Map& x) {
            const auto& e = x.graph().edges;
            py::array_t<int> a({static_cast<py::ssize_t>(e.size()), py::ssize_t{2}});
            for (std::size_t i = 0; i < e.size(); ++i) {
              a.mutable_at(i, 0) = e[i].source;
              a.mutable_at(i, 1) = e[i].target;
            }
            return a;
          },
          "int32 (m, 2): the region graph's edges (source, target); a copy")
      .def_property_readonly(
          "edge_weights",
          [](const Map& x) {
            std::vector<double> w;
            for (const auto& e : x.graph().edges)
              w.push_back(e.weight);
            return copy(w);
          },
          "float64 (m,): edge weights in [0, 1], nearer is larger; a copy")
      .def_property_readonly(
          "edge_distances",
          [](const Map& x) {
            std::vector<double> d;
            for (const auto& e : x.graph().edges)
              d.push_back(e.distance);
            return copy(d);
          },
          "float64 (m,): path distance between the edge's centres, cells; a copy")
      .def_property_readonly(
          "centre_distance",
          [](py::object self) {
            const Map& x = self.cast<const Map&>();
            const auto n = static_cast<py::ssize_t>(x.graph().num_nodes());
            return view(x.graph().centre_distance.data(), {n, n}, self);
          },
          "float64 (n, n): path distance between every pair of centres, cells; a view")
      .def(
          "scaled_laplacian",
          [](const Map& x, bool sparse) -> py::object {
            const graph::SpectralGraph s = graph::spectral_graph(seg::to_graph(x.graph()));
            const auto& l = s.scaled_laplacian;
            if (!sparse) {
              const auto n = static_cast<py::ssize_t>(l.rows());
              py::array_t<double> a({n, n});
              const Eigen::MatrixXd dense(l);
              for (py::ssize_t i = 0; i < n; ++i)
                for (py::ssize_t j = 0; j < n; ++j)
                  a.mutable_at(i, j) = dense(i, j);
              return a;
            }
            std::vector<int> rows, cols;
            std::vector<double> values;
            for (int k = 0; k < l.outerSize(); ++k) {
              for (Eigen::SparseMatrix<double>::InnerIterator it(l, k); it; ++it) {
                rows.push_back(static_cast<int>(it.row()));
                cols.push_back(static_cast<int>(it.col()));
                values.push_back(it.value());
              }
            }
            return py::make_tuple(copy(rows), copy(cols), copy(values));
          },
          "sparse"_a = false,
          "The scaled Laplacian 2 L / lambda_max - I of the region graph (the operator of "
          "MAG-DQN's Chebyshev graph convolution): a dense float64 (n, n) array, or with "
          "sparse=True the triple (rows, cols, values) of its nonzeros; computed, a copy")
      .def(
          "to_ascii", [](const Map& x) { return x.grid().to_ascii(); },
          "The grid as text, '#' obstacle, '.' free")
      .def("__repr__", [](const Map& x) {
        return "<magex.Map '" + x.prepared->name + "' " + std::to_string(x.grid().width()) + "x" +
               std::to_string(x.grid().height()) + ", " + std::to_string(x.graph().num_nodes()) +
               " segments>";
      });

  m.def(
      "load_map",
      [](std::optional<std::string> path, int downsample, bool crop, int free_threshold,
         std::uint64_t map_seed, std::optional<std::pair<int, int>> map_size, std::string segmenter,
         std::optional<double> seg_density, std::optional<double> seg_lower_vigilance,
         std::optional<double> seg_upper_vigilance, std::optional<double> seg_scale,
         std::uint64_t seg_seed, std::optional<double> seg_resplit,
         std::optional<double> graph_threshold, int sensor_range) {
        MapOptions o{path,
                     downsample,
                     crop,
                     free_threshold,
                     map_seed,
                     map_size,
                     segmenter,
                     seg_density,
                     seg_lower_vigilance,
                     seg_upper_vigilance,
                     seg_scale,
                     seg_resplit,
                     graph_threshold,
                     seg_seed,
                     sensor_range};
        py::gil_scoped_release release;
        return load_map(o);
      },
      "path"_a = py::none(), py::kw_only(), "downsample"_a = 1, "crop"_a = false,
      "free_threshold"_a = 250, "map_seed"_a = 1, "map_size"_a = py::none(), "segmenter"_a = "art",
      "seg_density"_a = py::none(), "seg_lower_vigilance"_a = py::none(),
      "seg_upper_vigilance"_a = py::none(), "seg_scale"_a = py::none(), "seg_seed"_a = 0,
      "seg_resplit"_a = py::none(), "graph_threshold"_a = py::none(), "sensor_range"_a = 10,
      "Reads a PNG, PGM or ROS YAML map (crop, then downsample by min-pooling, then keep the "
      "largest free component) or, without a path, generates the office floor plan of "
      "map_seed and map_size (width, height); then segments it and builds the region graph, as "
      "every magex command does with the same options.");
  m.def(
      "generate_floorplan",
      [](std::uint64_t seed, int width, int height) {
        MapOptions o;
        o.map_seed = seed;
        o.map_size = std::make_pair(width, height);
        py::gil_scoped_release release;
        return load_map(o);
      },
      "seed"_a = 1, "width"_a = 120, "height"_a = 100,
      "The generated office floor plan of a seed (the CLI's map without --map), segmented.");

  // --- planners and trials -----------------------------------------------------------------
  m.def(
      "planners", [] { return exp::planner_registry().names(); },
      "The planner names, sorted (the learned magdqn among them).");
  m.def(
      "planner_description",
      [](const std::string& name) { return exp::planner_registry().description(name); }, "name"_a);
  m.def(
      "product_model_path", [] { return learn::product_model_path().string(); },
      "The shipped learned model (models/magdqn.json) the magdqn planner loads by default.");
  m.def(
      "trial_start",
      [](const Map& x, std::uint64_t seed, int trial) {
        return cell_tuple(exp::trial_start(x.grid(), x.prepared->name, seed, trial));
      },
      "map"_a, "seed"_a = 0, "trial"_a = 0,
      "The start cell (x, y) of a trial, as `magex eval --seed` draws it.");
  m.def(
      "trial_seed",
      [](const Map& x, std::uint64_t seed, int trial) {
        return exp::trial_seed(x.prepared->name, seed, trial);
      },
      "map"_a, "seed"_a = 0, "trial"_a = 0, "The seed of a trial's own random stream.");
  m.def(
      "lower_bound",
      [](const Map& x, std::pair<int, int> start, double coverage) {
        py::gil_scoped_release release;
        return plan::makespan_lower_bound(*x.prepared->context, Cell{start.first, start.second},
                                          coverage);
      },
      "map"_a, "start"_a, "coverage"_a = 1.0,
      "A lower bound on the makespan of any exploration from start (trials.csv's lower_bound).");
  m.def(
      "run_trial",
      [](const Map& x, const std::string& planner, int agents, int trial, std::uint64_t seed,
         const std::string& model, const py::kwargs& kw) {
        const Settings s = settings_from(kw, {"explored_rule", "explored_fraction", "sensor_range",
                                              "coverage", "max_steps", "max_decisions"});
        plan::PlannerConfig pc = s.planner();
        pc.model_path = model;
        const sim::SimConfig sc = s.sim();
        if (agents < 1)
          throw ConfigError("num_agents", std::to_string(agents), "must be >= 1");
        (void)exp::planner_registry().create(planner, pc);  // unknown names raise here
        if (sc.sensor_range_cells != x.prepared->context->sensor_range_cells())
          throw ConfigError("sensor_range_cells", std::to_string(sc.sensor_range_cells),
                            "must be the map's (load_map(sensor_range=" +
                                std::to_string(x.prepared->context->sensor_range_cells()) + "))");
        exp::TrialRow row;
        {
          py::gil_scoped_release release;
          const Cell start = exp::trial_start(x.grid(), x.prepared->name, seed, trial);
          const exp::TrialOutcome out =
              exp::run_trial(*x.prepared, planner, pc, sc, start, agents,
                             exp::trial_seed(x.prepared->name, seed, trial));
          row = exp::make_trial_row(x.prepared->name, planner, agents, trial, seed, start,
                                    out.episode, pc.explored_rule);
          row.lower_bound =
              plan::makespan_lower_bound(*x.prepared->context, start, sc.coverage_target);
        }
        return row_dict(row);
      },
      "map"_a, "planner"_a, "agents"_a, "trial"_a = 0, "seed"_a = 0, "model"_a = "",
      "One trial as `magex eval` runs it (trial start and seed from seed and trial): the "
      "trials.csv row as a dict (wall_s None, 'csv' the row's line). Keywords: explored_rule, "
      "explored_fraction, sensor_range, coverage, max_steps, max_decisions.");

  // --- the environment ---------------------------------------------------------------------
  py::class_<Env>(m, "Environment",
                  "Multi-agent exploration as a learning environment (docs/environment.md): "
                  "actions are region-graph nodes, decisions are asynchronous turns. Gymnasium's "
                  "names: reset() -> (observations, info), step(actions) -> (observations, "
                  "rewards, terminated, truncated, info).")
      .def(py::init([](const py::kwargs& kw) {
             const Settings s =
                 settings_from(kw, {"features", "decision", "reward", "coverage_weight",
                                    "terminal_bonus", "explored_rule", "explored_fraction",
                                    "sensor_range", "coverage", "max_steps", "max_decisions"});
             return std::make_unique<Env>(s.env());
           }),
           "Keywords (the CLI's options): features ('paper'), decision ('sequential', 'joint', "
           "'team'), reward ('distance'), coverage_weight, terminal_bonus, explored_rule "
           "('segment' or 'centre'), explored_fraction, sensor_range (10, cells), coverage "
           "(1.0), max_steps, max_decisions (0: none).")
      .def(
          "reset",
          [](Env& e, const Map& x, int agents, std::optional<std::uint64_t> seed,
             std::optional<std::pair<int, int>> start) {
            std::optional<Cell> s;
            if (start)
              s = Cell{start->first, start->second};
            {
              py::gil_scoped_release release;
              e.reset(x, agents, seed, s);
            }
            Env::StepOut out = e.outcome();
            return py::make_tuple(observations_array(e, std::move(out.observations)), info_dict(e));
          },
          "map"_a, "agents"_a, "seed"_a = py::none(), "start"_a = py::none(),
          "Starts an episode of `agents` agents on `map` at `start` (x, y), or at a free cell "
          "drawn with `seed` (0 when neither is given), and runs it to the first turn. Returns "
          "(observations, info): observations float32 (rows, n, F), a copy; info holds "
          "'agents' (the turn's rows), 'idle', 'valid' (bool per node), 'distinct', 'pending', "
          "'time', 'coverage', 'closed' and, once done, 'result'.")
      .def(
          "step",
          [](Env& e, const py::handle& actions, bool shared) {
            check_stepable(e);
            const std::vector<int> choices = choices_from(actions);
            {
              py::gil_scoped_release release;
              e.step(choices, shared);
            }
            return step_tuple(e, e.outcome());
          },
          "actions"_a, "shared"_a = false,
          "Takes a node (or -1) per row of the current turn and runs to the next turn or the "
          "end. Returns (observations, rewards, terminated, truncated, info): rewards float64 "
          "per agent (the transitions that closed, 0 for an agent whose transition did not), "
          "terminated and truncated bool per agent. shared=True lets rows of a joint or team "
          "turn choose the same node, as the simulator takes a planner's answer (rollout may "
          "send two agents to one node).")
      .def_property_readonly("done", [](const Env& e) { return e.environment.done(); })
      .def_property_readonly("num_agents", [](const Env& e) { return e.environment.num_agents(); })
      .def_property_readonly("num_nodes", [](const Env& e) { return e.environment.num_nodes(); })
      .def_property_readonly("feature_count",
                             [](const Env& e) { return e.environment.feature_count(); })
      .def_property_readonly("distance_unit",
                             [](const Env& e) { return e.environment.distance_unit(); })
      .def_property_readonly("cell_unit", [](const Env& e) { return e.environment.cell_unit(); })
      .def_property_readonly("start", [](const Env& e) { return cell_tuple(e.start); })
      .def_property_readonly("map", [](const Env& e) { return e.map; })
      .def_property_readonly("time", [](const Env& e) { return e.environment.world().time(); })
      .def_property_readonly(
          "positions",
          [](const Env& e) {
            const auto& w = e.environment.world();
            py::array_t<int> a({static_cast<py::ssize_t>(w.num_agents()), py::ssize_t{2}});
            for (int i = 0; i < w.num_agents(); ++i) {
              a.mutable_at(i, 0) = w.agent(i).position.x;
              a.mutable_at(i, 1) = w.agent(i).position.y;
            }
            return a;
          },
          "int32 (agents, 2): each agent's cell (x, y); a copy")
      .def_property_readonly(
          "explored",
          [](const Env& e) {
            const auto& t = e.environment.tracker();
            py::array_t<bool> a(static_cast<py::ssize_t>(t.num_nodes()));
            for (int i = 0; i < t.num_nodes(); ++i)
              a.mutable_data()[i] = t.is_explored(i);
            return a;
          },
          "bool (n,): the nodes that count as explored; a copy")
      .def_property_readonly(
          "detected",
          [](const Env& e) {
            const auto& w = e.environment.world();
            py::array_t<bool> a({static_cast<py::ssize_t>(w.map().height()),
                                 static_cast<py::ssize_t>(w.map().width())});
            for (std::size_t i = 0; i < w.map().size(); ++i)
              a.mutable_data()[i] = w.is_detected(i);
            return a;
          },
          "bool (height, width): the cells detected so far; a copy")
      .def_property_readonly(
          "result",
          [](const Env& e) -> py::object {
            if (!e.environment.done())
              return py::none();
            return result_dict(e.environment.result());
          },
          "The episode's outcome once done (mean_distance, makespan, coverage, ...), else None");

  py::class_<Planner>(m, "Planner",
                      "A planner by name (magex.planners(), the learned magdqn with the shipped "
                      "model among them) acting on an environment's state: make it before "
                      "env.reset(); at each turn act() gives its node per row, so a Python loop "
                      "can mix learned and classical decisions.")
      .def(py::init([](py::object env, const std::string& name, const std::string& model,
                       std::uint64_t seed) {
             return std::make_unique<Planner>(std::move(env), name, model, seed);
           }),
           "env"_a, "name"_a, "model"_a = "", "seed"_a = 0,
           "model: the model file of a learned planner ('' the shipped one); seed: the stream of "
           "a stochastic planner. The planner uses the environment's explored rule.")
      .def_property_readonly("name", &Planner::name)
      .def(
          "act",
          [](Planner& p) {
            const std::vector<int> choices = p.act();
            return copy(choices);
          },
          "int32 per row of the current turn: the node of the planner's target (whose centre it "
          "is, else the segment it lies in), -1 where the planner gave none (keep going, or "
          "wait).")
      .def(
          "assignments",
          [](Planner& p) {
            py::list out;
            for (const auto& a : p.assignments())
              out.append(py::make_tuple(a.agent, cell_tuple(a.target)));
            return out;
          },
          "The planner's raw answer for the current turn: a list of (agent, (x, y)).");

  py::class_<VectorEnv>(m, "VectorEnvironment",
                        "Several environments with the same settings, reset and stepped from one "
                        "call over threads with the GIL released. Observations differ in rows "
                        "per environment, so they are lists.")
      .def(py::init([](int num_envs, int threads, const py::kwargs& kw) {
             if (num_envs < 1)
               throw ConfigError("num_envs", std::to_string(num_envs), "must be >= 1");
             if (threads < 0)
               throw ConfigError("threads", std::to_string(threads), "must be >= 0");
             const Settings s =
                 settings_from(kw, {"features", "decision", "reward", "coverage_weight",
                                    "terminal_bonus", "explored_rule", "explored_fraction",
                                    "sensor_range", "coverage", "max_steps", "max_decisions"});
             auto v = std::make_unique<VectorEnv>();
             v->threads = threads;
             const env::EnvConfig c = s.env();
             for (int i = 0; i < num_envs; ++i)
               v->envs.push_back(std::make_unique<Env>(c));
             return v;
           }),
           "num_envs"_a, "threads"_a = 0,
           "num_envs environments with the keywords of Environment; threads 0 = one per core.")
      .def_property_readonly("num_envs", [](const VectorEnv& v) { return v.envs.size(); })
      .def(
          "reset",
          [](VectorEnv& v, const py::object& maps, int agents, std::vector<std::uint64_t> seeds) {
            if (seeds.size() != v.envs.size())
              throw ConfigError(
                  "seeds", std::to_string(seeds.size()) + " seeds",
                  "expected one per environment (" + std::to_string(v.envs.size()) + ")");
            std::vector<Map> ms;
            if (py::isinstance<Map>(maps)) {
              ms.assign(v.envs.size(), maps.cast<Map>());
            } else {
              ms = maps.cast<std::vector<Map>>();
            }
            if (ms.size() != v.envs.size())
              throw ConfigError("maps", std::to_string(ms.size()) + " maps",
                                "expected one map or one per environment (" +
                                    std::to_string(v.envs.size()) + ")");
            std::vector<std::size_t> all(v.envs.size());
            for (std::size_t i = 0; i < all.size(); ++i)
              all[i] = i;
            v.for_each(all, [&](std::size_t i) { v.envs[i]->reset(ms[i], agents, seeds[i], {}); });
            py::list obs, infos;
            for (auto& e : v.envs) {
              Env::StepOut out = e->outcome();
              obs.append(observations_array(*e, std::move(out.observations)));
              infos.append(info_dict(*e));
            }
            return py::make_tuple(obs, infos);
          },
          "maps"_a, "agents"_a, "seeds"_a,
          "Resets every environment (one map for all, or one per environment; a seed each). "
          "Returns (list of observations, list of info).")
      .def(
          "step",
          [](VectorEnv& v, const py::list& actions) {
            if (actions.size() != v.envs.size())
              throw ConfigError(
                  "actions", std::to_string(actions.size()) + " entries",
                  "expected one per environment (" + std::to_string(v.envs.size()) + ")");
            std::vector<std::vector<int>> choices(v.envs.size());
            std::vector<std::size_t> active;
            for (std::size_t i = 0; i < v.envs.size(); ++i) {
              if (actions[i].is_none())
                continue;
              check_stepable(*v.envs[i]);
              choices[i] = choices_from(actions[i]);
              active.push_back(i);
            }
            v.for_each(active, [&](std::size_t i) { v.envs[i]->step(choices[i]); });
            py::list out;
            for (std::size_t i = 0; i < v.envs.size(); ++i) {
              if (actions[i].is_none()) {
                out.append(py::none());
              } else {
                out.append(step_tuple(*v.envs[i], v.envs[i]->outcome()));
              }
            }
            return out;
          },
          "actions"_a,
          "Steps every environment whose entry is not None with its actions, over threads. "
          "Returns per environment its step() tuple, or None where it was not stepped.")
      .def(
          "done",
          [](const VectorEnv& v) {
            std::vector<bool> d;
            for (const auto& e : v.envs)
              d.push_back(e->environment.done());
            return d;
          },
          "Per environment, whether its episode has ended.")
      .def(
          "result",
          [](const VectorEnv& v, std::size_t i) -> py::object {
            if (i >= v.envs.size())
              throw py::index_error("no environment " + std::to_string(i));
            if (!v.envs[i]->environment.done())
              return py::none();
            return result_dict(v.envs[i]->environment.result());
          },
          "index"_a, "Environment i's outcome once done, else None.");
}
