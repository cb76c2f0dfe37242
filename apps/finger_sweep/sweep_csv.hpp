// SPDX-License-Identifier: BSD-3-Clause
// The sweep's summary CSV: the header, one row per run with numbers in
// shortest round-trip form (std::to_chars, the same text on every
// platform, so that a file can be compared byte for byte and rebuilt from
// journaled rows), and a file that appears only when complete.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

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

/// A file written to a temporary name next to its destination and renamed
/// there by commit(): a failed or interrupted sweep leaves no partial file
/// and keeps an earlier one. The temporary file is created by open(), before
/// the sweep runs, so that an unwritable destination is found at once.
class AtomicOutputFile {
 public:
  AtomicOutputFile() = default;
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  /// Checks the destination (not a directory, its folder exists) and
  /// creates the temporary file. Throws UsageError naming `what` (the flag
  /// or argument that gave the path).
  void open(const std::string& path, const std::string& what = "--out");
  /// Writes text to the temporary file. Throws std::runtime_error when
  /// writing fails (the temporary file is removed).
  void append(const std::string& text);
  /// Appends the text, flushes, syncs, closes and renames onto the
  /// destination, then syncs the folder, so that the new name is on the
  /// disk before anything it replaces (a journal) is removed. Throws
  /// std::runtime_error when writing fails (the temporary file is removed).
  void commit(const std::string& text = {});

  /// Removes the temporary files of `path` that killed sweeps left behind
  /// (SIGKILL, a power cut): those whose process no longer runs.
  static void removeStale(const std::string& path);

 private:
  std::string path_;
  std::string temp_path_;
  std::FILE* file_ = nullptr;
};

}  // namespace finger_sweep
