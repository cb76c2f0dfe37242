// SPDX-License-Identifier: BSD-3-Clause
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32 and
// Python's zlib.crc32), so that a journal record or a shard file can be
// checked by any tool. Catches every burst error up to 32 bits, enough to
// tell a torn or bit-flipped record from a good one.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace finger_sweep {

namespace detail {
inline std::array<std::uint32_t, 256> makeCrc32Table() noexcept {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
}  // namespace detail

/// Continues a CRC-32 over `size` more bytes (start with crc 0).
inline std::uint32_t crc32(const char* data, std::size_t size, std::uint32_t crc = 0) noexcept {
  static const std::array<std::uint32_t, 256> table = detail::makeCrc32Table();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) {
    crc = table[(crc ^ static_cast<unsigned char>(data[i])) & 0xFFu] ^ (crc >> 8);
  }
  return ~crc;
}

inline std::uint32_t crc32(const std::string& s, std::uint32_t crc = 0) noexcept {
  return crc32(s.data(), s.size(), crc);
}

/// Eight lowercase hex digits.
inline std::string crc32Hex(std::uint32_t crc) {
  static const char digits[] = "0123456789abcdef";
  std::string s(8, '0');
  for (int i = 7; i >= 0; --i, crc >>= 4) s[static_cast<std::size_t>(i)] = digits[crc & 0xFu];
  return s;
}

}  // namespace finger_sweep
