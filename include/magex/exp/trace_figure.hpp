// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "magex/core/cell.hpp"
#include "magex/exp/trial.hpp"
#include "magex/plan/planner.hpp"
#include "magex/sim/episode.hpp"
#include "magex/sim/sim_config.hpp"

namespace magex::exp {

/// The paper's Figure 4: runs each planner with `agents` agents from `start` on the prepared map,
/// writes each trace to trace_path(planner), calls on_episode(planner, result, rule) as each
/// finishes (rule: the explored rule the planner acted under, TrialOutcome::explored_rule),
/// and renders one panel per planner ("<planner>: <distance> per agent") into `png`; wide maps
/// get one panel a row, others two. Returns the episodes in planner order.
std::vector<sim::EpisodeResult> render_trace_figure(
    const PreparedMap& prepared, const std::vector<std::string>& planners,
    const plan::PlannerConfig& planner_config, const sim::SimConfig& sim_config, Cell start,
    int agents, std::uint64_t trial_seed, const std::filesystem::path& png,
    const std::function<std::filesystem::path(const std::string&)>& trace_path,
    const std::function<void(const std::string&, const sim::EpisodeResult&, plan::ExploredRule)>&
        on_episode = {});

}  // namespace magex::exp
