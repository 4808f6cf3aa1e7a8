// SPDX-License-Identifier: MIT
#include "magex/learn/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include "magex/core/binary_io.hpp"
#include "magex/core/check.hpp"
#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "magex/core/rng.hpp"
#include "magex/learn/magdqn_planner.hpp"
#include "magex/learn/n_step_returns.hpp"
#include "magex/learn/policy.hpp"
#include "magex/learn/transition_io.hpp"
#include "magex/plan/hungarian_planner.hpp"

namespace magex::learn {
namespace {

template <typename Enum, std::size_t N>
Enum parse_named(const std::string& key, const std::string& text,
                 const std::pair<const char*, Enum> (&names)[N]) {
  std::string known;
  for (const auto& [name, value] : names) {
    if (text == name)
      return value;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  throw ConfigError(key, text, "must be one of " + known);
}

constexpr std::pair<const char*, DiscountMode> kDiscounts[] = {
    {"decision", DiscountMode::kPerDecision}, {"elapsed", DiscountMode::kElapsed}};
constexpr std::pair<const char*, TrainMode> kModes[] = {
    {"centralised", TrainMode::kCentralised}, {"decentralised", TrainMode::kDecentralised}};

template <typename Enum, std::size_t N>
std::string name_of(Enum value, const std::pair<const char*, Enum> (&names)[N]) {
  for (const auto& [name, v] : names) {
    if (v == value)
      return name;
  }
  return "?";
}

constexpr std::string_view kCheckpointMagic = "magex-train-checkpoint";
constexpr std::uint32_t kCheckpointVersion = 1;

}  // namespace

std::string to_string(DiscountMode mode) {
  return name_of(mode, kDiscounts);
}
DiscountMode parse_discount_mode(const std::string& name) {
  return parse_named("discount_mode", name, kDiscounts);
}
std::string to_string(TrainMode mode) {
  return name_of(mode, kModes);
}
TrainMode parse_train_mode(const std::string& name) {
  return parse_named("mode", name, kModes);
}

void TrainConfig::validate() const {
  network.validate();
  parse_feature_set(network.feature_set);
  dqn.validate();
  if (episodes < 1)
    throw ConfigError("episodes", std::to_string(episodes), "must be >= 1");
  epsilon().validate();
  if (agents_min < 1 || agents_max < agents_min) {
    throw ConfigError("agents", std::to_string(agents_min) + "-" + std::to_string(agents_max),
                      "must be 1 <= min <= max");
  }
  if (!(min_agents_per_node >= 0.0) || !std::isfinite(min_agents_per_node)) {
    throw ConfigError("min_agents_per_node", std::to_string(min_agents_per_node),
                      "must be a finite number of agents per node >= 0");
  }
  if (!(coverage_weight >= 0.0) || !std::isfinite(coverage_weight)) {
    throw ConfigError("coverage_weight", std::to_string(coverage_weight), "must be >= 0");
  }
  if (!std::isfinite(terminal_bonus)) {
    throw ConfigError("terminal_bonus", std::to_string(terminal_bonus), "must be finite");
  }
  if (max_decisions < 0) {
    throw ConfigError("max_decisions", std::to_string(max_decisions), "must be >= 0");
  }
  if (!train_decision.empty() && !is_decision_rule(train_decision)) {
    throw ConfigError("train_decision", train_decision, "must be 'sequential', 'joint' or 'team'");
  }
  if (updates_per_transition < 0) {
    throw ConfigError("updates_per_transition", std::to_string(updates_per_transition),
                      "must be >= 0");
  }
  if (n_step < 0) {
    throw ConfigError(
        "n_step", std::to_string(n_step),
        "must be >= 1 (transitions per return) or 0 (the return to the episode's end)");
  }
  if (learning_rate_end && !(*learning_rate_end > 0.0 && std::isfinite(*learning_rate_end))) {
    throw ConfigError("learning_rate_end", std::to_string(*learning_rate_end),
                      "must be a finite learning rate > 0");
  }
  planner.validate();
  sim.validate();
}

EpsilonSchedule TrainConfig::epsilon() const {
  EpsilonSchedule s;
  s.start = epsilon_start;
  s.end = epsilon_end;
  s.episodes = episodes;
  return s;
}

double TrainConfig::learning_rate(std::int64_t episode) const {
  if (!learning_rate_end)
    return dqn.adam.learning_rate;
  return linear_schedule(dqn.adam.learning_rate, *learning_rate_end, episodes, episode);
}

env::EnvConfig TrainConfig::training_environment() const {
  env::EnvConfig e;
  e.features = parse_feature_set(network.feature_set);
  e.decision = env::parse_decision_rule(train_decision.empty() ? network.decision : train_decision,
                                        train_decision.empty() ? "decision" : "train_decision");
  e.reward.kind = reward;
  e.reward.coverage_weight = coverage_weight;
  e.reward.terminal_bonus = terminal_bonus;
  e.planner = planner;
  e.sim = sim;
  e.sim.max_decisions = max_decisions;
  e.sim.record_trace = false;
  return e;
}

env::EnvConfig TrainConfig::evaluation_environment() const {
  env::EnvConfig e = training_environment();
  e.decision = env::parse_decision_rule(network.decision);
  e.sim.max_decisions = 0;
  e.keep_observations = false;
  return e;
}

// One episode's learning side: what becomes of each transition the environment closes. Records
// it (TransitionRecord, the return), discounts it, folds it into its agent's n-step return and
// hands each finished return to the learner (Trainer::learn) or to a collector.
class Trainer::EpisodeSink {
 public:
  EpisodeSink(const Trainer& trainer, Trainer* learning, std::vector<CollectedTransition>* collect,
              std::size_t map_index, int agents, double distance_unit, Rng& rng)
      : trainer_(&trainer),
        learning_(learning),
        collect_(collect),
        map_(map_index),
        distance_unit_(distance_unit),
        rng_(&rng),
        returns_(trainer.config_.n_step, agents) {}

