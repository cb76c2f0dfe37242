// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "cli_text.hpp"
#include "crc32.hpp"
#include "sweep_identity.hpp"
#include "sweep_options.hpp"

namespace finger_sweep {
namespace {

constexpr const char* kMagic = "H finger_sweep-journal-1 ";
/// How often appended records reach the disk: a power cut loses at most
/// this much work, and one fdatasync a second costs nothing next to runs.
constexpr std::chrono::seconds kSyncInterval{1};

bool isHex(char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); }

/// The BODY of one line, or false with the reason.
bool unframe(const std::string& line, bool complete, std::string& body, std::string& problem) {
  if (!complete) {
    problem = "torn record (the file ends inside it)";
    return false;
  }
  const std::size_t sp = line.find(' ');
  std::size_t len = 0;
  const auto r = std::from_chars(line.data(), line.data() + (sp == std::string::npos ? 0 : sp), len);
  if (sp == std::string::npos || sp == 0 || sp > 9 || r.ec != std::errc() || r.ptr != line.data() + sp ||
      line.size() < sp + 10 || line[sp + 9] != ' ') {
    problem = "not a record (expected LEN CRC BODY)";
    return false;
  }
  for (std::size_t i = sp + 1; i < sp + 9; ++i) {
    if (!isHex(line[i])) {
      problem = "not a record (the CRC-32 is not 8 hex digits)";
      return false;
    }
  }
  body = line.substr(sp + 10);
  if (body.size() != len) {
    problem =
        "the record holds " + std::to_string(body.size()) + " bytes, its length says " + std::to_string(len);
    return false;
  }
  if (crc32Hex(crc32(body)) != line.substr(sp + 1, 8)) {
    problem = "CRC-32 mismatch (the record was altered)";
    return false;
  }
  return true;
}

/// A run record's body "R RUN ROW" whose ROW starts with RUN.
bool parseRun(const std::string& body, JournalRecord& rec) {
  if (body.size() < 4 || body[0] != 'R' || body[1] != ' ') return false;
  const std::size_t sp = body.find(' ', 2);
  if (sp == std::string::npos) return false;
  const auto r = std::from_chars(body.data() + 2, body.data() + sp, rec.run);
  if (r.ec != std::errc() || r.ptr != body.data() + sp || rec.run < 0) return false;
  rec.row = body.substr(sp + 1);
  const std::string prefix = body.substr(2, sp - 2) + ",";
  return rec.row.compare(0, prefix.size(), prefix) == 0;
}

[[noreturn]] void failErrno(const std::string& what, int err) {
  throw std::runtime_error(what + ": " + std::strerror(err));
}

}  // namespace

std::string journalPath(const std::string& out_path) { return out_path + ".journal"; }

std::string journalLine(const std::string& body) {
  return std::to_string(body.size()) + " " + crc32Hex(crc32(body)) + " " + body + "\n";
}

JournalScan scanJournal(const std::string& bytes, const std::string& path) {
  JournalScan scan;
  long line_no = 0;
  std::size_t pos = 0;
  long first_bad = 0;
  std::size_t bad_at = 0;
  while (pos < bytes.size()) {
    ++line_no;
    const std::size_t nl = bytes.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::size_t end = complete ? nl : bytes.size();
    const std::string line = bytes.substr(pos, end - pos);
    std::string body, problem;
    bool ok = unframe(line, complete, body, problem);
    JournalRecord rec;
    if (ok && line_no == 1) {
      ok = body.compare(0, std::strlen(kMagic), kMagic) == 0;
      if (ok) scan.header = body.substr(std::strlen(kMagic));
      if (!ok) problem = "not the header of a finger_sweep journal";
    } else if (ok) {
      ok = parseRun(body, rec);
      if (!ok) problem = "not a run record";
    }
    if (first_bad == 0 && !ok) {
      first_bad = line_no;
      bad_at = pos;
      scan.problem = problem;
    } else if (first_bad != 0 && ok) {
      throw UsageError(path + ":" + std::to_string(first_bad) + ": damaged record (" + scan.problem +
                       ") before the valid record at line " + std::to_string(line_no) +
                       ": the journal was altered; remove it to start the sweep afresh");
    } else if (ok) {
      if (line_no == 1) scan.header_ok = true;
      if (line_no > 1) scan.records.push_back(std::move(rec));
      scan.valid_bytes = complete ? nl + 1 : bytes.size();
    }
    pos = complete ? nl + 1 : bytes.size();
  }
  if (first_bad != 0) {
    scan.dropped = line_no - first_bad + 1;
    scan.dropped_line = first_bad;
    scan.valid_bytes = bad_at;
  }
  return scan;
}

