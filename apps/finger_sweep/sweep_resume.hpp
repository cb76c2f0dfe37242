// SPDX-License-Identifier: BSD-3-Clause
// How a sweep starts, from --resume and what is on the disk: afresh with a
// new journal, from the journal of an interrupted sweep, or not at all when
// the sweep is already complete.
#pragma once

#include <string>
#include <vector>

#include "sweep_journal.hpp"
#include "sweep_options.hpp"

namespace finger_sweep {

struct SweepStart {
  bool nothing_to_do = false;       ///< --resume of a complete sweep
  std::vector<JournalRecord> done;  ///< the runs the journal already holds
};

/// Opens `journal` for the sweep whose journal header is `header` (identity
/// and shard field) and which computes `span`:
/// - --resume with a journal: continues it (JournalWriter::resume) and
///   removes the temporary files the killed sweep left;
/// - --resume, no journal, --out present: the sweep is complete; --out is
///   checked to be this sweep's file (a shard file by its provenance line,
///   a one-machine file by its header, its row count and its first row's
///   run and run_seed) and nothing is done (a note on stderr);
/// - otherwise a new journal (an existing one is refused, so that the
///   runs it holds are not lost; --resume without a journal says so on
///   stderr).
/// Throws UsageError.
SweepStart startSweep(const SweepOptions& options, const std::string& header, RunSpan span,
                      JournalWriter& journal);

}  // namespace finger_sweep
