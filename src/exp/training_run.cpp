// SPDX-License-Identifier: MIT
#include "magex/exp/training_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <regex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/core/rng.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/node_features.hpp"
#include "magex/learn/td_loss.hpp"
#include "magex/map/floorplan.hpp"

namespace magex::exp {
namespace {

namespace fs = std::filesystem;

int count_fields(std::string_view line) {
  int fields = 1;
  for (char c : line)
    fields += c == ',' ? 1 : 0;
  return fields;
}

}  // namespace

std::vector<MapSource> TrainingRunConfig::training_maps() const {
  std::vector<MapSource> out = maps;
  for (const MapSource& s : generated_training_maps(train.seed, generated))
    out.push_back(s);
  return out;
}

void TrainingRunConfig::validate() const {
  training_run_params().validate(*this);
  training_params().validate(train);
  train.validate();
  segmentation.validate();
  if (maps.empty() && generated == 0)
    throw ConfigError("maps", "(none)", "training needs at least one map");
  for (const MapSource& m : maps)
    m.validate();
  if (checkpoint_every < 1) {
    throw ConfigError("checkpoint_every", std::to_string(checkpoint_every), "must be >= 1");
  }
  if (stop_after < 0)
    throw ConfigError("stop_after", std::to_string(stop_after), "must be >= 0");
  if (eval_every < 0)
    throw ConfigError("eval_every", std::to_string(eval_every), "must be >= 0");
  if (snapshot_every < 0)
    throw ConfigError("snapshot_every", std::to_string(snapshot_every), "must be >= 0");
  if (eval_trials < 1) {
    throw ConfigError("eval_trials", std::to_string(eval_trials), "must be >= 1");
  }
  for (int a : eval_agents) {
    if (a < 1)
      throw ConfigError("eval_agents", std::to_string(a), "must be >= 1");
  }
}

namespace {

// The floor-plan seed of the g-th generated training plan of root seed `seed`.
std::uint64_t generated_plan_seed(std::uint64_t seed, int g) {
  return mix_seed(seed, {hash_string("floorplan"), static_cast<std::uint64_t>(g)});
}

}  // namespace

std::vector<MapSource> generated_training_maps(std::uint64_t seed, int count) {
  if (count < 0)
    throw ConfigError("generated", std::to_string(count), "must be >= 0");
  std::vector<MapSource> out;
  for (int g = 0; g < count; ++g) {
    MapSource s;
    s.floorplan_seed = generated_plan_seed(seed, g);
    s.floorplan = map::random_floorplan_config(s.floorplan_seed, 50, 120);
    out.push_back(s);
  }
  return out;
}

namespace {

// Adds the identity rows of `table` read by `reader` (all when empty) whose value in `config`
// differs from the default, unless `out` holds the key already. The model file is where a
// training starts, not what it is: it is not compared.
template <class C>
void add_changed_settings(nlohmann::json& out, const params::Table<C>& table, const C& config,
                          const std::string& reader, bool all = false) {
  static const C defaults{};
  for (const auto& p : table.params()) {
    const std::string& key = p.spec.record_key();
    if (!p.spec.identity || p.kind == params::Kind::kText || out.contains(key))
      continue;
    if (!reader.empty() && !p.spec.read_by(reader))
      continue;
    const params::Value v = p.get(config);
    if (all || v != p.get(defaults))
      out[key] = to_json(v);
  }
}

// The map table's rows (exp::map_params(), --map-size as "WxH" text) whose value in `source`
// differs from the default, or all of them: a training's map settings, recorded only when not
// the default so that runs recorded before them still resume.
void add_changed_map_settings(nlohmann::json& out, const MapSource& source, bool all = false) {
  static const MapSource defaults{};
  for (const auto& p : map_params().params()) {
    const params::Value v = p.get(source);
    if (!p.spec.identity || (!all && v == p.get(defaults)))
      continue;
    out[p.spec.record_key()] = to_json(v);
    if (p.spec.option == "map-seed")
      out[p.spec.record_key()] = source.floorplan_seed;  // the number, not the text of its row
  }
}

// The defaults of the rows add_changed_settings records only when changed, so that a resume
// check compares a missing one as its default.
nlohmann::json training_identity_defaults() {
  const nlohmann::json recorded = training_identity(learn::TrainConfig{});
  nlohmann::json out = nlohmann::json::object();
  const learn::TrainConfig trained{};
  add_changed_settings(out, sim::sim_params(), trained.sim, "", /*all=*/true);
  add_changed_settings(out, plan::planner_params(), trained.planner, "magdqn", /*all=*/true);
  add_changed_map_settings(out, MapSource{}, /*all=*/true);
  for (const auto& [key, value] : recorded.items())
    out.erase(key);
  return out;
}

}  // namespace

namespace {

// The feature set names of --features, in kFeatureSetNames' order.
std::vector<std::string> feature_set_words() {
  std::vector<std::string> words;
  const std::string_view names = learn::kFeatureSetNames;
  std::size_t start = 0;
  while (start < names.size()) {
    const std::size_t comma = names.find(", ", start);
    const std::size_t end = comma == std::string_view::npos ? names.size() : comma;
    words.emplace_back(names.substr(start, end - start));
    start = end == names.size() ? end : end + 2;
  }
  return words;
}

// The network's input count and distance prior from its feature set and the prior's weight
// (what --features and --distance-prior set together, in either order). A weight the set has
// no column for leaves no prior; the --distance-prior row's check refuses it.
void derive_inputs(learn::TrainConfig& c) {
  const learn::FeatureSet set = learn::parse_feature_set(c.network.feature_set);
  c.network.input_features = learn::feature_count(set);
  c.network.input_prior.clear();
  if (c.distance_prior != 0.0 && learn::distance_prior_column(set) >= 0)
    c.network.input_prior = learn::distance_prior(set, c.distance_prior);
}

// The --generated count of a training's manifest that does not record it (runs recorded before
// it was): how many of generated_training_maps(its seed, ...) its "maps" list, by name. 0 when
// the manifest is unreadable (check_resumed_config then says so).
int recorded_generated(const fs::path& manifest_path) {
  try {
    const nlohmann::json config = nlohmann::json::parse(read_file(manifest_path)).at("config");
    if (config.contains("generated"))
      return config.at("generated").get<int>();
    const auto seed = config.at("seed").get<std::uint64_t>();
    std::vector<std::string> names;
    for (const auto& m : config.at("maps"))
      names.push_back(m.get<std::string>());
    int count = 0;
    for (;; ++count) {
      const std::string prefix =
          "generated-" + std::to_string(generated_plan_seed(seed, count)) + "-";
      const bool listed = std::any_of(names.begin(), names.end(), [&](const std::string& n) {
        return n.rfind(prefix, 0) == 0;
      });
      if (!listed)
        return count;
    }
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

// The rows leave the fields they do not name at their defaults; GCC before 13 warns of each.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const params::Table<learn::TrainConfig>& training_params() {
  using learn::TrainConfig;
  using params::Range;
  static const params::Table<TrainConfig> table = [] {
    params::Table<TrainConfig> t;
    // The team sizes each episode draws from and the mode; their CLI is `train`'s alone
    // (learning-curves sets them per curve).
    t.text(
        {.option = "agents",
         .field = "agents",
         .help = "team sizes drawn per episode, N or MIN-MAX",
         .example = "2-3"},
        [](const TrainConfig& c) {
          return std::to_string(c.agents_min) + "-" + std::to_string(c.agents_max);
        },
        [](TrainConfig& c, const std::string& text) {
          static const std::regex pattern(R"((\d{1,3})(?:-(\d{1,3}))?)");
          std::smatch m;
          if (!std::regex_match(text, m, pattern)) {
            throw ConfigError("agents", text,
                              "training draws each episode's team from one range; expected N or "
                              "MIN-MAX (lists are for --eval-agents and eval)");
          }
          c.agents_min = std::stoi(m[1]);
          c.agents_max = m[2].matched ? std::stoi(m[2]) : c.agents_min;
        });
    t.word(
        {.option = "mode",
         .field = "mode",
         .help = "centralised (one shared network) or decentralised (a network per agent)",
         .words = {"centralised", "decentralised"},
         .example = "decentralised"},
        [](const TrainConfig& c) { return learn::to_string(c.mode); },
        [](TrainConfig& c, const std::string& w) { c.mode = learn::parse_train_mode(w); });
    t.number(
        {.option = "episodes",
         .field = "episodes",
         .help = "training episodes",
         .range = Range::at_least(1),
         .example = "4"},
        [](auto& c) -> auto& { return c.episodes; });
    t.number(
        {.option = "chebyshev-order",
         .field = "chebyshev_order",
         .help = "K, the Chebyshev filters' order",
         .range = Range::at_least(1),
         .example = "2"},
        [](auto& c) -> auto& { return c.network.chebyshev_order; });
    t.flag(
        {.option = "state-value",
         .field = "state_value",
         .help = "learn a state value V(s) from the mean node features beside the per-node "
                 "advantages (dueling); decisions use the advantages, recorded in the model "
                 "file",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.network.state_value; });
    t.flag(
        {.option = "learned-prior",
         .field = "learned_prior",
         .help = "make the distance prior's weights parameters of the network, started from "
                 "--distance-prior and trained with the rest; recorded in the model file",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.network.learned_prior; });
    t.number(
        {.option = "coverage-weight",
         .field = "coverage_weight",
         .help = "beta of the reward",
         .range = Range::at_least(0),
         .example = "2"},
        [](auto& c) -> auto& { return c.coverage_weight; });
    t.number(
        {.option = "terminal-bonus",
         .field = "terminal_bonus",
         .help = "reward added when every node is explored",
         .example = "0.5"},
        [](auto& c) -> auto& { return c.terminal_bonus; });
    t.number(
        {.option = "gamma",
         .field = "discount",
         .help = "discount factor",
         .range = Range::closed(0, 1),
         .example = "0.9",
         .key = "gamma"},
        [](auto& c) -> auto& { return c.dqn.discount; });
    t.number(
        {.option = "lr",
         .field = "learning_rate",
         .help = "Adam learning rate",
         .range = Range::above(0),
         .example = "0.001",
         .key = "lr"},
        [](auto& c) -> auto& { return c.dqn.adam.learning_rate; });
    t.number(
        {.option = "batch",
         .field = "batch_size",
         .help = "batch size",
         .unit = "transitions",
         .range = Range::at_least(1),
         .example = "16",
         .key = "batch"},
        [](auto& c) -> auto& { return c.dqn.batch_size; });
    t.number(
        {.option = "target-sync",
         .field = "target_sync_updates",
         .help = "updates between target-network copies",
         .range = Range::at_least(1),
         .example = "50"},
        [](auto& c) -> auto& { return c.dqn.target_sync_updates; });
    t.number(
        {.option = "replay",
         .field = "replay_capacity",
         .help = "replay memory",
         .unit = "transitions",
         .range = Range::at_least(1),
         .example = "5000",
         .key = "replay"},
        [](auto& c) -> auto& { return c.dqn.replay_capacity; });
    t.flag(
        {.option = "double-dqn", .field = "double_dqn", .help = "Double DQN targets"},
        [](auto& c) -> auto& { return c.dqn.double_dqn; });
    t.flag(
        {.option = "no-mask",
         .field = "mask_invalid_actions",
         .help = "take max over every node of s' in the TD target, not only the valid ones",
         .key = "mask"},
        [](auto& c) -> auto& { return c.dqn.mask_invalid_actions; }, /*sets=*/false);
    t.number(
        {.option = "epsilon-start",
         .field = "epsilon_start",
         .help = "exploration at episode 0",
         .range = Range::closed(0, 1),
         .example = "0.5"},
        [](auto& c) -> auto& { return c.epsilon_start; });
    t.number(
        {.option = "epsilon-end",
         .field = "epsilon_end",
         .help = "exploration at the last episode",
         .range = Range::closed(0, 1),
         .example = "0.1"},
        [](auto& c) -> auto& { return c.epsilon_end; });
    t.number(
        {.option = "max-decisions",
         .field = "max_decisions",
         .help = "decision cap per episode (the paper's 100); 0 = none",
         .range = Range::at_least(0),
         .example = "50"},
        [](auto& c) -> auto& { return c.max_decisions; });
    t.number(
        {.option = "updates-per-transition",
         .field = "updates_per_transition",
         .help = "gradient steps per stored transition",
         .range = Range::at_least(0),
         .example = "2"},
        [](auto& c) -> auto& { return c.updates_per_transition; });
    t.number(
        {.option = "n-step",
         .field = "n_step",
         .help = "transitions per stored return: 1 = one-step TD, n = n-step returns, 0 = "
                 "the return to the episode's end (Monte Carlo)",
         .range = Range::at_least(0),
         .example = "3",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.n_step; });
    t.number(
        {.option = "min-agents-per-node",
         .field = "min_agents_per_node",
         .help = "draw only teams with at least this many agents per region-graph node on "
                 "each map (within --agents; the crowded half of a switched model); 0 = off",
         .range = Range::at_least(0),
         .example = "0.5",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.min_agents_per_node; });
    t.number(
        {.option = "seed",
         .field = "seed",
         .help = "root seed",
         .range = Range::at_least(0),
         .example = "9"},
        [](auto& c) -> auto& { return c.seed; });
    // Named settings, kept in the config as enums and names.
    t.word(
        {.option = "reward",
         .field = "reward",
         .help = "reward (docs/learning.md)",
         .words = {"team", "agent", "distance", "team-distance", "team-mean-distance"},
         .example = "team"},
        [](const TrainConfig& c) { return learn::to_string(c.reward); },
        [](TrainConfig& c, const std::string& w) { c.reward = learn::parse_reward(w); });
    t.word(
        {.option = "discount",
         .field = "discount_mode",
         .help = "decision (gamma per decision) or elapsed (gamma per unit of time)",
         .words = {"decision", "elapsed"},
         .example = "elapsed"},
        [](const TrainConfig& c) { return learn::to_string(c.discount_mode); },
        [](TrainConfig& c, const std::string& w) {
          c.discount_mode = learn::parse_discount_mode(w);
        });
    t.word(
        {.option = "loss",
         .field = "loss",
         .help = "the TD loss, squared or huber",
         .words = {"squared", "huber"},
         .example = "huber"},
        [](const TrainConfig& c) { return learn::td_loss_name(c.dqn.loss); },
        [](TrainConfig& c, const std::string& w) { c.dqn.loss = learn::parse_td_loss(w); });
    t.word(
        {.option = "decision",
         .field = "decision",
         .help = "how Q-values become targets: sequential (the paper's: idle agents in index "
                 "order), joint (the idle agents together, maximising their summed Q) or team "
                 "(re-assign the whole team at every event, maximising the summed Q); recorded "
                 "in the model file",
         .words = {learn::kSequentialDecision, learn::kJointDecision, learn::kTeamDecision},
         .example = "team",
         .recorded_when_default = false},
        [](const TrainConfig& c) { return c.network.decision; },
        [](TrainConfig& c, const std::string& w) { c.network.decision = w; });
    // The network's inputs: the feature set (which also sets the input count) and the distance
    // prior's weight; the identity records the prior they make ("input_prior") and not the
    // weight, which `train` records beside it.
    t.word(
         {.option = "features",
          .field = "feature_set",
          .help = "node features",
          .words = feature_set_words(),
          .example = "paper+distance",
          .key = "features"},
         [](const TrainConfig& c) { return c.network.feature_set; },
         [](TrainConfig& c, const std::string& w) { c.network.feature_set = w; })
        .then(derive_inputs);
    t.number(
         {.option = "distance-prior",
          .field = "distance_prior",
          .help = "add -W x (path distance in mean edge lengths) to every Q-value, a fixed prior "
                  "the network corrects (with +frontier: the distance to the node's nearest "
                  "undetected cell); needs a paper+territory feature set; 0 = none",
          .range = Range::at_least(0),
          .identity = false},
         [](auto& c) -> auto& { return c.distance_prior; })
        .then(derive_inputs)
        .check([](const TrainConfig& c) -> std::optional<std::string> {
          const learn::FeatureSet set = learn::parse_feature_set(c.network.feature_set);
          if (c.distance_prior == 0.0 || learn::distance_prior_column(set) >= 0)
            return std::nullopt;
          return "needs a paper+territory feature set, not " + c.network.feature_set;
        });
    t.integers(
        {.option = "widths",
         .field = "layer_widths",
         .help = "Chebyshev layer widths",
         .range = Range::at_least(1),
         .example = "16"},
        [](auto& c) -> auto& { return c.network.layer_widths; });
    t.optional_word(
        {.option = "train-decision",
         .field = "train_decision",
         .help = "decision rule of the training episodes, if not --decision's (the model acts "
                 "with --decision)",
         .words = {learn::kSequentialDecision, learn::kJointDecision, learn::kTeamDecision},
         .example = "joint",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.train_decision; });
    t.optional_number(
        {.option = "lr-end",
         .field = "learning_rate_end",
         .help = "learning rate at the last episode, falling linearly from --lr (default: "
                 "constant --lr)",
         .range = Range::above(0),
         .example = "0.001",
         .key = "lr_end",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.learning_rate_end; });
    return t;
  }();
  return table;
}
#pragma GCC diagnostic pop

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const params::Table<TrainingRunConfig>& training_run_params() {
  static const params::Table<TrainingRunConfig> table = [] {
    params::Table<TrainingRunConfig> t;
    t.number(
        {.option = "generated",
         .field = "generated",
         .help = "also train on N generated floor plans",
         .range = params::Range::at_least(0),
         .example = "1",
         .recorded_when_default = false},
        [](auto& c) -> auto& { return c.generated; });
    return t;
  }();
  return table;
}
#pragma GCC diagnostic pop

nlohmann::json training_identity(const learn::TrainConfig& c) {
  // The prior, the simulator's and planner's rows training always recorded, then the table's
  // rows (the team sizes and the mode among them).
  nlohmann::json identity = {
      // The prior --features and --distance-prior make (the weight is not an identity row).
      {"input_prior", c.network.input_prior},
      {"sensor_range_cells", c.sim.sensor_range_cells},
      {"explored_rule", plan::to_string(c.planner.explored_rule)}};
  // The table's rows: features, layer_widths and the rest; train_decision, lr_end, n_step and
  // the others recorded only when not the default, so that runs recorded before them resume.
  add_settings(identity, training_params().identity(c));
  // The simulator's and the planner's table rows that training reads and the list above does
  // not name (--coverage, --explored-fraction, what is added to the tables later), only when
  // not the default, so that runs recorded before them still resume.
  add_changed_settings(identity, sim::sim_params(), c.sim, "");
  add_changed_settings(identity, plan::planner_params(), c.planner, "magdqn");
  return identity;
}

std::string train_csv_row(const learn::EpisodeLog& log) {
  return std::to_string(log.episode) + "," + log.map + "," + std::to_string(log.agents) + "," +
         format_number(log.epsilon) + "," + format_number(log.episode_return) + "," +
         format_number(log.mean_distance) + "," + format_number(log.coverage) + "," +
         format_number(log.loss) + "," + std::to_string(log.transitions) + "," +
         std::to_string(log.updates) + "," + sim::to_string(log.status);
}

void truncate_training_log(const fs::path& path, const char* header, std::int64_t episode) {
  std::string kept = std::string(header) + "\n";
  if (fs::exists(path)) {
    const std::string text = read_file(path);
    const int fields = count_fields(header);
    std::size_t pos = text.find('\n');
    if (pos == std::string::npos || text.compare(0, pos, header) != 0) {
      throw InputError(path.string(), "unexpected header, expected " + std::string(header));
    }
    int line_no = 1;
    // A line without its newline is the torn tail of a killed run: dropped.
    for (std::size_t start = pos + 1; start < text.size();) {
      const std::size_t end = text.find('\n', start);
      if (end == std::string::npos)
        break;
      ++line_no;
      const std::string_view line(text.data() + start, end - start);
      start = end + 1;
      if (line.empty())
        continue;
      if (count_fields(line) != fields) {
        throw InputError(path.string() + ":" + std::to_string(line_no),
                         "expected " + std::to_string(fields) + " columns, found " +
                             std::to_string(count_fields(line)));
      }
      std::int64_t row_episode = 0;
      try {
        row_episode = std::stoll(std::string(line.substr(0, line.find(','))));
      } catch (const std::exception&) {
        throw InputError(path.string() + ":" + std::to_string(line_no),
                         "expected an episode number in the first column");
      }
      if (row_episode < episode)
        kept += std::string(line) + "\n";
    }
  }
  write_file_atomic(path, kept);
}

void save_models(const learn::Trainer& trainer, const fs::path& dir, const std::string& suffix) {
  learn::save_model(dir / ("model" + suffix + ".json"), trainer.network(0));
  for (int k = 1; k < trainer.num_networks(); ++k) {
    learn::save_model(dir / ("model-agent" + std::to_string(k) + suffix + ".json"),
                      trainer.network(k));
  }
}

PreparedTraining prepare_training(const TrainingRunConfig& config, bool quiet) {
  config.validate();
  const learn::TrainConfig& c = config.train;
  std::optional<learn::ChebGcn> initial;
  if (config.initial_model)
    initial = learn::load_model(*config.initial_model,
                                learn::with_planner_semantics(c.network, c.planner));
  PreparedTraining run;
  const std::vector<MapSource> sources = config.training_maps();
  run.maps.reserve(sources.size());
  for (const MapSource& s : sources) {
    run.maps.push_back(prepare(s, config.segmentation, c.sim.sensor_range_cells));
  }
  std::vector<learn::TrainingMap> maps;
  for (const PreparedMap& p : run.maps) {
    maps.push_back({p.name, &p.map, &p.graph});
    if (!quiet) {
      log_info("map " + p.name + ": " + std::to_string(p.map.width()) + "x" +
               std::to_string(p.map.height()) + " cells, " + std::to_string(p.graph.num_nodes()) +
               " nodes");
    }
  }
  run.trainer = std::make_unique<learn::Trainer>(c, maps);
  if (initial)
    run.trainer->set_initial_network(*initial);
  return run;
}

namespace {

// Warns once per network whose ReLU units all died (Trainer::constant_networks): it can no
// longer learn, and its greedy policy is the prior's alone. The warning also goes into the
// manifest, where a run under -q still shows it. Returns whether it gave a new one.
bool warn_of_constant_networks(const learn::Trainer& trainer, std::int64_t done,
                               std::vector<bool>& warned, Manifest& manifest) {
  bool added = false;
  for (int i : trainer.constant_networks()) {
    const auto k = static_cast<std::size_t>(i);
    if (warned[k])
      continue;
    warned[k] = true;
    const std::string which =
        trainer.num_networks() == 1 ? "the network" : "network " + std::to_string(i);
    const std::string message =
        "after " + std::to_string(done) + " episodes " + which +
        " adds only a constant to its prior on every replayed state: its ReLU units died and it "
        "cannot learn further; train again with another --seed or a lower --lr";
    log_warning(message);
    manifest.warnings.push_back(message);
    added = true;
  }
  return added;
}

}  // namespace

TrainingRunResult run_training(const TrainingRunConfig& config, const fs::path& dir,
                               const std::string& command_line, EpisodeSource* source) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  PreparedTraining run = prepare_training(config);
  learn::Trainer& trainer = *run.trainer;
  const learn::TrainConfig& c = config.train;

  const fs::path checkpoint = dir / "checkpoint.bin";
  const fs::path train_csv = dir / "train.csv";
  const fs::path eval_csv = dir / "eval.csv";
  // The run's options as its manifest records them (the maps are added below).
  nlohmann::json options = config.manifest_config;
  options["segmentation"] = config.segmentation.to_json();
  // The map settings the files share (or the first generated plan's), when not the default.
  const std::vector<MapSource> sources = config.training_maps();
  if (!sources.empty())
    add_changed_map_settings(options, sources.front());
  // The run's own rows (--generated), when not the default.
  add_settings(options, training_run_params().identity(config));
  if (config.resume && fs::exists(checkpoint)) {
    // The manifest first, so that options other than the run's get the line that names the
    // option (a network of another shape would otherwise fail on the checkpoint's sizes). The
    // checkpoint then checks the seed, features, mode and maps (by name). How the run is spread
    // over processes ("dispatch", with what a distributed run adds at its end) may change.
    // --generated first: without --map its plans replace the generated default, whose map
    // settings would otherwise be named. A manifest without it holds the count its map names
    // show (runs recorded before it was).
    const fs::path manifest_path = dir / "manifest.json";
    if (fs::exists(manifest_path)) {
      const int before = recorded_generated(manifest_path);
      if (before != config.generated) {
        throw InputError(manifest_path.string(),
                         "the run was started with --generated " + std::to_string(before) +
                             ", the options give " + std::to_string(config.generated) +
                             "; resume with the options it started with");
      }
    }
    check_resumed_config(manifest_path, options, {"dispatch", "maps", "generated"},
                         training_identity_defaults());
    trainer.load_checkpoint(checkpoint);
    log_info("resuming at episode " + std::to_string(trainer.episode()));
  }
  truncate_training_log(train_csv, kTrainCsvHeader, trainer.episode());
  // eval.csv rows carry the episodes done (the checkpoint's count included), train.csv rows
  // the 0-based episode.
  if (config.eval_every > 0)
    truncate_training_log(eval_csv, kTrainEvalCsvHeader, trainer.episode() + 1);

  Manifest manifest;
  manifest.command = "train";
  manifest.command_line = command_line;
  manifest.config = std::move(options);
  manifest.config["maps"] = nlohmann::json::array();
  for (const PreparedMap& p : run.maps)
    manifest.config["maps"].push_back(p.name);
  manifest.started_utc = utc_now_iso8601();
  write_manifest(dir, manifest);

  TrainingRunResult result;
  std::int64_t end = c.episodes;
  if (config.stop_after > 0)
    end = std::min(end, trainer.episode() + config.stop_after);
  end = std::max(end, trainer.episode());
  if (source != nullptr)
    source->begin(trainer, end);
  auto last = Clock::now();
  std::vector<bool> warned(static_cast<std::size_t>(trainer.num_networks()), false);
  while (trainer.episode() < end) {
    ++result.ran;
    const learn::EpisodeLog log = source != nullptr ? source->next(trainer) : trainer.run_episode();
    const auto now = Clock::now();
    const double wall = std::chrono::duration<double>(now - last).count();
    last = now;
    append_line_durable(train_csv, train_csv_row(log));
    const std::int64_t done = trainer.episode();
    // A distributed run's episodes arrive out of order: the row's own number is shown too.
    const std::string id =
        log.episode + 1 == done ? std::string() : " (#" + std::to_string(log.episode) + ")";
    char line[512];
    std::snprintf(line, sizeof(line),
                  "episode %lld/%lld%s %s agents=%d eps=%.3f return=%.3f distance=%.1f "
                  "coverage=%.3f loss=%.4g (%.3f s)",
                  static_cast<long long>(done), static_cast<long long>(c.episodes), id.c_str(),
                  log.map.c_str(), log.agents, log.epsilon, log.episode_return, log.mean_distance,
                  log.coverage, log.loss, wall);
    log_info(line);
    if (config.eval_every > 0 && (done % config.eval_every == 0 || done == c.episodes)) {
      double sum_m = 0.0;
      double sum_h = 0.0;
      for (const learn::EvalRow& r : trainer.evaluate(config.eval_trials, config.eval_agents)) {
        append_line_durable(eval_csv, std::to_string(done) + "," + r.map + "," +
                                          std::to_string(r.agents) + "," + std::to_string(r.trial) +
                                          "," + format_number(r.magdqn_distance) + "," +
                                          format_number(r.hungarian_distance) + "," +
                                          format_number(r.magdqn_coverage));
        sum_m += r.magdqn_distance;
        sum_h += r.hungarian_distance;
      }
      char line2[160];
      std::snprintf(line2, sizeof(line2),
                    "eval after %lld episodes: magdqn/hungarian distance = %.3f",
                    static_cast<long long>(done), sum_h > 0.0 ? sum_m / sum_h : 0.0);
      log_info(line2);
    }
    if (done % config.checkpoint_every == 0 || done == end) {
      save_models(trainer, dir);
      trainer.save_checkpoint(checkpoint);
      if (warn_of_constant_networks(trainer, done, warned, manifest))
        write_manifest(dir, manifest);  // a crash later keeps the warning
    }
    if (config.snapshot_every > 0 && done % config.snapshot_every == 0) {
      fs::create_directories(dir / "snapshots");
      save_models(trainer, dir / "snapshots", "-" + std::to_string(done));
    }
  }
  if (source != nullptr)
    source->finish(manifest.config);
  // A finished run that was resumed with nothing left to do still leaves its models in place.
  if (result.ran == 0 && !fs::exists(dir / "model.json"))
    save_models(trainer, dir);
  result.episodes_done = trainer.episode();
  result.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  manifest.finished_utc = utc_now_iso8601();
  manifest.wall_s = result.wall_s;
  manifest.stages["episodes_per_s"] =
      result.wall_s > 0 ? static_cast<double>(result.ran) / result.wall_s : 0.0;
  write_manifest(dir, manifest);
  return result;
}

}  // namespace magex::exp
