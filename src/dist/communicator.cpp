// SPDX-License-Identifier: MIT
// The one file that includes mpi.h. Built without MPI (MAGEX_HAVE_MPI undefined), every process
// is rank 0 of 1 and asking for more ranks is an error that says so.
#include "magex/dist/communicator.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "magex/core/check.hpp"
#include "magex/core/error.hpp"

#ifdef MAGEX_HAVE_MPI
#include <mpi.h>
#endif

namespace magex::dist {
namespace {

std::atomic<bool> g_interdependent{false};
bool g_initialised = false;
int g_rank = 0;
int g_size = 1;
int g_local_size = 1;

[[maybe_unused]] int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? -1 : std::atoi(v);
}

}  // namespace

bool built_with_mpi() {
#ifdef MAGEX_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

MpiRuntime::MpiRuntime(int& argc, char**& argv) {
  if (!launched_by_mpi())
    return;
#ifdef MAGEX_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  MPI_Comm local = MPI_COMM_NULL;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, g_rank, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &g_local_size);
  MPI_Comm_free(&local);
#else
  (void)argc;
  (void)argv;
  int n = env_int("OMPI_COMM_WORLD_SIZE");
  if (n < 0)
    n = env_int("PMI_SIZE");
  if (n > 1) {
    throw Error("started by an MPI launcher with " + std::to_string(n) +
                " ranks, but this magex was built without MPI (MAGEX_WITH_MPI=OFF or no "
                "libopenmpi-dev at configure time); rebuild with MPI or run a single process");
  }
#endif
}

MpiRuntime::~MpiRuntime() {
#ifdef MAGEX_HAVE_MPI
  if (g_initialised)
    MPI_Finalize();
#endif
}

int rank() {
  return g_rank;
}
int size() {
  return g_size;
}
int local_size() {
  return g_local_size;
}

std::string processor_name() {
#ifdef MAGEX_HAVE_MPI
  if (g_initialised) {
    char name[MPI_MAX_PROCESSOR_NAME];
    int length = 0;
    MPI_Get_processor_name(name, &length);
    return std::string(name, static_cast<std::size_t>(length));
  }
#endif
  return "localhost";
}

int threads_per_rank(int requested) {
  if (requested > 0)
    return requested;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, local_size()));
}

double process_cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void set_interdependent(bool value) {
  g_interdependent.store(value);
}
bool is_interdependent() {
  return g_interdependent.load();
}

void abort_all(int code) {
#ifdef MAGEX_HAVE_MPI
  if (g_initialised)
    MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::_Exit(code);
}

#ifdef MAGEX_HAVE_MPI

struct SendRequest::State {
  std::string bytes;
  MPI_Request request = MPI_REQUEST_NULL;
};

SendRequest send_async(int destination, int message_tag, std::string bytes) {
  MAGEX_CHECK(g_initialised);
  SendRequest r;
  r.state_ = new SendRequest::State{std::move(bytes), MPI_REQUEST_NULL};
  MPI_Isend(r.state_->bytes.data(), static_cast<int>(r.state_->bytes.size()), MPI_BYTE, destination,
            message_tag, MPI_COMM_WORLD, &r.state_->request);
  return r;
}

bool SendRequest::done() {
  if (state_ == nullptr)
    return true;
  int flag = 0;
  MPI_Test(&state_->request, &flag, MPI_STATUS_IGNORE);
  if (flag) {
    delete state_;
    state_ = nullptr;
  }
  return flag != 0;
}

std::optional<Message> try_receive(int source, int message_tag) {
  MAGEX_CHECK(g_initialised);
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source < 0 ? MPI_ANY_SOURCE : source, message_tag < 0 ? MPI_ANY_TAG : message_tag,
             MPI_COMM_WORLD, &flag, &status);
  if (!flag)
    return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.bytes.resize(static_cast<std::size_t>(count));
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

#else  // the stub: never reached with one rank, since nobody else exists to talk to

struct SendRequest::State {};

SendRequest send_async(int, int, std::string) {
  throw Error("this magex was built without MPI; no other rank to send to");
}
bool SendRequest::done() {
  return true;
}
std::optional<Message> try_receive(int, int) {
  throw Error("this magex was built without MPI; no other rank to receive from");
}

#endif

SendRequest::SendRequest(SendRequest&& other) noexcept : state_(other.state_) {
  other.state_ = nullptr;
}

SendRequest& SendRequest::operator=(SendRequest&& other) noexcept {
  if (this != &other) {
    wait();
    state_ = other.state_;
    other.state_ = nullptr;
  }
  return *this;
}

SendRequest::~SendRequest() {
  wait();
}

void SendRequest::wait() {
  while (!done())
    std::this_thread::sleep_for(kPollInterval);
}

void send(int destination, int message_tag, std::string bytes) {
  send_async(destination, message_tag, std::move(bytes)).wait();
}

Message receive(int source, int message_tag) {
  while (true) {
    if (auto m = try_receive(source, message_tag))
      return std::move(*m);
    std::this_thread::sleep_for(kPollInterval);
  }
}

Gate::~Gate() {
  if (opened_ || size() <= 1)
    return;
  // Rank 0 gave up before handing out the work: release the others.
  std::vector<SendRequest> sends;
  for (int r = 1; r < size(); ++r)
    sends.push_back(send_async(r, tag::kGate, std::string(1, '\0')));
}

void Gate::open(const std::string& payload) {
  MAGEX_CHECK(!opened_);
  opened_ = true;
  std::vector<SendRequest> sends;
  for (int r = 1; r < size(); ++r)
    sends.push_back(send_async(r, tag::kGate, "\1" + payload));
}

std::optional<std::string> wait_for_gate() {
  const Message m = receive(0, tag::kGate);
  MAGEX_CHECK(!m.bytes.empty());
  if (m.bytes[0] == '\0')
    return std::nullopt;
  return m.bytes.substr(1);
}

BinaryReader message_reader(const Message& m, const std::string& what) {
  return BinaryReader(m.bytes, "MPI message from rank " + std::to_string(m.source), what);
}

}  // namespace magex::dist
