// SPDX-License-Identifier: BSD-3-Clause
// A processor-in-the-loop target on a serial port (host only, POSIX): a tty
// in raw mode (8 data bits, no parity, one stop bit, no flow control) at a
// chosen rate, for a real board or a pseudo-terminal of QEMU (-serial pty).
#pragma once

#include <string>

#include "fingersmc/pil/target.hpp"

namespace fingersmc::pil {

class SerialTarget final : public Target {
 public:
  /// Opens `path` at `baud` (a rate termios knows, 9600 to 4000000);
  /// throws PilError (io) or std::invalid_argument for an unknown rate.
  SerialTarget(const std::string& path, long baud);
  ~SerialTarget() override;

  void write(const std::uint8_t* data, std::size_t n) override;
  std::size_t read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) override;
  std::string describe() const override;

 private:
  std::string path_;
  long baud_;
  int fd_ = -1;
};

}  // namespace fingersmc::pil
