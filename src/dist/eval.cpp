// SPDX-License-Identifier: MIT
#include "magex/dist/eval.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "magex/core/log.hpp"
#include "magex/dist/communicator.hpp"

namespace magex::dist {
namespace {

void put_optional(BinaryWriter& p, const std::optional<double>& v) {
  p.put<std::uint8_t>(v ? 1 : 0);
  p.put<double>(v.value_or(0.0));
}

std::optional<double> get_optional(BinaryReader& u) {
  const bool has = u.get<std::uint8_t>() != 0;
  const double v = u.get<double>();
  return has ? std::optional<double>(v) : std::nullopt;
}

// Rank r's share of the to-do list: positions r, r + N, r + 2N, ...
std::vector<std::size_t> share(const std::vector<std::size_t>& todo, int r, int n) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(r); i < todo.size();
       i += static_cast<std::size_t>(n)) {
    out.push_back(todo[i]);
  }
  return out;
}

class MpiTrialDispatcher final : public exp::TrialDispatcher {
 public:
  void dispatch(const exp::EvalSweep& sweep, const std::vector<std::size_t>& todo, int threads,
                const std::function<void(const exp::TrialRow&)>& record,
                std::atomic<bool>& stop) override {
    BinaryWriter p;
    std::vector<std::uint64_t> jobs(todo.begin(), todo.end());
    p.put_vector(jobs);
    gate_.open(p.bytes());
    set_interdependent(true);
    const int n = size();
    log_info("eval: " + std::to_string(todo.size()) + " trials over " + std::to_string(n) +
             " MPI ranks, " + std::to_string(threads) + " threads on rank 0");

    // Rank 0's own share runs on its pool while this (the only MPI) thread collects the rows.
    const std::vector<std::size_t> mine = share(todo, 0, n);
    std::exception_ptr local_failure;
    std::atomic<bool> local_done{false};
    std::thread local([&] {
      try {
        sweep.run_pool(mine, threads, record, stop);
      } catch (...) {
        local_failure = std::current_exception();
      }
      local_done.store(true);
    });
    std::exception_ptr record_failure;
    int finished = 0;
    bool stop_sent = false;
    std::vector<SendRequest> stops;
    while (finished < n - 1 || !local_done.load()) {
      if (auto m = try_receive()) {
        if (m->tag == tag::kRow) {
          try {
            if (!record_failure)
              record(unpack_row(m->bytes, "MPI message from rank " + std::to_string(m->source)));
          } catch (...) {
            record_failure = std::current_exception();
            stop.store(true);
          }
        } else if (m->tag == tag::kDone) {
          ++finished;
          BinaryReader u = message_reader(*m, "not a usable finish message");
          cpu_s_[static_cast<std::size_t>(m->source)] = u.get<double>();
        }
        continue;
      }
      if (stop.load() && !stop_sent) {
        for (int r = 1; r < n; ++r)
          stops.push_back(send_async(r, tag::kStop, ""));
        stop_sent = true;
      }
      std::this_thread::sleep_for(kPollInterval);
    }
    local.join();
    stops.clear();
    cpu_s_[0] = process_cpu_s();
    set_interdependent(false);
    if (local_failure)
      std::rethrow_exception(local_failure);
    if (record_failure)
      std::rethrow_exception(record_failure);
  }

  nlohmann::json describe() const override {
    return {{"mpi_ranks", size()},
            {"split", "round-robin over the unfinished jobs"},
            {"rank_cpu_s", cpu_s_}};
  }

 private:
  Gate gate_;
  std::vector<double> cpu_s_ = std::vector<double>(static_cast<std::size_t>(size()), 0.0);
};

}  // namespace

