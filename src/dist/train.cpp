// SPDX-License-Identifier: MIT
#include "magex/dist/train.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/files.hpp"
#include "magex/core/log.hpp"
#include "magex/exp/manifest.hpp"
#include "magex/exp/trial.hpp"
#include "magex/learn/model_file.hpp"
#include "magex/learn/transition_io.hpp"

namespace magex::dist {
namespace {

std::string pack_parameters(const std::vector<float>& parameters) {
  BinaryWriter p;
  p.put_vector(parameters);
  return p.take();
}

std::vector<float> unpack_parameters(const Message& m) {
  BinaryReader u = message_reader(m, "not a usable parameter message");
  std::vector<float> out = u.get_vector<float>(kAnyCount);
  if (!u.at_end())
    u.fail("trailing bytes");
  return out;
}

}  // namespace

std::string pack_episode(const learn::EpisodeLog& log,
                         const std::vector<learn::CollectedTransition>& transitions) {
  BinaryWriter p;
  p.put<std::int64_t>(log.episode);
  p.put_string(log.map);
  p.put<std::int32_t>(log.agents);
  p.put<double>(log.epsilon);
  p.put<double>(log.episode_return);
  p.put<double>(log.mean_distance);
  p.put<double>(log.coverage);
  p.put<std::int64_t>(log.transitions);
  p.put<std::int32_t>(static_cast<std::int32_t>(log.status));
  p.put<std::uint64_t>(transitions.size());
  for (const learn::CollectedTransition& c : transitions) {
    p.put<std::int32_t>(c.network);
    learn::write_transition(p, c.map, c.transition);
  }
  return p.take();
}

learn::EpisodeLog unpack_episode(BinaryReader& u, const learn::Trainer& trainer,
                                 std::vector<learn::CollectedTransition>& transitions) {
  learn::EpisodeLog log;
  log.episode = u.get<std::int64_t>();
  log.map = u.get_string();
  log.agents = u.get<std::int32_t>();
  log.epsilon = u.get<double>();
  log.episode_return = u.get<double>();
  log.mean_distance = u.get<double>();
  log.coverage = u.get<double>();
  log.transitions = u.get<std::int64_t>();
  log.status = static_cast<sim::EpisodeStatus>(u.get<std::int32_t>());
  const auto count = u.get<std::uint64_t>();
  if (count > kAnyCount)
    u.fail("implausible transition count " + std::to_string(count));
  transitions.clear();
  for (std::uint64_t i = 0; i < count; ++i) {
    learn::CollectedTransition c;
    c.network = u.get<std::int32_t>();
    if (c.network < 0 || c.network >= trainer.num_networks())
      u.fail("bad network index " + std::to_string(c.network));
    c.transition = learn::read_transition(u, trainer.graph_operators(),
                                          trainer.config().network.input_features, c.map);
    transitions.push_back(std::move(c));
  }
  if (!u.at_end())
    u.fail("trailing bytes");
  return log;
}

// Per actor: the weights send in flight (a newer one is skipped while it is), and whether the
// actor has finished (nothing more is sent to it but the acknowledgement).
struct Learner::Sends {
  std::vector<SendRequest> weights;
  std::vector<SendRequest> acks;
  std::vector<bool> finished;
  int finished_count = 0;
};

void Learner::on_finished(const Message& m) {
  const auto r = static_cast<std::size_t>(m.source);
  if (sends_->finished[r])
    return;
  sends_->finished[r] = true;
  ++sends_->finished_count;
  BinaryReader u = message_reader(m, "not a usable finish message");
  cpu_s_[r] = u.get<double>();
  sends_->acks[r] = send_async(m.source, tag::kFinished, "");
}

Learner::Learner(Gate& gate, learn::Trainer& trainer, std::int64_t end_episode,
                 std::int64_t sync_every)
    : trainer_(trainer),
      sync_every_(std::max<std::int64_t>(1, sync_every)),
      rng_(mix_seed(trainer.config().seed, {hash_string("learner")})),
      sends_(std::make_unique<Sends>()) {
  MAGEX_CHECK(is_distributed() && rank() == 0);
  BinaryWriter p;
  p.put<std::int64_t>(trainer.episode());
  p.put<std::int64_t>(end_episode);
  p.put_vector(trainer.parameters());
  gate.open(p.bytes());
  set_interdependent(true);
  sends_->weights.resize(static_cast<std::size_t>(size()));
  sends_->acks.resize(static_cast<std::size_t>(size()));
  sends_->finished.assign(static_cast<std::size_t>(size()), false);
  cpu_s_.assign(static_cast<std::size_t>(size()), 0.0);
  log_info("train: learner on rank 0, " + std::to_string(size() - 1) +
           " actor rank(s), parameters sent every " + std::to_string(sync_every_) + " episode(s)");
}

Learner::~Learner() {
  if (std::uncaught_exceptions() == 0)
    finish();
  // else main() ends every rank (abort_all)
}

const std::vector<double>& Learner::finish() {
  if (!sends_)
    return cpu_s_;
  // Every actor sends kFinished after its last episode and waits for the acknowledgement, after
  // which nothing more is sent to it, so no message is left unreceived.
  while (sends_->finished_count < size() - 1) {
    if (auto m = try_receive()) {
      // An episode the caller did not take (it stopped early) is dropped.
      if (m->tag == tag::kFinished)
        on_finished(*m);
      continue;
    }
    std::this_thread::sleep_for(kPollInterval);
  }
  sends_.reset();  // waits for the sends in flight
  cpu_s_[0] = process_cpu_s();
  set_interdependent(false);
  return cpu_s_;
}

learn::EpisodeLog Learner::next() {
  while (true) {
    auto m = try_receive();
    if (!m) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    if (m->tag == tag::kFinished) {
      on_finished(*m);
      continue;
    }
    MAGEX_CHECK_EQ(m->tag, tag::kEpisode);
    std::vector<learn::CollectedTransition> transitions;
    BinaryReader u = message_reader(*m, "not a usable episode message");
    learn::EpisodeLog log = unpack_episode(u, trainer_, transitions);
    double loss_sum = 0.0;
    std::int64_t updates = 0;
    for (learn::CollectedTransition& t : transitions) {
      updates += trainer_.learn(std::move(t), rng_, loss_sum);
    }
    log.loss = updates == 0 ? 0.0 : loss_sum / static_cast<double>(updates);
    log.updates = updates;
    trainer_.set_episode(trainer_.episode() + 1);
    ++received_;
    if (received_ % sync_every_ == 0)
      send_weights();
    return log;
  }
}

void Learner::send_weights() {
  const std::string bytes = pack_parameters(trainer_.parameters());
  for (int r = 1; r < size(); ++r) {
    const auto i = static_cast<std::size_t>(r);
    if (sends_->finished[i] || !sends_->weights[i].done())
      continue;  // busy: it gets a newer one
    sends_->weights[i] = send_async(r, tag::kWeights, bytes);
  }
}

namespace {

// An actor's episodes once the learner has sent `payload` (its range and parameters).
void act(learn::Trainer& trainer, const std::string& payload) {
  set_interdependent(true);
  BinaryReader u(payload, "MPI message from rank 0", "not a usable training start");
  const auto start = u.get<std::int64_t>();
  const auto end = u.get<std::int64_t>();
  trainer.set_parameters(u.get_vector<float>(kAnyCount));
  const int actors = size() - 1;
  auto take_weights = [&] {
    // Only the newest parameters matter; older ones still queued are skipped.
    std::optional<Message> latest;
    while (auto m = try_receive(0, tag::kWeights))
      latest = std::move(m);
    if (latest)
      trainer.set_parameters(unpack_parameters(*latest));
  };
  SendRequest pending;
  std::vector<learn::CollectedTransition> transitions;
  for (std::int64_t e = start + (rank() - 1); e < end; e += actors) {
    take_weights();
    transitions.clear();
    const learn::EpisodeLog log = trainer.collect_episode(e, transitions);
    std::string bytes = pack_episode(log, transitions);
    // One episode in flight at most: the learner's pace holds the actors back (back-pressure).
    while (!pending.done()) {
      take_weights();
      std::this_thread::sleep_for(kPollInterval);
    }
    pending = send_async(0, tag::kEpisode, std::move(bytes));
  }
  while (!pending.done()) {
    take_weights();
    std::this_thread::sleep_for(kPollInterval);
  }
  BinaryWriter done;
  done.put<double>(process_cpu_s());
  send(0, tag::kFinished, done.take());
  // Weights sent before the acknowledgement arrive before it (MPI's non-overtaking order).
  while (true) {
    if (auto m = try_receive(0)) {
      if (m->tag == tag::kFinished)
        break;
      continue;
    }
    std::this_thread::sleep_for(kPollInterval);
  }
  set_interdependent(false);
}

}  // namespace

void run_actor(learn::Trainer& trainer) {
  const auto payload = wait_for_gate();
  if (!payload || payload->empty())
    return;  // rank 0 stopped first (it reports why), or no work
  act(trainer, *payload);
}

namespace {

// The learner's episodes: from the actors, through a Learner, into exp::run_training's loop.
class LearnerSource final : public exp::EpisodeSource {
 public:
  LearnerSource(Gate& gate, std::int64_t sync_every) : gate_(gate), sync_every_(sync_every) {}
  void begin(learn::Trainer& trainer, std::int64_t end_episode) override {
    if (trainer.episode() < end_episode) {
      learner_ = std::make_unique<Learner>(gate_, trainer, end_episode, sync_every_);
    } else {
      gate_.open("");  // nothing to do: the actors are released with an empty range
    }
  }
  learn::EpisodeLog next(learn::Trainer&) override { return learner_->next(); }
  void finish(nlohmann::json& manifest_config) override {
    // Each rank's CPU time: what the run would take on idle cores is about the largest.
    if (learner_) manifest_config["dispatch"]["rank_cpu_s"] = learner_->finish();
  }

