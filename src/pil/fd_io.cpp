// SPDX-License-Identifier: BSD-3-Clause
#include "fd_io.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fingersmc/pil/pil_error.hpp"

namespace fingersmc::pil::detail {

std::string errnoText() { return std::strerror(errno); }

long readSome(int fd, std::uint8_t* data, std::size_t capacity, Clock::time_point deadline,
              const std::string& what) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, left > 0 ? static_cast<int>(left) : 0);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw PilError(PilFault::io, kNoSample, "polling " + what + " failed: " + errnoText());
    }
    if (r == 0) return 0;
    const ssize_t n = ::read(fd, data, capacity);
    if (n > 0) return static_cast<long>(n);
    if (n == 0) return kClosed;
    if (errno == EINTR || errno == EAGAIN) continue;
    // A pseudo-terminal whose other side closed reports EIO.
    if (errno == EIO || errno == ECONNRESET) return kClosed;
    throw PilError(PilFault::io, kNoSample, "reading " + what + " failed: " + errnoText());
  }
}

bool writeAll(int fd, bool is_socket, const std::uint8_t* data, std::size_t n, const std::string& what) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w =
        is_socket ? ::send(fd, data + done, n - done, MSG_NOSIGNAL) : ::write(fd, data + done, n - done);
    if (w >= 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN) {
      pollfd p{fd, POLLOUT, 0};
      (void)::poll(&p, 1, 100);
      continue;
    }
    if (errno == EPIPE || errno == ECONNRESET || errno == EIO) return false;
    throw PilError(PilFault::io, kNoSample, "writing " + what + " failed: " + errnoText());
  }
  return true;
}

}  // namespace fingersmc::pil::detail
