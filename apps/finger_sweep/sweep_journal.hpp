// SPDX-License-Identifier: BSD-3-Clause
// The journal of a sweep (OUT.journal): finished runs appended as they end,
// so that an interrupted sweep (Ctrl-C, SIGTERM, a reboot, the OOM killer)
// loses only the runs under way. Text lines, one record each:
//
//   LEN CRC BODY\n     LEN: bytes of BODY (decimal), CRC: CRC-32 of BODY
//                      (8 hex digits, zlib's), BODY: no newline
//   H finger_sweep-journal-1 IDENTITY SHARD    the first record
//   R RUN ROW                                  one per finished run, in the
//                                              order they end; ROW is the CSV
//                                              row text, so the final file
//                                              is rebuilt byte for byte
//
// A record is written by one write() call and the file is fdatasync'd
// about once a second, so a power cut loses at most the last second and a
// SIGKILL at most a record being written. Reading checks every record: a
// torn or damaged tail (no valid record after it) is dropped, damage before
// a valid record means the file was altered and is refused.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "sweep_shard.hpp"

namespace finger_sweep {

/// OUT.journal.
std::string journalPath(const std::string& out_path);

/// One finished run as journaled.
struct JournalRecord {
  long run = 0;
  std::string row;  ///< the CSV row, no newline
};

/// A journal's bytes, checked record by record.
struct JournalScan {
  bool header_ok = false;  ///< the first record is a valid header
  std::string header;      ///< its IDENTITY SHARD text
  std::vector<JournalRecord> records;
  std::size_t valid_bytes = 0;  ///< length of the valid prefix
  long dropped = 0;             ///< damaged lines at the end, dropped
  long dropped_line = 0;        ///< line number of the first of them
  std::string problem;          ///< what is wrong with that line
};

/// Checks a journal's bytes. Throws UsageError "PATH:LINE: ..." when a
/// damaged line has a valid record after it.
JournalScan scanJournal(const std::string& bytes, const std::string& path);

/// The line of one record (with its newline).
std::string journalLine(const std::string& body);

/// A journal open for appending; thread safe. The file is locked (flock)
/// while open, so that two sweeps never write one journal.
class JournalWriter {
 public:
  JournalWriter() = default;
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Creates the journal with its header (synced). Throws UsageError when
  /// it exists (an interrupted sweep: --resume continues it) or cannot be
  /// created.
  void create(const std::string& path, const std::string& header);
  /// Opens an existing journal for --resume: checks its header against
  /// `header` and every record, truncates a damaged tail (with a note on
  /// stderr) and returns the records. Throws UsageError for another sweep's
  /// journal, damage before the last record, or a run outside `span` or
  /// journaled twice.
  std::vector<JournalRecord> resume(const std::string& path, const std::string& header, RunSpan span);

  /// Appends one run (one write() call; synced when the last sync is a
  /// second old). False when writing failed (errorText() says why).
  bool append(long run, const std::string& row);
  /// Writes everything to the disk now (fdatasync). False on failure.
  bool sync();
  /// Syncs and closes, keeping the file.
  void close();
  /// Closes and deletes the file (the sweep's file is written).
  void remove();

  long records() const;  ///< records in the file: read back and appended
  const std::string& path() const noexcept { return path_; }
  std::string errorText() const;

 private:
  void lockOrThrow();
  bool writeAll(const std::string& line);

  std::string path_;
  int fd_ = -1;
  mutable std::mutex mutex_;
  long records_ = 0;
  int errno_ = 0;
  std::chrono::steady_clock::time_point last_sync_{};
};

}  // namespace finger_sweep
