// SPDX-License-Identifier: BSD-3-Clause
// A processor-in-the-loop target on QEMU (host only, POSIX): starts
// qemu-system-arm with the firmware image and UART0 on a Unix socket in a
// private temporary directory (never a TCP port), connects to it, and ends
// QEMU (kill and wait) when destroyed, also when a run fails by exception.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "fingersmc/pil/target.hpp"

namespace fingersmc::pil {

struct QemuOptions {
  /// The firmware ELF.
  std::string image;
  /// The QEMU program, looked up on PATH unless it contains a '/'.
  std::string executable = "qemu-system-arm";
  /// The machine (-M).
  std::string machine = "mps2-an386";
  /// Parent of the private directory; empty: $TMPDIR, else /tmp.
  std::string temp_parent;
  /// How long QEMU may take to open its socket.
  std::chrono::milliseconds start_timeout{10000};
};

class QemuTarget final : public Target {
 public:
  /// Starts QEMU and connects; throws PilError (qemu_missing, target_exited,
  /// io) naming what failed, with nothing left running.
  explicit QemuTarget(const QemuOptions& options);
  ~QemuTarget() override;

  void write(const std::uint8_t* data, std::size_t n) override;
  std::size_t read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) override;
  std::string describe() const override;

  /// QEMU's process id (for tests that end it early).
  int pid() const noexcept { return pid_; }
  /// The Unix socket of UART0.
  const std::string& socketPath() const noexcept { return socket_path_; }
  /// What QEMU wrote to its standard output and error so far (semihosting, errors).
  std::string log() const;

 private:
  void spawn(const std::string& program);
  void connectSocket();
  [[noreturn]] void throwExited(const char* what);
  void stop() noexcept;

  QemuOptions options_;
  std::string dir_, socket_path_, log_path_;
  int pid_ = -1;
  int fd_ = -1;
  int exit_status_ = -1;  // wait status once reaped
};

}  // namespace fingersmc::pil
