// SPDX-License-Identifier: BSD-3-Clause
#include "cli_text.hpp"

#include <charconv>
#include <cstddef>
#include <cstdio>

namespace fingersmc::cli {
namespace {

/// Length of the valid UTF-8 sequence at s[i], or 0 when it is not one.
std::size_t utf8Length(const std::string& s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  if (b >= 0xC2 && b <= 0xDF)
    n = 2;
  else if (b >= 0xE0 && b <= 0xEF)
    n = 3;
  else if (b >= 0xF0 && b <= 0xF4)
    n = 4;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  }
  return n;
}

void appendHex(std::string& out, unsigned char b) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "\\x%02x", b);
  out += hex;
}

}  // namespace

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      appendHex(out, u);
    } else {
      out += c;
    }
    if (out.size() > 60) {
      out += "...";
      break;
    }
  }
  return out + "'";
}

std::string trimmed(const std::string& s) {
  const char* ws = " \t\r";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string shortestNumber(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string compactNumber(double x) {
  std::string s = shortestNumber(x);
  // to_chars pads the exponent to two digits ("3e-04"); the zero adds a
  // character and nothing to the value.
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::size_t d = e + 1;
    if (d < s.size() && (s[d] == '-' || s[d] == '+')) ++d;
    while (d + 1 < s.size() && s[d] == '0') s.erase(d, 1);
  }
  return s;
}

std::string printableLine(const std::string& what) {
  constexpr std::size_t kMaxBytes = 280;  // + "finger_sim: " + "..." stays under 300
  std::string out;
  for (std::size_t i = 0; i < what.size() && out.size() < kMaxBytes;) {
    const auto b = static_cast<unsigned char>(what[i]);
    if (b >= 0x20 && b < 0x7F) {
      out += what[i++];
    } else if (const std::size_t n = b >= 0x80 ? utf8Length(what, i) : 0) {
      out.append(what, i, n);
      i += n;
    } else {
      appendHex(out, b);
      ++i;
    }
  }
  if (out.size() >= kMaxBytes) out += "...";
  return out;
}

}  // namespace fingersmc::cli
