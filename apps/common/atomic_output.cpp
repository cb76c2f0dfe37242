// SPDX-License-Identifier: BSD-3-Clause
#include "atomic_output.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstring>
#include <filesystem>

namespace fingersmc::cli {
namespace {

namespace fs = std::filesystem;

// The live temporary file, for the signal handler: a fixed buffer, since a
// handler may call neither malloc nor anything that locks.
char g_temp_path[4096];
volatile std::sig_atomic_t g_temp_live = 0;

// Removes the temporary file, then ends the process by the same signal
// (the caller sees how it ended).
extern "C" void removeTemporaryAndDie(int sig) {
  if (g_temp_live) ::unlink(g_temp_path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Holds SIGINT and SIGTERM back while the temporary file is created and
// its name handed to the handler: a signal in between would end the
// process by default and leave the file behind. One that arrives meanwhile
// is delivered when the guard goes, to the handler.
class TerminationSignalsHeld {
 public:
  TerminationSignalsHeld() noexcept {
    sigset_t held;
    sigemptyset(&held);
    sigaddset(&held, SIGINT);
    sigaddset(&held, SIGTERM);
    ::pthread_sigmask(SIG_BLOCK, &held, &previous_);
  }
  ~TerminationSignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  TerminationSignalsHeld(const TerminationSignalsHeld&) = delete;
  TerminationSignalsHeld& operator=(const TerminationSignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

// Text is gathered in memory and handed to the file in large pieces.
constexpr std::size_t kFlushBytes = 1u << 20;

/// The destination's folder, refused when it cannot hold the file.
fs::path checkedFolder(const std::string& destination, const std::string& flag) {
  std::error_code ec;
  if (destination.empty()) throw OutputPathError(flag + ": expected a file name (got an empty value)");
  const fs::path path(destination);
  if (fs::is_directory(path, ec))
    throw OutputPathError(flag + ": " + inQuotes(destination) + " is a directory");
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
    // Renaming onto /dev/null or a FIFO would replace it: refuse.
    throw OutputPathError(flag + ": " + inQuotes(destination) + " exists and is not a regular file");
  }
  fs::path folder = path.parent_path();
  if (folder.empty()) folder = ".";
  if (!fs::exists(folder, ec))
    throw OutputPathError(flag + ": folder " + inQuotes(folder.string()) + " does not exist");
  if (!fs::is_directory(folder, ec))
    throw OutputPathError(flag + ": " + inQuotes(folder.string()) + " is not a folder");
  return folder;
}

}  // namespace

AtomicOutput::AtomicOutput(const std::string& destination, const std::string& flag)
    : destination_(destination) {
  buffer_.reserve(kFlushBytes + 4096);
  if (destination == kStandardOutput) {
    to_stdout_ = true;
    file_ = stdout;
    return;
  }
  const fs::path folder = checkedFolder(destination, flag);
  const TerminationSignalsHeld held;
  const std::string base =
      (folder / ("." + fs::path(destination).filename().string() + "." + std::to_string(::getpid())))
          .string();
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
    std::signal(SIGINT, removeTemporaryAndDie);
    std::signal(SIGTERM, removeTemporaryAndDie);
  }
}

AtomicOutput::~AtomicOutput() {
  if (!done_) discard();
}

void AtomicOutput::write(std::string_view text) {
  buffer_.append(text.data(), text.size());
  if (buffer_.size() >= kFlushBytes) flushBuffer();
}

void AtomicOutput::flushBuffer() {
  const std::string& name = to_stdout_ ? std::string("standard output") : inQuotes(temp_);
  if (file_ == nullptr)
    throw OutputWriteError("cannot write " + inQuotes(destination_) + ": the writer is closed");
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    const int e = errno;
    throw OutputWriteError("cannot write " + name + ": " + std::strerror(e));
  }
  buffer_.clear();
}

void AtomicOutput::commit() {
  flushBuffer();
  std::FILE* f = file_;
  file_ = nullptr;
  if (to_stdout_) {
    done_ = true;
    if (std::fflush(f) != 0) {
      const int e = errno;
      throw OutputWriteError(std::string("cannot write standard output: ") + std::strerror(e));
    }
    return;
  }
  // fsync before the rename: after a crash the destination holds either
  // the earlier file or the whole new one, never a truncated one.
  const std::string temp = temp_;
  const bool synced = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int sync_errno = errno;
  if (std::fclose(f) != 0 || !synced) {
    const int e = synced ? errno : sync_errno;
    discard();
    throw OutputWriteError("cannot write " + inQuotes(temp) + ": " + std::strerror(e));
  }
  if (std::rename(temp.c_str(), destination_.c_str()) != 0) {
    const int e = errno;
    discard();
    throw OutputWriteError("cannot rename the output onto " + inQuotes(destination_) + ": " +
                           std::strerror(e));
  }
  g_temp_live = 0;
  temp_.clear();
  done_ = true;
  // The folder too, so that the new name is on the disk before anything it
  // replaces is removed. Best effort: a folder that cannot be opened or
  // synced (some network file systems) still has the file.
  fs::path folder = fs::path(destination_).parent_path();
  if (folder.empty()) folder = ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void AtomicOutput::removeStale(const std::string& destination) {
  const fs::path p(destination);
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = "." + p.filename().string() + ".";
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0 || name.size() < prefix.size() + 4 ||
        name.compare(name.size() - 4, 4, ".tmp") != 0) {
      continue;
    }
    // ".<name>.<pid>.<n>.tmp": the pid, then the process's check.
    const std::string tail = name.substr(prefix.size());
    long pid = 0;
    const auto r = std::from_chars(tail.data(), tail.data() + tail.size(), pid);
    if (r.ec != std::errc() || *r.ptr != '.' || pid <= 0 || pid == ::getpid()) continue;
    // kill(pid, 0) fails with ESRCH when no such process runs.
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

void AtomicOutput::discard() noexcept {
  if (to_stdout_) {
    file_ = nullptr;
    done_ = true;
    return;
  }
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_.empty()) ::unlink(temp_.c_str());
  g_temp_live = 0;
  temp_.clear();
  done_ = true;
}

}  // namespace fingersmc::cli