JournalWriter::~JournalWriter() { close(); }

void JournalWriter::lockOrThrow() {
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw UsageError(path_ + ": in use by another finger_sweep (one sweep per journal)");
    failErrno("cannot lock '" + path_ + "'", err);
  }
}

void JournalWriter::create(const std::string& path, const std::string& header) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EEXIST) {
      throw UsageError(path +
                       " exists (the journal of an interrupted sweep): continue it with --resume and "
                       "the same flags, or remove it to start afresh");
    }
    throw UsageError("--out: cannot create the journal '" + path + "': " + std::strerror(err));
  }
  lockOrThrow();
  if (!writeAll(journalLine(kMagic + header)) || ::fdatasync(fd_) != 0) {
    const int err = errno_ != 0 ? errno_ : errno;
    ::close(fd_);
    fd_ = -1;
    ::unlink(path.c_str());
    failErrno("cannot write the journal '" + path + "'", err);
  }
  last_sync_ = std::chrono::steady_clock::now();
}

std::vector<JournalRecord> JournalWriter::resume(const std::string& path, const std::string& header,
                                                 RunSpan span) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) failErrno("cannot open the journal '" + path + "'", errno);
  lockOrThrow();
  std::string bytes;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) failErrno("cannot read the journal '" + path + "'", errno);
    if (n == 0) break;
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  JournalScan scan = scanJournal(bytes, path);
  if (scan.header_ok) {
    const std::string diff = identityDifference(scan.header, header, "in the journal", "here");
    if (!diff.empty()) throw UsageError("--resume: " + path + " is the journal of another sweep: " + diff);
  }
  if (scan.dropped > 0) {
    const std::string what =
        !scan.header_ok     ? "a damaged header (" + scan.problem + "): starting the sweep afresh"
        : scan.dropped == 1 ? "dropped a damaged last record (" + scan.problem + "); its run is run again"
                            : "dropped " + std::to_string(scan.dropped) + " damaged records at the end (" +
                                  scan.problem + "); their runs are run again";
    std::fprintf(stderr, "finger_sweep: %s:%ld: %s\n", path.c_str(), scan.dropped_line,
                 fingersmc::cli::printableLine(what).c_str());
    if (::ftruncate(fd_, static_cast<off_t>(scan.valid_bytes)) != 0)
      failErrno("cannot truncate '" + path + "'", errno);
  }
  if (!scan.header_ok && !writeAll(journalLine(kMagic + header)))
    failErrno("cannot write '" + path + "'", errno_);
  if (::fdatasync(fd_) != 0) failErrno("cannot sync '" + path + "'", errno);
  last_sync_ = std::chrono::steady_clock::now();
  std::vector<bool> seen(static_cast<std::size_t>(span.count), false);
  for (std::size_t k = 0; k < scan.records.size(); ++k) {
    const long run = scan.records[k].run;
    const std::string at = path + ":" + std::to_string(k + 2) + ": run " + std::to_string(run);
    if (run < span.first || run >= span.end()) {
      throw UsageError(at + " is outside this sweep's runs " + std::to_string(span.first) + ".." +
                       std::to_string(span.end() - 1));
    }
    const auto i = static_cast<std::size_t>(run - span.first);
    if (seen[i]) throw UsageError(at + " is journaled twice");
    seen[i] = true;
  }
  records_ = static_cast<long>(scan.records.size());
  return std::move(scan.records);
}

bool JournalWriter::writeAll(const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      errno_ = n < 0 ? errno : EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool JournalWriter::append(long run, const std::string& row) {
  const std::string line = journalLine("R " + std::to_string(run) + " " + row);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0 || !writeAll(line)) return false;
  ++records_;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sync_ >= kSyncInterval) {
    last_sync_ = now;
    if (::fdatasync(fd_) != 0) {
      errno_ = errno;
      return false;
    }
  }
  return true;
}

bool JournalWriter::sync() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0 && ::fdatasync(fd_) != 0) {
    errno_ = errno;
    return false;
  }
  return true;
}

void JournalWriter::close() {
  if (fd_ < 0) return;
  sync();
  ::close(fd_);
  fd_ = -1;
}

void JournalWriter::remove() {
  close();
  if (!path_.empty()) ::unlink(path_.c_str());
}

long JournalWriter::records() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return records_;
}

std::string JournalWriter::errorText() const { return std::strerror(errno_); }

}  // namespace finger_sweep
