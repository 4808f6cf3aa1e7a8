// SPDX-License-Identifier: MIT
#include "test_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <utility>

namespace magex::testing {

std::optional<std::filesystem::path> shared_maps_dir() {
  const std::filesystem::path dir = std::filesystem::path(MAGEX_SHARED_DIR) / "maps";
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return dir;
  return std::nullopt;
}

std::filesystem::path make_temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("magex-test-" + tag + "-" + std::to_string(::getpid()) + "-" +
                    std::to_string(counter.fetch_add(1)));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

int run_command(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer{};
  std::string captured;
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
    captured += buffer.data();
  }
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = captured;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return -1;
}

std::string cli_path() { return MAGEX_CLI; }

CliOutcome run_cli(const std::string& args) {
  CliOutcome o;
  o.code = run_command(cli_path() + " " + args, &o.output);
  return o;
}

CliStreams run_cli_streams(const std::string& args) {
  const auto dir = make_temp_dir("stderr");
  const auto err_path = dir / "stderr.txt";
  CliStreams o;
  const std::string full = cli_path() + " " + args + " 2>" + err_path.string();
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) {
    o.code = -1;
    return o;
  }
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
    o.out += buffer.data();
  }
  const int status = ::pclose(pipe);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  // The shell reports a signal-ended child as 128 + signal.
  if (o.code > 128) o.code = -1;
  std::ifstream in(err_path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  o.err = text.str();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return o;
}

int spawn_cli(const std::string& args) {
  const std::string command = "exec " + cli_path() + " " + args;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null_fd = ::open("/dev/null", O_RDWR);
    if (null_fd >= 0) {
      ::dup2(null_fd, 1);
      ::dup2(null_fd, 2);
    }
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return static_cast<int>(pid);
}

int wait_cli(int pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1000;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1000;
}

bool kill_cli(int pid) {
  ::kill(pid, SIGKILL);
  return wait_cli(pid) == -SIGKILL;
}

bool is_running(int pid) {
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) {
    return false;
  }
  return info.si_pid == 0;
}

std::vector<double> distances_from(const map::GridMap& m, Cell from) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> d(m.size(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[m.index(from)] = 0.0;
  open.push({0.0, m.index(from)});
  while (!open.empty()) {
    const auto [dist, i] = open.top();
    open.pop();
    if (dist > d[i])
      continue;
    const Cell c = m.cell(i);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if ((dx == 0 && dy == 0) || !m.in_bounds(n) || !m.is_free(n))
          continue;
        if (dx != 0 && dy != 0 &&
            (!m.is_free(Cell{c.x + dx, c.y}) || !m.is_free(Cell{c.x, c.y + dy})))
          continue;
        const double nd = dist + (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
        if (nd < d[m.index(n)]) {
          d[m.index(n)] = nd;
          open.push({nd, m.index(n)});
        }
      }
    }
  }
  return d;
}

}  // namespace magex::testing
