// SPDX-License-Identifier: BSD-3-Clause
// The one output writer of both command lines: text streamed to a
// temporary file in the destination's folder, made durable (fsync) and
// renamed onto the destination by commit(). Until then the destination is
// untouched; a failed run, a destroyed writer and SIGINT/SIGTERM remove the
// temporary file, so no partial file appears and an earlier one is kept.
// The destination "-" is standard output (to pipe a trace): no temporary
// file then, and a failure midway leaves what was already written.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

#include "usage_error.hpp"

namespace fingersmc::cli {

/// The destination cannot be used (a directory, a missing folder, no
/// permission): bad input, exit status 2.
class OutputPathError : public UsageError {
 public:
  using UsageError::UsageError;
};

/// Writing failed midway (disk full, I/O error): exit status 1.
class OutputWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicOutput {
 public:
  /// The destination that stands for standard output.
  static constexpr const char* kStandardOutput = "-";

  /// Checks the destination and creates `<folder>/.<name>.<pid>.<n>.tmp`;
  /// throws OutputPathError naming `flag` (e.g. "--out") when the
  /// destination is a directory or not a regular file, or its folder is
  /// missing or not writable. Installs the SIGINT/SIGTERM cleanup.
  AtomicOutput(const std::string& destination, const std::string& flag);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  /// Appends text (buffered). Throws OutputWriteError.
  void write(std::string_view text);
  /// Flushes, syncs, closes and renames onto the destination (or flushes
  /// standard output). Throws OutputWriteError; the temporary file is then
  /// removed.
  void commit();
  /// Removes the temporary file without touching the destination.
  void discard() noexcept;

  /// Removes the temporary files of `destination` that killed processes
  /// left behind (SIGKILL, a power cut): those whose process no longer runs.
  static void removeStale(const std::string& destination);

  bool toStandardOutput() const noexcept { return to_stdout_; }
  const std::string& destination() const noexcept { return destination_; }
  /// Empty for standard output and after commit() or discard().
  const std::string& temporaryPath() const noexcept { return temp_; }

 private:
  void flushBuffer();

  std::string destination_;
  std::string temp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool to_stdout_ = false;
  bool done_ = false;
};

}  // namespace fingersmc::cli
