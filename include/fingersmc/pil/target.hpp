// SPDX-License-Identifier: BSD-3-Clause
// The byte link to a processor-in-the-loop target (host only): QEMU over a
// Unix socket (qemu_target.hpp) or a board over a serial port
// (serial_target.hpp). PilController speaks the protocol over it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace fingersmc::pil {

using Clock = std::chrono::steady_clock;

/// A bidirectional byte stream. Failures throw PilError with kNoSample
/// (PilController adds the sample).
class Target {
 public:
  virtual ~Target() = default;
  Target() = default;
  Target(const Target&) = delete;
  Target& operator=(const Target&) = delete;

  /// Sends all `n` bytes.
  virtual void write(const std::uint8_t* data, std::size_t n) = 0;
  /// Reads what is available, up to `capacity` bytes, waiting until
  /// `deadline` for the first; returns 0 when the deadline passed.
  virtual std::size_t read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) = 0;
  /// What the link is ("QEMU mps2-an386 running pil_firmware.elf", "/dev/ttyACM0").
  virtual std::string describe() const = 0;
};

}  // namespace fingersmc::pil