  void take(std::span<const env::EnvTransition> closed, int width) {
    for (const env::EnvTransition& c : closed)
      take(c, width);
  }

  // The agent's chain breaks (it found no node): its waiting returns leave with what they have.
  void flush(int agent) {
    ready_.clear();
    returns_.flush(agent, ready_);
    emit(agent);
  }

  double episode_return() const { return return_; }
  std::int64_t transitions() const { return transitions_; }
  std::int64_t updates() const { return updates_; }
  double mean_loss() const { return updates_ == 0 ? 0.0 : loss_sum_ / updates_; }
  std::vector<TransitionRecord>& records() { return records_; }

 private:
  void take(const env::EnvTransition& c, int width) {
    const bool done = c.ended();
    const double gamma = trainer_->config_.dqn.discount;
    const double discount =
        done ? 0.0
        : trainer_->config_.discount_mode == DiscountMode::kPerDecision
            ? gamma
            : std::pow(gamma, std::max(c.end_time - c.start_time, 0.0) / distance_unit_);
    TransitionRecord rec;
    rec.agent = c.agent;
    rec.action = c.action;
    rec.start_time = c.start_time;
    rec.end_time = c.end_time;
    rec.reward = c.reward;
    rec.discount = discount;
    rec.done = done;
    records_.push_back(rec);
    return_ += c.reward;
    ++transitions_;
    if (learning_ == nullptr && collect_ == nullptr)
      return;
    const int n = static_cast<int>(c.observation.size()) / width;
    Transition t;
    t.graph = trainer_->operators_[map_];
    t.action = c.action;
    t.reward = static_cast<float>(c.reward);
    t.discount = static_cast<float>(discount);
    t.done = done;
    t.state = Eigen::Map<const FeatureMatrix>(c.observation.data(), n, width);
    // An ended transition has no s': the state stands in (it is never bootstrapped from).
    t.next_state =
        done ? t.state
             : FeatureMatrix(Eigen::Map<const FeatureMatrix>(c.next_observation.data(), n, width));
    if (!done)
      t.next_valid = c.next_valid;
    ready_.clear();
    returns_.push(c.agent, std::move(t), ready_);
    emit(c.agent);
  }

  void emit(int agent) {
    for (Transition& t : ready_) {
      CollectedTransition c{trainer_->network_for(agent), static_cast<std::uint32_t>(map_),
                            std::move(t)};
      if (collect_ != nullptr) {
        collect_->push_back(std::move(c));
        continue;
      }
      updates_ += learning_->learn(std::move(c), *rng_, loss_sum_);
    }
    ready_.clear();
  }

