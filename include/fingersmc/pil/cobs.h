/* SPDX-License-Identifier: BSD-3-Clause
 * Consistent Overhead Byte Stuffing (Cheshire and Baker, 1999) for the
 * processor-in-the-loop frames: the encoded bytes contain no 0x00, so a
 * 0x00 delimits frames and a receiver that lost or gained a byte
 * resynchronises at the next delimiter. Overhead: one byte per started 254
 * bytes. Plain C99, no heap, caller buffers. */
#ifndef FINGERSMC_PIL_COBS_H
#define FINGERSMC_PIL_COBS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Largest encoded size of `n` input bytes (without the delimiter). */
#define FINGERSMC_PIL_COBS_MAX_ENCODED(n) ((n) + (n) / 254u + 1u)

/** Encodes `n` bytes into `out` (no delimiter appended). Returns the
 * encoded length, or 0 when `capacity` is too small. */
static inline size_t fingersmc_pil_cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t capacity) {
  size_t code_at = 0, w = 1, i;
  uint8_t code = 1;
  if (capacity < FINGERSMC_PIL_COBS_MAX_ENCODED(n)) return 0;
  for (i = 0; i < n; ++i) {
    if (in[i] == 0u) {
      out[code_at] = code;
      code_at = w++;
      code = 1;
    } else {
      out[w++] = in[i];
      ++code;
      /* A full block ends without a zero; a new one starts only if input
       * remains (the canonical encoding: no empty block at the end). */
      if (code == 0xFFu && i + 1u < n) {
        out[code_at] = code;
        code_at = w++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return w;
}

/** Decodes `n` encoded bytes (the bytes between two delimiters) into
 * `out`. Returns the decoded length, or (size_t)-1 when the input holds a
 * 0x00, a code runs past the end, or `capacity` is too small. */
static inline size_t fingersmc_pil_cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t capacity) {
  size_t r = 0, w = 0;
  while (r < n) {
    const uint8_t code = in[r++];
    size_t j;
    if (code == 0u || r + (size_t)code - 1u > n) return (size_t)-1;
    for (j = 1; j < code; ++j) {
      if (in[r] == 0u || w >= capacity) return (size_t)-1;
      out[w++] = in[r++];
    }
    /* A code below 0xFF stands for a zero, except at the very end. */
    if (code != 0xFFu && r < n) {
      if (w >= capacity) return (size_t)-1;
      out[w++] = 0u;
    }
  }
  return w;
}

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_PIL_COBS_H */
