// SPDX-License-Identifier: BSD-3-Clause
// Validation messages of the C interface without stdio: text and numbers
// appended to the caller's fixed buffer (firmware links no printf).
#pragma once

#include <cmath>
#include <cstddef>

namespace fingersmc::c_api {

/// Appends text to a fixed char buffer, always NUL-terminated; when it
/// runs out of room the text ends in "..." so a cut message is visible.
class MessageWriter {
 public:
  MessageWriter(char* buffer, std::size_t size) noexcept : buffer_(buffer), size_(buffer ? size : 0) {
    if (size_ > 0) buffer_[0] = '\0';
  }

  void put(const char* text) noexcept {
    for (; *text != '\0'; ++text) putChar(*text);
  }

  void putInt(int value) noexcept {
    char digits[12];
    int n = 0;
    unsigned magnitude = value < 0 ? 0u - static_cast<unsigned>(value) : static_cast<unsigned>(value);
    do {
      digits[n++] = static_cast<char>('0' + magnitude % 10u);
      magnitude /= 10u;
    } while (magnitude != 0u && n < 11);
    if (value < 0) putChar('-');
    while (n > 0) putChar(digits[--n]);
  }

  /// Six significant digits, like printf's %g (fixed for 1e-4 <= |x| < 1e6,
  /// else d.ddddde+XX), trailing zeros dropped; "nan", "inf", "-inf".
  void putNumber(double x) noexcept {
    if (std::isnan(x)) return put("nan");
    if (std::signbit(x)) {
      putChar('-');
      x = -x;
    }
    if (std::isinf(x)) return put("inf");
    if (x == 0.0) return putChar('0');
    // Decimal exponent by repeated scaling, not log10/pow: firmware links
    // no double libm for an init-time message (a few 1e-16 of error per
    // step, far below the sixth digit).
    int exponent = 0;
    double m = x;
    while (m >= 10.0) {
      m /= 10.0;
      ++exponent;
    }
    while (m < 1.0) {
      m *= 10.0;
      --exponent;
    }
    long long digits = static_cast<long long>(m * 1e5 + 0.5);  // 6 digits, d.ddddd
    if (digits >= 1000000LL) {                                 // rounding carried into a seventh digit
      digits /= 10;
      ++exponent;
    } else if (digits < 100000LL) {  // log10 rounded up at a power of ten
      digits *= 10;
      --exponent;
    }
    char d[6];
    for (int i = 5; i >= 0; --i) {
      d[i] = static_cast<char>('0' + digits % 10);
      digits /= 10;
    }
    int last = 5;  // last significant digit kept
    while (last > 0 && d[last] == '0') --last;
    if (exponent >= -4 && exponent < 6) {
      if (exponent < 0) {
        put("0.");
        for (int i = -1; i > exponent; --i) putChar('0');
        for (int i = 0; i <= last; ++i) putChar(d[i]);
      } else {
        for (int i = 0; i <= exponent; ++i) putChar(i <= 5 ? d[i] : '0');
        if (last > exponent) {
          putChar('.');
          for (int i = exponent + 1; i <= last; ++i) putChar(d[i]);
        }
      }
    } else {
      putChar(d[0]);
      if (last > 0) {
        putChar('.');
        for (int i = 1; i <= last; ++i) putChar(d[i]);
      }
      putChar('e');
      putChar(exponent < 0 ? '-' : '+');
      const int e = exponent < 0 ? -exponent : exponent;
      if (e < 10) putChar('0');
      putInt(e);
    }
  }

 private:
  void putChar(char c) noexcept {
    if (size_ == 0 || cut_) return;
    if (used_ + 1 < size_) {
      buffer_[used_++] = c;
      buffer_[used_] = '\0';
      return;
    }
    // Out of room: end the visible text with "..." (as far as it fits).
    cut_ = true;
    std::size_t start = used_ >= 3 ? used_ - 3 : 0;
    for (std::size_t i = start; i < used_; ++i) buffer_[i] = '.';
  }

  char* buffer_;
  std::size_t size_;
  std::size_t used_ = 0;
  bool cut_ = false;
};

}  // namespace fingersmc::c_api
