// SPDX-License-Identifier: BSD-3-Clause
// The one exception of the processor-in-the-loop host link: what went
// wrong and at which sample, as one line (host only).
#pragma once

#include <stdexcept>
#include <string>

namespace fingersmc::pil {

/// What went wrong on the link.
enum class PilFault {
  timeout,         ///< the firmware did not answer within the per-sample timeout
  crc,             ///< a frame failed its CRC (corrupted bits)
  lost_byte,       ///< a frame decoded to the wrong length (a byte lost or added)
  framing,         ///< malformed COBS stuffing, or a frame without delimiter
  sequence,        ///< a sequence number jumped, or the answer is for another sample
  firmware_reset,  ///< the firmware announced a boot in the middle of a run
  firmware_error,  ///< the firmware rejected a frame of the host (an error message)
  protocol,        ///< an unexpected message, version, scalar type or options digest
  qemu_missing,    ///< qemu-system-arm is not on PATH
  target_exited,   ///< QEMU exited, or the serial line or socket closed
  io,              ///< an operating-system call failed (open, connect, read, write)
};

/// A short name of a fault ("timeout", "crc", ...).
const char* toString(PilFault f) noexcept;

/// Sample index of faults outside the per-sample loop (set-up, handshake).
inline constexpr long kNoSample = -1;

/// what() is one line: "pil: <detail> at sample <k>" (or "during set-up").
class PilError : public std::runtime_error {
 public:
  PilError(PilFault fault, long sample, const std::string& detail);
  PilFault fault() const noexcept { return fault_; }
  long sample() const noexcept { return sample_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  PilFault fault_;
  long sample_;
  std::string detail_;
};

}  // namespace fingersmc::pil