 private:
  Gate& gate_;
  std::int64_t sync_every_;
  std::unique_ptr<Learner> learner_;
};

}  // namespace

exp::TrainingRunResult run_training_learner(Gate& gate, const exp::TrainingRunConfig& config,
                                            const std::filesystem::path& dir,
                                            const std::string& command_line,
                                            std::int64_t sync_every) {
  exp::TrainingRunConfig run = config;
  run.manifest_config["dispatch"] = {{"mpi_ranks", size()},
                                     {"learner", 0},
                                     {"actors", size() - 1},
                                     {"sync_every_episodes", sync_every},
                                     {"log_order", "arrival"}};
  LearnerSource source(gate, sync_every);
  return exp::run_training(run, dir, command_line, &source);
}

void run_training_actor(const exp::TrainingRunConfig& config) {
  // Waits for the learner first, so that an error on rank 0 (the folder, a map, the checkpoint)
  // is reported once, by rank 0.
  const auto payload = wait_for_gate();
  if (!payload || payload->empty())
    return;
  set_interdependent(true);  // from here on the learner counts on this rank
  exp::PreparedTraining run;
  {
    const LogLevel level = log_level();
    if (level < LogLevel::kWarning)
      set_log_level(LogLevel::kWarning);
    run = exp::prepare_training(config, /*quiet=*/true);
    set_log_level(level);
  }
  act(*run.trainer, *payload);
}

}  // namespace magex::dist
