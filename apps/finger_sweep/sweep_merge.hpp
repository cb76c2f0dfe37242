// SPDX-License-Identifier: BSD-3-Clause
// finger_sweep merge OUT SHARD...: joins the files of --shard K/N runs of
// one sweep into the file one machine writes, byte for byte, after checking
// that every file is whole (its CRC-32), of the same sweep (its identity)
// and that together they tile the sweep's runs (no overlap, no gap).
#pragma once

namespace finger_sweep {

/// Runs the subcommand; argv[0] is "merge". Returns the exit status (0, or
/// 0 after --help); throws UsageError for bad input (exit 2) and
/// std::runtime_error when writing fails (exit 1).
int runMerge(int argc, const char* const* argv);

}  // namespace finger_sweep
