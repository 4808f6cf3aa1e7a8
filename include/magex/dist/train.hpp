// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "magex/core/rng.hpp"
#include "magex/dist/communicator.hpp"
#include "magex/exp/training_run.hpp"
#include "magex/learn/trainer.hpp"

namespace magex::dist {

/// `magex train` over MPI ranks, an Ape-X-like actor/learner split (Horgan et al. 2018,
/// "Distributed Prioritized Experience Replay", ICLR; uniform replay here). Rank 0 is the
/// learner: it owns the networks and replay memories, stores the transitions the actors send
/// and runs the updates (updates_per_transition per transition, as a single process does), and
/// sends its parameters to every actor every `sync_every` episodes it has learned from. Ranks
/// 1..N-1 are actors: actor r plays episodes start + (r-1) + k(N-1) (the single-process
/// episode streams, interleaved) with the latest parameters it has received, learning nothing,
/// and sends each episode's log and closed transitions to the learner. Episodes reach the learner
/// in arrival order, so a run is not deterministic (one process is).
///
/// The learner's side. The constructor opens `gate` (rank 0's; the actors wait for it in
/// run_actor) with the episode range [trainer.episode(), end_episode) and the trainer's
/// parameters. Take the Gate before anything that may fail on rank 0 alone (the output folder,
/// a checkpoint), so that such an error releases the actors.
class Learner {
 public:
  Learner(Gate& gate, learn::Trainer& trainer, std::int64_t end_episode, std::int64_t sync_every);
  /// Drains the actors (waits for every actor to finish its episodes).
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;
  /// Waits for the next episode from any actor, learns from its transitions, advances the
  /// trainer's episode counter and returns the episode's log (loss and updates are the
  /// learner's). Precondition: fewer than end_episode - start calls so far.
  learn::EpisodeLog next();
  /// Waits for every actor to finish its episodes (dropping episodes not taken) and returns
  /// each rank's CPU seconds (user + system, learner first). Called by the destructor if not
  /// before.
  const std::vector<double>& finish();

 private:
  void send_weights();
  void on_finished(const Message& m);
  struct Sends;
  learn::Trainer& trainer_;
  std::int64_t sync_every_;
  std::int64_t received_ = 0;
  Rng rng_;
  std::unique_ptr<Sends> sends_;
  std::vector<double> cpu_s_;  ///< per rank, filled as the actors finish
};

/// An actor's episode message: its log and closed transitions (each with its network; the
/// transitions in the checkpoint's binary form, learn/transition_io.hpp).
std::string pack_episode(const learn::EpisodeLog& log,
                         const std::vector<learn::CollectedTransition>& transitions);
/// Reads pack_episode's bytes for `trainer` (its maps give the transitions' graphs); throws
/// InputError naming the reader's source for anything else. Loss and updates are left 0.
learn::EpisodeLog unpack_episode(BinaryReader& in, const learn::Trainer& trainer,
                                 std::vector<learn::CollectedTransition>& transitions);

/// An actor (rank > 0): waits for the learner's start, plays its episodes and returns when done,
/// or at once when rank 0 gave up.
void run_actor(learn::Trainer& trainer);

/// `magex train` on rank 0 of a distributed run: exp::run_training's files (train.csv, eval.csv,
/// checkpoints, models, manifest.json) with the episodes coming from the actors through a
/// Learner. train.csv rows are in arrival order (each row names its episode). `gate` must have
/// been taken before `dir` was prepared (see Learner). With --resume the learner continues
/// from the checkpoint's episode count (not an exact continuation: see docs/distributed.md).
exp::TrainingRunResult run_training_learner(Gate& gate, const exp::TrainingRunConfig& config,
                                            const std::filesystem::path& dir,
                                            const std::string& command_line,
                                            std::int64_t sync_every);
/// `magex train` on a rank other than 0: prepares the same maps and trainer (quietly) and runs
/// run_actor.
void run_training_actor(const exp::TrainingRunConfig& config);

}  // namespace magex::dist
