// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <string>

#include "magex/exp/eval_runner.hpp"
#include "magex/exp/trials_csv.hpp"

namespace magex::dist {

/// `magex eval` over MPI ranks. Rank 0 runs exp::run_eval as a single process would (reads the
/// finished rows of a resumed run, writes every file); the unfinished jobs are split round-robin
/// by their position in the to-do list (rank r runs positions r, r + N, ...), every rank runs its
/// share on its own thread pool, and the other ranks send each finished row to rank 0, which
/// appends it to trials.csv as it arrives. At the end rank 0 rewrites trials.csv in job order,
/// so the files are byte-identical to a single-process run's (with --no-wall-time).
///
/// Rank 0's dispatcher, or null when this is not a distributed run (one rank). While it lives
/// unused, the other ranks wait in serve_eval(); destroyed unused (an error on rank 0 first),
/// it releases them.
std::unique_ptr<exp::TrialDispatcher> make_eval_dispatcher();

/// A rank other than 0: waits for rank 0's to-do list, prepares the same sweep (quietly), runs
/// its share and sends the rows. Returns when done, or at once when rank 0 gave up.
void serve_eval(const exp::EvalConfig& config);

/// A row as bytes (BinaryWriter; exact: doubles are sent as they are, not as printed) and back.
/// unpack_row throws InputError naming `source` for bytes that are not one row.
std::string pack_row(const exp::TrialRow& row);
exp::TrialRow unpack_row(const std::string& bytes, const std::string& source = "MPI message");

}  // namespace magex::dist
