// SPDX-License-Identifier: BSD-3-Clause
// The sweep's summary CSV: the header, one row per run with numbers in
// shortest round-trip form (std::to_chars, the same text on every
// platform, so that a file can be compared byte for byte and rebuilt from
// journaled rows), and a file that appears only when complete.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "atomic_output.hpp"
#include "sweep_runner.hpp"

namespace finger_sweep {

/// The header row (no newline); the columns are listed in --help.
std::string csvHeader();

/// One run as a CSV row (no newline).
std::string csvRow(const SweepRow& row, const fingersmc::sim::ControllerOptions& controller);

/// What the summary on stdout needs of a row.
struct RowDigest {
  bool ok = false;             ///< status "ok"
  bool within_bounds = false;  ///< the within_bounds column
  fingersmc::JointVector<double> max_error_deg = fingersmc::JointVector<double>::Zero();
};

/// Reads the digest back from a row of csvRow() (journaled rows are text):
/// the numbers round-trip exactly. False when the row has too few fields.
bool digestCsvRow(const std::string& row, RowDigest& out);

/// The sweep's files (the CSV, a merged file) through the one atomic writer
/// of both programs (apps/common/atomic_output.hpp): a temporary file next
/// to the destination, synced and renamed by commit(), so that a failed or
/// interrupted sweep leaves no partial file and keeps an earlier one; "-"
/// is standard output. The temporary file is created by open(), before the
/// sweep runs, so that an unwritable destination is found at once.
class AtomicOutputFile {
 public:
  /// Checks the destination and creates the temporary file. Throws
  /// UsageError (OutputPathError) naming `what` (the flag or argument that
  /// gave the path).
  void open(const std::string& path, const std::string& what = "--out") { out_.emplace(path, what); }
  /// Writes text (buffered). Throws OutputWriteError.
  void append(const std::string& text) { out_->write(text); }
  /// Appends the text, then syncs and renames onto the destination and
  /// syncs its folder, so that the new name is on the disk before anything
  /// it replaces (a journal) is removed. Throws OutputWriteError (the
  /// temporary file is then removed).
  void commit(const std::string& text = {}) {
    out_->write(text);
    out_->commit();
  }
  bool toStandardOutput() const noexcept { return out_ && out_->toStandardOutput(); }

  /// Removes the temporary files of `path` that killed sweeps left behind
  /// (SIGKILL, a power cut): those whose process no longer runs.
  static void removeStale(const std::string& path) { fingersmc::cli::AtomicOutput::removeStale(path); }

 private:
  std::optional<fingersmc::cli::AtomicOutput> out_;
};

}  // namespace finger_sweep
