// SPDX-License-Identifier: BSD-3-Clause
// The sweep's summary CSV (issue 5): the header, one row per run with
// numbers in shortest round-trip form (std::to_chars, the same text on
// every platform), and a file that appears only when complete.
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
  /// creates the temporary file. Throws UsageError naming --out.
  void open(const std::string& path);
  /// Writes the whole text, flushes, closes and renames onto the
  /// destination. Throws std::runtime_error when writing fails (the
  /// temporary file is removed).
  void commit(const std::string& text);

 private:
  std::string path_;
  std::string temp_path_;
  std::FILE* file_ = nullptr;
};

}  // namespace finger_sweep