  const Trainer* trainer_;
  Trainer* learning_;
  std::vector<CollectedTransition>* collect_;
  std::size_t map_;
  double distance_unit_;
  Rng* rng_;
  NStepReturns returns_;
  std::vector<Transition> ready_;
  double return_ = 0.0;
  double loss_sum_ = 0.0;
  std::int64_t transitions_ = 0;
  std::int64_t updates_ = 0;
  std::vector<TransitionRecord> records_;
};

Trainer::Trainer(const TrainConfig& config, std::vector<TrainingMap> maps)
    : config_(config), maps_(std::move(maps)) {
  config_.validate();
  // The model files record the target semantics the episodes were played under.
  config_.network = with_planner_semantics(config_.network, config_.planner);
  if (maps_.empty())
    throw ConfigError("maps", "", "training needs at least one map");
  for (const TrainingMap& m : maps_) {
    MAGEX_CHECK(m.map != nullptr && m.graph != nullptr);
    operators_.push_back(region_graph_operator(*m.graph));
  }
  const int networks = config_.mode == TrainMode::kCentralised ? 1 : config_.agents_max;
  for (int k = 0; k < networks; ++k) {
    const std::uint64_t seed =
        mix_seed(config_.seed, {hash_string("network"), static_cast<std::uint64_t>(k)});
    learners_.push_back(std::make_unique<DqnLearner>(config_.network, config_.dqn, seed));
    if (!config_.network.input_prior.empty()) {
      // With a prior the untrained policy is the prior exactly; the network learns corrections.
      learners_.back()->online().zero_head();
      learners_.back()->sync_target();
    }
    replays_.push_back(std::make_unique<ReplayBuffer>(config_.dqn.replay_capacity));
  }
}

Trainer::~Trainer() = default;

void Trainer::set_initial_network(const ChebGcn& network) {
  for (auto& l : learners_) {
    MAGEX_CHECK_EQ(network.parameter_count(), l->online().parameter_count());
    std::copy(network.parameters().begin(), network.parameters().end(),
              l->online().parameters().begin());
    l->sync_target();
  }
}

int Trainer::network_for(int agent) const {
  return config_.mode == TrainMode::kCentralised ? 0 : std::min(agent, num_networks() - 1);
}

const ChebGcn& Trainer::network(int index) const {
  MAGEX_CHECK(index >= 0 && index < num_networks());
  return learners_[static_cast<std::size_t>(index)]->online();
}

std::vector<int> Trainer::constant_networks() const {
  constexpr std::size_t kSamples = 256;
  std::vector<int> out;
  for (int i = 0; i < num_networks(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (adds_only_a_constant(learners_[k]->online(), *replays_[k], kSamples))
      out.push_back(i);
  }
  return out;
}

EpisodeLog Trainer::run_episode() {
  EpisodeLog log = play(episode_, this, nullptr, &records_);
  ++episode_;
  return log;
}

EpisodeLog Trainer::collect_episode(std::int64_t episode,
                                    std::vector<CollectedTransition>& out) const {
  return play(episode, nullptr, &out, nullptr);
}

std::int64_t Trainer::learn(CollectedTransition transition, Rng& rng, double& loss_sum) {
  MAGEX_CHECK(transition.network >= 0 && transition.network < num_networks());
  MAGEX_CHECK_LT(transition.map, operators_.size());
  transition.transition.graph = operators_[transition.map];
  const auto k = static_cast<std::size_t>(transition.network);
  ReplayBuffer& replay = *replays_[k];
  replay.push(std::move(transition.transition));
  const auto batch = static_cast<std::size_t>(config_.dqn.batch_size);
  if (replay.size() < batch)
    return 0;
  if (config_.learning_rate_end)
    learners_[k]->optimizer().set_learning_rate(config_.learning_rate(episode_));
  for (int u = 0; u < config_.updates_per_transition; ++u) {
    replay.sample(batch, rng, batch_);
    loss_sum += learners_[k]->update(batch_);
  }
  return config_.updates_per_transition;
}

std::vector<float> Trainer::parameters() const {
  std::vector<float> out;
  for (const auto& l : learners_) {
    out.insert(out.end(), l->online().parameters().begin(), l->online().parameters().end());
  }
  return out;
}

void Trainer::set_parameters(std::span<const float> values) {
  std::size_t offset = 0;
  for (auto& l : learners_) {
    const std::span<float> p = l->online().parameters();
    MAGEX_CHECK_LE(offset + p.size(), values.size());
    std::copy(values.begin() + static_cast<std::ptrdiff_t>(offset),
              values.begin() + static_cast<std::ptrdiff_t>(offset + p.size()), p.begin());
    offset += p.size();
  }
  MAGEX_CHECK_EQ(offset, values.size());
}

EpisodeLog Trainer::play(std::int64_t episode, Trainer* learning,
                         std::vector<CollectedTransition>* collect,
                         std::vector<TransitionRecord>* records) const {
  Rng rng(mix_seed(config_.seed, {hash_string("episode"), static_cast<std::uint64_t>(episode)}));
  const std::size_t m = rng.uniform_index(maps_.size());
  // The least team size with at least min_agents_per_node agents per node (the comparison the
  // switched model's planner makes), within [agents_min, agents_max].
  int fewest = config_.agents_min;
  const double nodes = static_cast<double>(maps_[m].graph->num_nodes());
  while (fewest < config_.agents_max &&
         static_cast<double>(fewest) < config_.min_agents_per_node * nodes)
    ++fewest;
  const int agents = static_cast<int>(rng.uniform_int(fewest, config_.agents_max));
  const std::vector<Cell> starts = env::start_cells(maps_[m]);
  if (starts.empty())
    throw PlanningError("map '" + maps_[m].name + "' has no start cell");
  Cell start = starts[rng.uniform_index(starts.size())];
  if (config_.start) {
    start = *config_.start;
    if (std::find(starts.begin(), starts.end(), start) == starts.end()) {
      throw PlanningError("map '" + maps_[m].name + "': the start (" + std::to_string(start.x) +
                          ", " + std::to_string(start.y) + ") is not a free cell of a segment");
    }
  }
  const double epsilon = config_.epsilon().value(episode);
  // The episode's stream for a stochastic planner (none here); drawn so that the exploration and
  // replay draws that follow stay where the episode seed puts them.
  (void)rng.next_u64();

  env::EnvConfig setting = config_.training_environment();
  setting.keep_observations = learning != nullptr || collect != nullptr;
  env::Environment environment(setting);
  environment.reset(maps_[m], agents, start);
  const int width = environment.feature_count();
  EpisodeSink sink(*this, learning, collect, m, agents, environment.distance_unit(), rng);
  QChooser chooser;
  std::vector<int> choices;
  const auto network_of = [this](int agent) -> const ChebGcn& {
    return network(network_for(agent));
  };
  sink.take(environment.closed(), width);
  while (!environment.done()) {
    const env::Turn& turn = environment.turn();
    // Learning from what closed at this turn came first (the sink took it): the agent chooses
    // with the networks it updated.
    chooser.choose(turn, environment.observations(), width, *operators_[m], network_of, epsilon,
                   &rng, choices);
    if (!turn.distinct && choices.front() < 0)
      sink.flush(turn.agents.front());
    environment.step(choices);
    sink.take(environment.closed(), width);
  }
  const sim::EpisodeResult& result = environment.result();

  EpisodeLog log;
  log.episode = episode;
  log.map = maps_[m].name;
  log.agents = agents;
  log.epsilon = epsilon;
  log.episode_return = sink.episode_return();
  log.mean_distance = result.mean_distance;
  log.coverage = result.coverage;
  log.loss = sink.mean_loss();
  log.transitions = sink.transitions();
  log.updates = sink.updates();
  log.status = result.status;
  if (records != nullptr)
    *records = std::move(sink.records());
  return log;
}

std::vector<EvalRow> Trainer::evaluate(int trials, const std::vector<int>& team_sizes) const {
  std::vector<EvalRow> rows;
  sim::SimConfig sim = config_.sim;
  sim.max_decisions = 0;
  sim.record_trace = false;
  env::Environment environment(config_.evaluation_environment());
  QChooser chooser;
  std::vector<int> choices;
  const auto network_of = [this](int agent) -> const ChebGcn& {
    return network(network_for(agent));
  };
  for (std::size_t m = 0; m < maps_.size(); ++m) {
    const std::vector<Cell> starts = env::start_cells(maps_[m]);
    if (starts.empty())
      continue;
    for (int agents : team_sizes) {
      for (int trial = 0; trial < trials; ++trial) {
        Rng rng(mix_seed(config_.seed, {hash_string("eval"), m, static_cast<std::uint64_t>(agents),
                                        static_cast<std::uint64_t>(trial)}));
        const Cell start = starts[rng.uniform_index(starts.size())];
        EvalRow row;
        row.map = maps_[m].name;
        row.agents = agents;
        row.trial = trial;
        environment.reset(maps_[m], agents, start);
        while (!environment.done()) {
          chooser.choose(environment.turn(), environment.observations(),
                         environment.feature_count(), *operators_[m], network_of, 0.0, nullptr,
                         choices);
          environment.step(choices);
        }
        row.magdqn_distance = environment.result().mean_distance;
        row.magdqn_coverage = environment.result().coverage;
        plan::Problem problem;
        problem.map = maps_[m].map;
        problem.graph = maps_[m].graph;
        problem.start = start;
        problem.num_agents = agents;
        plan::HungarianPlanner planner(config_.planner);
        planner.reset(problem);
        plan::PlannerController controller(planner);
        row.hungarian_distance =
            sim::run_episode(*maps_[m].map, start, agents, controller, sim).mean_distance;
        rows.push_back(row);
      }
    }
  }
  return rows;
}

void Trainer::save_checkpoint(const std::filesystem::path& path) const {
  BinaryWriter w;
  w.put_string(kCheckpointMagic);
  w.put<std::uint32_t>(kCheckpointVersion);
  w.put<std::uint64_t>(config_.seed);
  w.put_string(config_.network.feature_set + "/" + to_string(config_.mode));
  w.put<std::uint64_t>(maps_.size());
  for (const TrainingMap& m : maps_)
    w.put_string(m.name);
  w.put<std::int64_t>(episode_);
  w.put<std::uint64_t>(learners_.size());
  for (std::size_t k = 0; k < learners_.size(); ++k) {
    const DqnLearner& l = *learners_[k];
    w.put_span(l.online().parameters());
    w.put_span(l.target().parameters());
    w.put<std::int64_t>(l.updates());
    w.put<std::int64_t>(l.optimizer().steps());
    w.put_span(l.optimizer().first_moment());
    w.put_span(l.optimizer().second_moment());
    const ReplayBuffer& r = *replays_[k];
    w.put<std::uint64_t>(r.next_slot());
    w.put<std::uint64_t>(r.pushed());
    w.put<std::uint64_t>(r.slots().size());
    for (const Transition& t : r.slots()) {
      std::uint32_t map_index = 0;
      while (map_index < operators_.size() && operators_[map_index] != t.graph)
        ++map_index;
      MAGEX_CHECK_LT(map_index, operators_.size());
      write_transition(w, map_index, t);
    }
  }
  write_file_atomic(path, w.bytes());
}

void Trainer::load_checkpoint(const std::filesystem::path& path) {
  BinaryReader r(read_file(path), path.string(), "not a usable training checkpoint");
  if (r.get_string() != kCheckpointMagic)
    r.fail("wrong format");
  if (r.get<std::uint32_t>() != kCheckpointVersion)
    r.fail("unsupported version");
  if (r.get<std::uint64_t>() != config_.seed)
    r.fail("written for another --seed");
  if (r.get_string() != config_.network.feature_set + "/" + to_string(config_.mode)) {
    r.fail("written for another feature set or mode");
  }
  if (r.get<std::uint64_t>() != maps_.size())
    r.fail("written for another list of maps");
  for (const TrainingMap& m : maps_) {
    if (r.get_string() != m.name)
      r.fail("written for another list of maps");
  }
  const auto episode = r.get<std::int64_t>();
  if (r.get<std::uint64_t>() != learners_.size())
    r.fail("written for another number of networks");
  const std::size_t params = learners_.front()->online().parameter_count();
  // Any count the file can hold is read, so that a network of another shape is named as such.
  constexpr std::uint64_t kAnyCount = std::uint64_t{1} << 32;
  for (std::size_t k = 0; k < learners_.size(); ++k) {
    DqnLearner& l = *learners_[k];
    const auto online = r.get_vector<float>(kAnyCount);
    const auto target = r.get_vector<float>(kAnyCount);
    if (online.size() != params || target.size() != params) {
      r.fail("written for another network (" + std::to_string(online.size()) +
             " parameters, this one has " + std::to_string(params) + ")");
    }
    const auto updates = r.get<std::int64_t>();
    const auto steps = r.get<std::int64_t>();
    const auto first = r.get_vector<float>(params);
    const auto second = r.get_vector<float>(params);
    if (first.size() != params || second.size() != params)
      r.fail("bad optimiser state");
    const auto next = r.get<std::uint64_t>();
    const auto pushed = r.get<std::uint64_t>();
    const auto count = r.get<std::uint64_t>();
    if (count > replays_[k]->capacity() || (next != 0 && next >= count))
      r.fail("bad replay");
    std::vector<Transition> slots(count);
    for (Transition& t : slots) {
      std::uint32_t map_index = 0;
      t = read_transition(r, operators_, config_.network.input_features, map_index);
    }
    std::copy(online.begin(), online.end(), l.online().parameters().begin());
    std::copy(target.begin(), target.end(), l.target().parameters().begin());
    l.restore_updates(updates);
    l.optimizer().restore(steps, first, second);
    replays_[k]->restore(std::move(slots), next, pushed);
  }
  if (!r.at_end())
    r.fail("trailing bytes");
  episode_ = episode;
}

}  // namespace magex::learn