std::string pack_row(const exp::TrialRow& row) {
  BinaryWriter p;
  p.put_string(row.map);
  p.put_string(row.planner);
  p.put<std::int32_t>(row.agents);
  p.put<std::int32_t>(row.trial);
  p.put<std::uint64_t>(row.seed);
  p.put<std::int32_t>(row.start_x);
  p.put<std::int32_t>(row.start_y);
  p.put<double>(row.mean_distance);
  p.put<double>(row.makespan);
  put_optional(p, row.lower_bound);
  p.put<double>(row.coverage);
  p.put<std::int64_t>(row.decisions);
  put_optional(p, row.wall_s);
  p.put_string(row.status);
  p.put_string(row.explored_rule);
  return p.take();
}

exp::TrialRow unpack_row(const std::string& bytes, const std::string& source) {
  BinaryReader u(bytes, source, "not a usable trial row");
  exp::TrialRow row;
  row.map = u.get_string();
  row.planner = u.get_string();
  row.agents = u.get<std::int32_t>();
  row.trial = u.get<std::int32_t>();
  row.seed = u.get<std::uint64_t>();
  row.start_x = u.get<std::int32_t>();
  row.start_y = u.get<std::int32_t>();
  row.mean_distance = u.get<double>();
  row.makespan = u.get<double>();
  row.lower_bound = get_optional(u);
  row.coverage = u.get<double>();
  row.decisions = u.get<std::int64_t>();
  row.wall_s = get_optional(u);
  row.status = u.get_string();
  row.explored_rule = u.get_string();
  if (!u.at_end())
    u.fail("trailing bytes");
  return row;
}

std::unique_ptr<exp::TrialDispatcher> make_eval_dispatcher() {
  if (!is_distributed() || rank() != 0)
    return nullptr;
  return std::make_unique<MpiTrialDispatcher>();
}

void serve_eval(const exp::EvalConfig& config) {
  const auto payload = wait_for_gate();
  if (!payload)
    return;  // rank 0 stopped before handing out trials; it reports why
  set_interdependent(true);
  BinaryReader u(*payload, "MPI message from rank 0", "not a usable list of trials");
  const auto jobs = u.get_vector<std::uint64_t>(kAnyCount);
  const std::vector<std::size_t> todo(jobs.begin(), jobs.end());
  // The same sweep as rank 0's, prepared quietly (rank 0 has logged it).
  const LogLevel level = log_level();
  if (level < LogLevel::kWarning)
    set_log_level(LogLevel::kWarning);
  const exp::EvalSweep sweep(config);
  set_log_level(level);

  const std::vector<std::size_t> mine = share(todo, rank(), size());
  std::mutex mutex;
  std::deque<std::string> queue;
  std::atomic<bool> stop{false};
  std::atomic<bool> pool_done{false};
  std::exception_ptr failure;
  std::thread pool([&] {
    try {
      sweep.run_pool(
          mine, threads_per_rank(config.threads),
          [&](const exp::TrialRow& row) {
            std::string bytes = pack_row(row);
            std::lock_guard lock(mutex);
            queue.push_back(std::move(bytes));
          },
          stop);
    } catch (...) {
      failure = std::current_exception();
    }
    pool_done.store(true);
  });
  std::vector<SendRequest> pending;
  while (true) {
    const bool finished = pool_done.load();  // read first: every row is queued once it is set
    std::deque<std::string> ready;
    {
      std::lock_guard lock(mutex);
      ready.swap(queue);
    }
    for (auto& bytes : ready)
      pending.push_back(send_async(0, tag::kRow, std::move(bytes)));
    std::erase_if(pending, [](SendRequest& r) { return r.done(); });
    if (try_receive(0, tag::kStop))
      stop.store(true);
    if (finished && ready.empty())
      break;
    std::this_thread::sleep_for(kPollInterval);
  }
  pool.join();
  pending.clear();
  if (failure)
    std::rethrow_exception(failure);
  BinaryWriter done;
  done.put<double>(process_cpu_s());
  send(0, tag::kDone, done.take());
  set_interdependent(false);
}

}  // namespace magex::dist
