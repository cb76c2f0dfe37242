// SPDX-License-Identifier: BSD-3-Clause
// Deadline-bounded reads and complete writes on a file descriptor, shared
// by the QEMU socket and the serial port (internal to src/pil).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "fingersmc/pil/target.hpp"

namespace fingersmc::pil::detail {

/// Result of readSome when the other end closed the stream.
inline constexpr long kClosed = -1;

/// Waits until `fd` is readable or `deadline`; returns the bytes read
/// (> 0), 0 at the deadline, kClosed at end of stream. Other failures
/// throw PilError(io) naming `what`.
long readSome(int fd, std::uint8_t* data, std::size_t capacity, Clock::time_point deadline,
              const std::string& what);

/// Writes all bytes (send() without SIGPIPE for a socket). False when the
/// other end is gone; other failures throw PilError(io) naming `what`.
bool writeAll(int fd, bool is_socket, const std::uint8_t* data, std::size_t n, const std::string& what);

/// strerror of the current errno.
std::string errnoText();

}  // namespace fingersmc::pil::detail
