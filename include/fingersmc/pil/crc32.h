/* SPDX-License-Identifier: BSD-3-Clause
 * CRC-32 of the processor-in-the-loop frames (docs/embedded.md,
 * "Processor-in-the-loop"): the ISO-HDLC / IEEE 802.3 CRC (reflected
 * polynomial 0xEDB88320, initial value and final XOR 0xFFFFFFFF; check value
 * of "123456789" is 0xCBF43926). Bitwise, without a table: 1 KiB of table
 * would cost more flash than the frames are worth at one frame per sample.
 * Plain C99, no heap, usable from C firmware and C++ hosts. */
#ifndef FINGERSMC_PIL_CRC32_H
#define FINGERSMC_PIL_CRC32_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Initial register value; pass it to the first update. */
#define FINGERSMC_PIL_CRC32_INIT 0xFFFFFFFFu

/** Feeds `n` bytes into a running CRC register. */
static inline uint32_t fingersmc_pil_crc32_update(uint32_t crc, const uint8_t* data, size_t n) {
  size_t i;
  int bit;
  for (i = 0; i < n; ++i) {
    crc ^= (uint32_t)data[i];
    for (bit = 0; bit < 8; ++bit) {
      const uint32_t mask = (uint32_t)0u - (crc & 1u);
      crc = (crc >> 1) ^ (0xEDB88320u & mask);
    }
  }
  return crc;
}

/** The CRC-32 of `n` bytes (initial value and final XOR applied). */
static inline uint32_t fingersmc_pil_crc32(const uint8_t* data, size_t n) {
  return fingersmc_pil_crc32_update(FINGERSMC_PIL_CRC32_INIT, data, n) ^ 0xFFFFFFFFu;
}

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_PIL_CRC32_H */
