// SPDX-License-Identifier: BSD-3-Clause
#include "fingersmc/pil/qemu_target.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "fd_io.hpp"
#include "fingersmc/pil/pil_error.hpp"

namespace fingersmc::pil {

namespace {

/// The program's path: as given when it names a path, else the first
/// executable of that name on PATH; empty when there is none.
std::string findProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : std::string();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "stopped";
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

QemuTarget::QemuTarget(const QemuOptions& options) : options_(options) {
  if (::access(options.image.c_str(), R_OK) != 0)
    throw PilError(PilFault::io, kNoSample, "firmware image " + options.image + " cannot be read");
  const std::string program = findProgram(options.executable);
  if (program.empty()) {
    throw PilError(
        PilFault::qemu_missing, kNoSample,
        options.executable + " not found on PATH (scripts/install-deps.sh --embedded installs it)");
  }
  std::string parent = options.temp_parent;
  if (parent.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    parent = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  }
  std::string tmpl = parent + "/fingersmc-pil-XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr)
    throw PilError(PilFault::io, kNoSample,
                   "cannot create a private directory in " + parent + ": " + detail::errnoText());
  dir_ = tmpl;
  socket_path_ = dir_ + "/uart0.sock";
  log_path_ = dir_ + "/qemu.log";
  try {
    if (socket_path_.size() >= sizeof(sockaddr_un{}.sun_path))
      throw PilError(PilFault::io, kNoSample,
                     "socket path " + socket_path_ + " is too long for a Unix socket");
    spawn(program);
    connectSocket();
  } catch (...) {
    stop();
    throw;
  }
}

QemuTarget::~QemuTarget() { stop(); }

void QemuTarget::spawn(const std::string& program) {
  const std::vector<std::string> args = {program,
                                         "-M",
                                         options_.machine,
                                         "-nographic",
                                         "-monitor",
                                         "none",
                                         "-icount",
                                         "shift=0",
                                         "-semihosting-config",
                                         "enable=on,target=native",
                                         "-chardev",
                                         "socket,id=u0,path=" + socket_path_ + ",server=on,wait=on",
                                         "-serial",
                                         "chardev:u0",
                                         "-kernel",
                                         options_.image};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int log_fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int exec_pipe[2] = {-1, -1};
  if (log_fd < 0 || null_fd < 0 || ::pipe2(exec_pipe, O_CLOEXEC) != 0) {
    const std::string why = detail::errnoText();
    if (log_fd >= 0) ::close(log_fd);
    if (null_fd >= 0) ::close(null_fd);
    throw PilError(PilFault::io, kNoSample, "cannot prepare QEMU's files in " + dir_ + ": " + why);
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
#ifdef __linux__
    // QEMU dies with this process even when it is killed without unwinding.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
#endif
    ::dup2(null_fd, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execv(program.c_str(), argv.data());
    const int e = errno;
    (void)!::write(exec_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(log_fd);
  ::close(null_fd);
  ::close(exec_pipe[1]);
  if (pid < 0) {
    ::close(exec_pipe[0]);
    throw PilError(PilFault::io, kNoSample, "cannot start " + program + ": " + std::strerror(fork_errno));
  }
  pid_ = pid;
  int exec_errno = 0;
  const ssize_t got = ::read(exec_pipe[0], &exec_errno, sizeof exec_errno);  // EOF: exec succeeded
  ::close(exec_pipe[0]);
  if (got == static_cast<ssize_t>(sizeof exec_errno))
    throw PilError(PilFault::io, kNoSample, "cannot execute " + program + ": " + std::strerror(exec_errno));
}

void QemuTarget::connectSocket() {
  const Clock::time_point deadline = Clock::now() + options_.start_timeout;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, socket_path_.c_str(), socket_path_.size() + 1);
  for (;;) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_status_ = status;
      throwExited("before opening its UART socket");
    }
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
      throw PilError(PilFault::io, kNoSample, "cannot create a Unix socket: " + detail::errnoText());
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
      fd_ = fd;
      return;
    }
    const int e = errno;
    ::close(fd);
    if (e != ENOENT && e != ECONNREFUSED)
      throw PilError(PilFault::io, kNoSample, "cannot connect to " + socket_path_ + ": " + std::strerror(e));
    if (Clock::now() > deadline) {
      throw PilError(PilFault::timeout, kNoSample,
                     "QEMU did not open its UART socket within " +
                         std::to_string(options_.start_timeout.count()) + " ms");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string QemuTarget::log() const {
  std::ifstream in(log_path_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void QemuTarget::throwExited(const char* what) {
  if (exit_status_ < 0) {
    // The socket closed: give QEMU a moment to finish exiting, so that the
    // message can name its status.
    const Clock::time_point until = Clock::now() + std::chrono::seconds(2);
    int status = 0;
    while (Clock::now() < until) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_status_ = status;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::string last;
  std::stringstream lines(log());
  // QEMU's own note that it waits for the socket's client says nothing about the failure.
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line.find("QEMU waiting for connection") == std::string::npos) last = line;
  const std::string who = "QEMU (" + baseName(options_.image) + ") ";
  const std::string how = exit_status_ >= 0 ? describeStatus(exit_status_) : "closed its UART socket";
  throw PilError(
      PilFault::target_exited, kNoSample,
      who + how + " " + what + (last.empty() ? std::string() : " (its last output: '" + last + "')"));
}

void QemuTarget::write(const std::uint8_t* data, std::size_t n) {
  if (!detail::writeAll(fd_, true, data, n, socket_path_)) throwExited("while the host was sending");
}

std::size_t QemuTarget::read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) {
  const long n = detail::readSome(fd_, data, capacity, deadline, socket_path_);
  if (n == detail::kClosed) throwExited("while the host was waiting for an answer");
  return static_cast<std::size_t>(n);
}

std::string QemuTarget::describe() const {
  return "QEMU " + options_.machine + " running " + baseName(options_.image);
}

void QemuTarget::stop() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ > 0 && exit_status_ < 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    exit_status_ = status;
  }
  if (!dir_.empty()) {
    ::unlink(socket_path_.c_str());
    ::unlink(log_path_.c_str());
    ::rmdir(dir_.c_str());
    dir_.clear();
  }
}

}  // namespace fingersmc::pil
