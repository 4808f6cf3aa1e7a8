// SPDX-License-Identifier: MIT
// `magex demonstrate`: record a teacher's decisions through the learning environment
// (learn::DemoRecorder) into a demonstration file, for `magex imitate`; DAgger as an option.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/core/rng.hpp"
#include "magex/env/decision_rule.hpp"
#include "magex/exp/map_split.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/demonstration.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/policy.hpp"
#include "magex/learn/register.hpp"
#include "magex/map/floorplan.hpp"

namespace magex::cli {
namespace {

namespace fs = std::filesystem;

struct DemonstrateOptions {
  exp::MapSource shared;
  exp::SegmentationSettings segmentation;
  std::vector<fs::path> maps;
  int generated = 0;
  int generated_max_side = 360;  ///< the generated buildings' largest side, cells
  plan::PlannerConfig planner;
  sim::SimConfig sim;
  std::string teacher = "hungarian";
  std::string features = "paper+territory";
  std::string decision = "team";
  std::string agents = "1-10";
  std::int64_t episodes = 100;
  std::uint64_t seed = 1;
  double beta = 0.0;
  std::string student;
  std::string splits = "configs/splits.json";
  bool resume = false;
  std::string out;
};

// Generated training buildings of the full variety (map::random_training_floorplan: office, lab
// and mixed, half furnished), seeded from (seed, "demo-floorplan", g), sides 60..max_side.
std::vector<exp::MapSource> generated_buildings(std::uint64_t seed, int count, int max_side) {
  if (count < 0)
    throw ConfigError("generated", std::to_string(count), "must be >= 0");
  if (max_side < 60 || max_side > 360)
    throw ConfigError("generated-max-side", std::to_string(max_side), "must be in 60..360");
  std::vector<exp::MapSource> out;
  for (int g = 0; g < count; ++g) {
    exp::MapSource s;
    s.floorplan_seed =
        mix_seed(seed, {hash_string("demo-floorplan"), static_cast<std::uint64_t>(g)});
    s.floorplan = map::random_training_floorplan(s.floorplan_seed, 60, max_side);
    out.push_back(s);
  }
  return out;
}

void run(const DemonstrateOptions& o) {
  learn::DemoConfig config;
  const auto [lo, hi] = parse_agent_range(o.agents);
  config.agents_min = lo;
  config.agents_max = hi;
  config.episodes = o.episodes;
  config.seed = o.seed;
  config.beta = o.beta;
  config.environment.features = learn::parse_feature_set(o.features);
  config.environment.decision = env::parse_decision_rule(o.decision, "decision");
  config.environment.planner = o.planner;
  config.environment.sim = o.sim;
  config.environment.sim.max_decisions = 0;  // re-assignments are decisions: no cap
  config.validate();
  // The held-out protocol (docs/protocol.md): demonstrations never come from test maps.
  if (!o.maps.empty()) {
    const exp::MapSplit split = exp::MapSplit::read(o.splits);
    const std::vector<exp::Split> allowed = {exp::Split::kTrain, exp::Split::kValidation};
    const auto violations = exp::check_maps(split, o.maps, allowed, /*allow_unlisted=*/true);
    if (!violations.empty())
      throw ConfigError(exp::split_refusal_message(split, violations, allowed, "demonstrate"));
  }
  std::unique_ptr<learn::Teacher> teacher = learn::make_teacher(o.teacher, o.planner);
  std::optional<learn::Policy> student;
  if (o.beta > 0.0) {
    if (o.student.empty())
      throw ConfigError("beta", std::to_string(o.beta), "needs a student model (--student FILE)");
    student = learn::Policy::load(o.student);
    // The student plays under the episodes' semantics: it must have been trained under them.
    (void)learn::with_model_semantics(o.planner, student->network().config(), o.student);
    if (student->network().config().feature_set !=
        learn::feature_set_name(config.environment.features))
      throw ConfigError("student", o.student,
                        "reads feature set '" + student->network().config().feature_set +
                            "', the demonstrations record '" + o.features + "'");
  }

  std::vector<exp::MapSource> sources;
  // --map files, or without them and without --generated the generated default (--map-size).
  if (!o.maps.empty() || o.generated == 0)
    sources = map_sources(o.shared, o.maps);
  for (const exp::MapSource& s : generated_buildings(o.seed, o.generated, o.generated_max_side))
    sources.push_back(s);
  const auto dir = prepare_out_dir(o.out, "demonstrate", /*allow_existing=*/o.resume);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<exp::PreparedMap> prepared;
  prepared.reserve(sources.size());
  std::vector<env::EnvMap> maps;
  std::vector<std::shared_ptr<const learn::ScaledLaplacian>> operators;
  learn::DemoHeader header;
  header.feature_set = learn::feature_set_name(config.environment.features);
  header.features = learn::feature_count(config.environment.features);
  header.decision = env::to_string(config.environment.decision);
  header.teacher = teacher->name();
  const learn::ChebGcnConfig semantics =
      learn::with_planner_semantics({}, config.environment.planner);
  header.graph_target = semantics.graph_target;
  header.graph_redecide = semantics.graph_redecide;
  header.explored_rule = semantics.explored_rule;
  for (const exp::MapSource& s : sources) {
    prepared.push_back(exp::prepare(s, o.segmentation, o.sim.sensor_range_cells));
    const exp::PreparedMap& p = prepared.back();
    maps.push_back({p.name, &p.map, &p.graph});
    operators.push_back(learn::region_graph_operator(p.graph));
    header.maps.push_back({p.name, operators.back()});
    log_info("map " + p.name + ": " + std::to_string(p.map.width()) + "x" +
             std::to_string(p.map.height()) + " cells, " + std::to_string(p.graph.num_nodes()) +
             " nodes");
  }
  const double prepare_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json manifest = {{"command", command_line()},
                             {"teacher", teacher->name()},
                             {"features", header.feature_set},
                             {"decision", header.decision},
                             {"agents", o.agents},
                             {"episodes", o.episodes},
                             {"seed", o.seed},
                             {"beta", o.beta},
                             {"student", o.student},
                             {"segmentation", o.segmentation.to_json()}};
  if (header.graph_target != "centre") {
    manifest["graph_target"] = header.graph_target;
    manifest["graph_redecide"] = header.graph_redecide;
  }
  for (const exp::PreparedMap& p : prepared)
    manifest["maps"].push_back(p.name);
  write_file_atomic(dir / "manifest.json", manifest.dump(2) + "\n");

  learn::DemoWriter writer(dir / "demos.bin", header, o.resume);
  if (writer.episodes() > 0)
    log_info("resuming at episode " + std::to_string(writer.episodes()));
  learn::DemoRecorder recorder(config, maps, operators, *teacher, student ? &*student : nullptr);
  const auto t1 = std::chrono::steady_clock::now();
  std::int64_t turns = 0;
  std::int64_t rows = 0;
  const auto start = static_cast<std::int64_t>(writer.episodes());
  for (std::int64_t e = start; e < o.episodes; ++e) {
    const learn::DemoEpisode episode = recorder.record(static_cast<std::uint64_t>(e));
    for (const learn::DemoTurn& t : episode.turns) {
      ++turns;
      for (int c : t.choices)
        rows += c >= 0 ? 1 : 0;
    }
    writer.append(episode);
    if ((e + 1) % 50 == 0 || e + 1 == o.episodes)
      log_info("episode " + std::to_string(e + 1) + " of " + std::to_string(o.episodes));
  }
  const double record_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf(
      "recorded episodes %lld-%lld of %lld (%lld turns, %lld labelled rows) by %s in %s; maps "
      "prepared in %.1f s, episodes recorded in %.1f s\n",
      static_cast<long long>(start), static_cast<long long>(o.episodes - 1),
      static_cast<long long>(o.episodes), static_cast<long long>(turns),
      static_cast<long long>(rows), teacher->name().c_str(), (dir / "demos.bin").string().c_str(),
      prepare_s, record_s);
}

void add_demonstrate_command(CLI::App& parent) {
  learn::register_planners();
  auto o = std::make_shared<DemonstrateOptions>();
  CLI::App* app = parent.add_subcommand(
      "demonstrate",
      "record a teacher's decisions (any planner) through the learning environment into "
      "DIR/demos.bin, for `magex imitate` (docs/learning.md, Imitation)");
  add_map_options(*app, o->shared, &o->maps);
  add_sim_options(*app, o->sim);
  add_segmentation_options(*app, o->segmentation);
  add_planner_options(*app, o->planner);
  app->add_option("--generated", o->generated,
                  "also record on N generated training buildings (office, lab, mixed; half "
                  "furnished)")
      ->capture_default_str();
  app->add_option("--generated-max-side", o->generated_max_side,
                  "the generated buildings' largest side in cells, 60..360 (small ones make a "
                  "rollout teacher affordable)")
      ->capture_default_str();
  app->add_option("--teacher", o->teacher, "the teacher: a planner (" + known_planners() + ")")
      ->capture_default_str();
  app->add_option("--features", o->features,
                  std::string("node features recorded: ") + learn::kFeatureSetNames)
      ->capture_default_str();
  app->add_option("--decision", o->decision,
                  "decision rule of the episodes: sequential, joint or team (Hungarian re-assigns "
                  "the team: team)")
      ->capture_default_str();
  app->add_option("--agents", o->agents, "team sizes drawn per episode, N or MIN-MAX")
      ->capture_default_str();
  app->add_option("--episodes", o->episodes, "episodes to record in all")->capture_default_str();
  app->add_option("--seed", o->seed, "root seed (maps, teams, starts, DAgger coins)")
      ->capture_default_str();
  app->add_option("--beta", o->beta,
                  "DAgger: the student acts at a turn with this probability (the teacher labels "
                  "every turn); 0 = the teacher acts")
      ->capture_default_str();
  app->add_option("--student", o->student, "DAgger: the student's model file")->type_name("FILE");
  app->add_option("--splits", o->splits,
                  "the held-out split file (docs/protocol.md); maps of its test split are refused")
      ->capture_default_str();
  app->add_flag("--resume", o->resume, "continue DIR/demos.bin (keeps its finished episodes)");
  app->add_option("--out", o->out, "output folder (default runs/demonstrate-<utc>)")
      ->type_name("DIR");
  app->callback([o] { run(*o); });
}

const CommandRegistrar registrar("demonstrate", add_demonstrate_command);

}  // namespace
}  // namespace magex::cli
