// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "magex/core/cell.hpp"
#include "magex/map/grid_map.hpp"
#include "magex/sim/episode.hpp"

namespace magex::exp {

/// The start cell of a trial: a uniformly drawn free cell, derived from the root seed, the map
/// name and the trial number only, so every planner gets the same starts.
Cell trial_start(const map::GridMap& map, const std::string& map_name, std::uint64_t seed,
                 int trial);

/// The seed of a trial's own random stream (planners that draw use it).
std::uint64_t trial_seed(const std::string& map_name, std::uint64_t seed, int trial);

/// Writes trace.csv (`agent,t,x,y`, FORMATS.md): every cell each agent entered, agents in index
/// order, each in time order, t = 0 at the start cell. Atomic.
void write_trace_csv(const std::filesystem::path& path, std::span<const sim::TraceEntry> trace);

}  // namespace magex::exp
