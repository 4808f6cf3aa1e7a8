// SPDX-License-Identifier: MIT
#include "magex/exp/episode_io.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "magex/core/check.hpp"
#include "magex/core/files.hpp"
#include "magex/core/rng.hpp"

namespace magex::exp {

std::uint64_t trial_seed(const std::string& map_name, std::uint64_t seed, int trial) {
  return mix_seed(seed, {hash_string(map_name), static_cast<std::uint64_t>(trial)});
}

Cell trial_start(const map::GridMap& map, const std::string& map_name, std::uint64_t seed,
                 int trial) {
  const auto free = map.free_cells();
  MAGEX_CHECK(!free.empty());
  // A stream of its own (id 1) so that start choice and planner randomness never interfere.
  Rng rng(mix_seed(trial_seed(map_name, seed, trial), {1}));
  return free[rng.uniform_index(free.size())];
}

void write_trace_csv(const std::filesystem::path& path, std::span<const sim::TraceEntry> trace) {
  std::vector<sim::TraceEntry> sorted(trace.begin(), trace.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const sim::TraceEntry& a, const sim::TraceEntry& b) {
                     return a.agent < b.agent || (a.agent == b.agent && a.t < b.t);
                   });
  std::string out = "agent,t,x,y\n";
  char line[96];
  for (const auto& e : sorted) {
    std::snprintf(line, sizeof(line), "%d,%.6f,%d,%d\n", e.agent, e.t, e.cell.x, e.cell.y);
    out += line;
  }
  write_file_atomic(path, out);
}

}  // namespace magex::exp
