// SPDX-License-Identifier: BSD-3-Clause
#include "trace_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstring>
#include <filesystem>

namespace finger_sim {
namespace {

namespace fs = std::filesystem;

// The live temporary file, for the signal handler: a fixed buffer, since a
// handler may call neither malloc nor anything that locks.
char g_temp_path[4096];
volatile std::sig_atomic_t g_temp_live = 0;

extern "C" void removeTemporaryAndDie(int sig) {
  if (g_temp_live) ::unlink(g_temp_path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

// Rows are gathered in memory and handed to write(2) in large pieces.
constexpr std::size_t kFlushBytes = 1u << 20;

}  // namespace

char* formatShortest(char* out, double x) noexcept {
  // 32 chars hold any shortest double ("-2.2250738585072014e-308" is 24).
  return std::to_chars(out, out + 32, x).ptr;
}

void installInterruptCleanup() noexcept {
  std::signal(SIGINT, removeTemporaryAndDie);
  std::signal(SIGTERM, removeTemporaryAndDie);
}

TraceWriter::TraceWriter(const std::string& target, const std::string& flag) : target_(target) {
  std::error_code ec;
  if (target.empty()) throw OutputPathError(flag + ": expected a file name (got an empty value)");
  const fs::path path(target);
  if (fs::is_directory(path, ec)) throw OutputPathError(flag + ": " + inQuotes(target) + " is a directory");
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
    // Renaming onto /dev/null or a FIFO would replace it: refuse.
    throw OutputPathError(flag + ": " + inQuotes(target) + " exists and is not a regular file");
  }
  fs::path folder = path.parent_path();
  if (folder.empty()) folder = ".";
  if (!fs::exists(folder, ec)) {
    throw OutputPathError(flag + ": folder " + inQuotes(folder.string()) + " does not exist");
  }
  if (!fs::is_directory(folder, ec)) {
    throw OutputPathError(flag + ": " + inQuotes(folder.string()) + " is not a folder");
  }
  const std::string base =
      (folder / ("." + path.filename().string() + "." + std::to_string(::getpid()))).string();
  int fd = -1;
  for (int n = 0; n < 100 && fd < 0; ++n) {
    temp_ = base + "." + std::to_string(n) + ".tmp";
    fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) {
      const int e = errno;
      temp_.clear();
      throw OutputPathError(flag + ": cannot write in folder " + inQuotes(folder.string()) + ": " +
                            std::strerror(e));
    }
  }
  if (fd < 0) {
    temp_.clear();
    throw OutputPathError(flag + ": cannot create a temporary file in " + inQuotes(folder.string()));
  }
  file_ = ::fdopen(fd, "wb");
  if (file_ == nullptr) {
    ::close(fd);
    ::unlink(temp_.c_str());
    temp_.clear();
    throw OutputWriteError(flag + ": cannot open a stream on the temporary file");
  }
  if (temp_.size() < sizeof g_temp_path) {
    std::memcpy(g_temp_path, temp_.c_str(), temp_.size() + 1);
    g_temp_live = 1;
  }
  buffer_.reserve(kFlushBytes + 4096);
  buffer_ += kTraceHeader;
  buffer_ += '\n';
}

TraceWriter::~TraceWriter() {
  if (!committed_) discard();
}

void TraceWriter::write(const TraceRow& row) {
  char line[kTraceColumns * 33];
  char* p = line;
  for (int i = 0; i < kTraceColumns; ++i) {
    if (i > 0) *p++ = ',';
    p = formatShortest(p, row[static_cast<std::size_t>(i)]);
  }
  *p++ = '\n';
  buffer_.append(line, p);
  ++rows_;
  if (buffer_.size() >= kFlushBytes) flushBuffer();
}

void TraceWriter::flushBuffer() {
  if (file_ == nullptr)
    throw OutputWriteError("cannot write " + inQuotes(target_) + ": the writer is closed");
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    const int e = errno;
    throw OutputWriteError("cannot write " + inQuotes(temp_) + ": " + std::strerror(e));
  }
  buffer_.clear();
}

void TraceWriter::commit() {
  flushBuffer();
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    const int e = errno;
    discard();
    throw OutputWriteError("cannot write " + inQuotes(temp_) + ": " + std::strerror(e));
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    discard();
    throw OutputWriteError("cannot rename the trace onto " + inQuotes(target_) + ": " + std::strerror(e));
  }
  g_temp_live = 0;
  committed_ = true;
}

void TraceWriter::discard() noexcept {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_.empty()) ::unlink(temp_.c_str());
  g_temp_live = 0;
}

}  // namespace finger_sim
