// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "magex/core/binary_io.hpp"

namespace magex::dist {

/// How long a polling loop sleeps between tests: short against a trial or an episode (tens of
/// milliseconds and more), long enough that a waiting rank costs no CPU to speak of.
inline constexpr auto kPollInterval = std::chrono::microseconds(200);

/// The element count passed to BinaryReader::get_vector when a message carries one vector of
/// any length: the message's own size bounds it.
inline constexpr std::uint64_t kAnyCount = std::uint64_t{1} << 40;

/// Whether this magex was built with MPI (CMake option MAGEX_WITH_MPI).
bool built_with_mpi();

/// Whether an MPI launcher (mpirun, mpiexec, srun with PMI) started this process, from its
/// environment (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK). A plain `magex ...` gives false.
bool launched_by_mpi();

/// The MPI runtime for the lifetime of the program: the constructor initialises MPI (thread
/// level FUNNELED: only the main thread calls MPI) when launched_by_mpi(), the destructor
/// finalises it. Outside a launcher it does nothing, so a plain run behaves exactly as without
/// MPI. Built without MPI, a launch by mpirun with more than one rank throws Error ("built
/// without MPI"). One per process, in main().
class MpiRuntime {
 public:
  MpiRuntime(int& argc, char**& argv);
  ~MpiRuntime();
  MpiRuntime(const MpiRuntime&) = delete;
  MpiRuntime& operator=(const MpiRuntime&) = delete;
};

/// This process's rank in MPI_COMM_WORLD (0 without MPI).
int rank();
/// The number of ranks (1 without MPI).
int size();
/// More than one rank.
inline bool is_distributed() {
  return size() > 1;
}
/// The ranks on this host (MPI_COMM_TYPE_SHARED), 1 without MPI.
int local_size();
/// This host's name as MPI reports it.
std::string processor_name();

/// Worker threads for one rank: `requested` when > 0, else this host's cores shared among the
/// ranks on it (at least 1), so that N ranks on one machine do not oversubscribe its cores.
int threads_per_rank(int requested);

/// User and system CPU seconds of this process so far (getrusage), for the scaling records.
double process_cpu_s();

/// A message that arrived: who sent it, its tag and its bytes.
struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

/// Message tags of magex's protocols (eval and train use disjoint ones).
namespace tag {
inline constexpr int kGate = 1;      ///< rank 0 to the others: go (with a payload) or abort
inline constexpr int kRow = 2;       ///< eval: a finished trial's row, to rank 0
inline constexpr int kDone = 3;      ///< eval: a rank finished its share, to rank 0
inline constexpr int kStop = 4;      ///< eval: stop taking trials (--fail-fast, I/O error)
inline constexpr int kEpisode = 5;   ///< train: an actor's episode (log and transitions)
inline constexpr int kWeights = 6;   ///< train: the learner's parameters, to the actors
inline constexpr int kFinished = 7;  ///< train: an actor ran all its episodes
}  // namespace tag

/// A send in flight; owns its buffer until the send completes. Move-only.
class SendRequest {
 public:
  SendRequest() = default;
  SendRequest(SendRequest&& other) noexcept;
  SendRequest& operator=(SendRequest&& other) noexcept;
  SendRequest(const SendRequest&) = delete;
  SendRequest& operator=(const SendRequest&) = delete;
  /// Waits for completion (see wait()).
  ~SendRequest();
  /// Whether the send has completed (true for an empty request); never blocks.
  bool done();
  /// Waits, polling with short sleeps rather than spinning, until the send has completed.
  void wait();

 private:
  friend SendRequest send_async(int destination, int message_tag, std::string bytes);
  struct State;
  State* state_ = nullptr;
};

/// Starts sending `bytes` to `destination` (non-blocking).
SendRequest send_async(int destination, int message_tag, std::string bytes);
/// Sends and waits for completion (polling, see SendRequest::wait()).
void send(int destination, int message_tag, std::string bytes);
/// A message from `source` (or any when -1) with `message_tag` (any when -1), if one has
/// arrived; never blocks.
std::optional<Message> try_receive(int source = -1, int message_tag = -1);
/// Waits for a message, polling with short sleeps (Open MPI's blocking calls spin at 100 % CPU,
/// which would take a core from the trials on a small machine).
Message receive(int source = -1, int message_tag = -1);

/// Marks the part of a run during which ranks depend on each other: an error then must end
/// every rank (abort_all) rather than leave the others waiting. main() reads it.
void set_interdependent(bool value);
bool is_interdependent();
/// Ends every rank of the job with `code` (MPI_Abort); exits with it without MPI.
[[noreturn]] void abort_all(int code);

/// Rank 0's side of a start: open() sends every other rank a payload (they wait in
/// wait_for_gate()); destroyed unopened (an error on rank 0 before the work was handed out), it
/// tells them to give up, so that no rank is left waiting.
class Gate {
 public:
  Gate() = default;
  ~Gate();
  Gate(const Gate&) = delete;
  Gate& operator=(const Gate&) = delete;
  void open(const std::string& payload);
  bool is_open() const { return opened_; }

 private:
  bool opened_ = false;
};

/// A rank other than 0 waiting for rank 0's Gate: its payload, or empty when rank 0 gave up.
std::optional<std::string> wait_for_gate();

/// Messages are written with BinaryWriter and read with message_reader() (core/binary_io.hpp,
/// the format of training checkpoints too).
/// A reader of `m`'s bytes whose errors name the sender and `what` ("not a usable trial row").
BinaryReader message_reader(const Message& m, const std::string& what);

}  // namespace magex::dist
