// SPDX-License-Identifier: BSD-3-Clause
#include "fingersmc/pil/serial_target.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <stdexcept>

#include "fd_io.hpp"
#include "fingersmc/pil/pil_error.hpp"

namespace fingersmc::pil {

namespace {

speed_t speedOf(long baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
#ifdef B460800
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    case 4000000:
      return B4000000;
#endif
    default:
      throw std::invalid_argument("baud rate " + std::to_string(baud) +
                                  " is not one termios knows (9600, 19200, 38400, 57600, 115200, 230400, "
                                  "460800, 921600, 1000000, 2000000, 3000000, 4000000)");
  }
}

}  // namespace

SerialTarget::SerialTarget(const std::string& path, long baud) : path_(path), baud_(baud) {
  const speed_t speed = speedOf(baud);
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0)
    throw PilError(PilFault::io, kNoSample, "cannot open serial port " + path + ": " + detail::errnoText());
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const std::string why = detail::errnoText();
    ::close(fd_);
    throw PilError(PilFault::io, kNoSample, path + " is not a serial port: " + why);
  }
  // Raw bytes both ways: no echo, no line editing, no CR/LF translation,
  // no software flow control (0x11/0x13 are ordinary payload bytes).
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string why = detail::errnoText();
    ::close(fd_);
    throw PilError(PilFault::io, kNoSample, "cannot set " + path + " to raw mode: " + why);
  }
  // Bytes of an earlier session would be taken for answers.
  ::tcflush(fd_, TCIOFLUSH);
}

SerialTarget::~SerialTarget() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialTarget::write(const std::uint8_t* data, std::size_t n) {
  if (!detail::writeAll(fd_, false, data, n, path_))
    throw PilError(PilFault::target_exited, kNoSample,
                   "serial port " + path_ + " hung up while the host was sending");
}

std::size_t SerialTarget::read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) {
  const long n = detail::readSome(fd_, data, capacity, deadline, path_);
  if (n == detail::kClosed) {
    throw PilError(PilFault::target_exited, kNoSample,
                   "serial port " + path_ + " hung up while the host was waiting for an answer");
  }
  return static_cast<std::size_t>(n);
}

std::string SerialTarget::describe() const {
  return "serial port " + path_ + " at " + std::to_string(baud_) + " Bd";
}

}  // namespace fingersmc::pil
