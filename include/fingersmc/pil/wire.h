/* SPDX-License-Identifier: BSD-3-Clause
 * Little-endian byte order of the processor-in-the-loop payloads: unsigned
 * integers and IEEE-754 binary32 and binary64 bit patterns, written and read at a
 * running offset into a caller buffer. Plain C99, no heap. */
#ifndef FINGERSMC_PIL_WIRE_H
#define FINGERSMC_PIL_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

static inline void fingersmc_pil_put_u8(uint8_t* buf, size_t* at, uint8_t v) { buf[(*at)++] = v; }

static inline void fingersmc_pil_put_u16(uint8_t* buf, size_t* at, uint16_t v) {
  buf[(*at)++] = (uint8_t)(v & 0xFFu);
  buf[(*at)++] = (uint8_t)(v >> 8);
}

static inline void fingersmc_pil_put_u32(uint8_t* buf, size_t* at, uint32_t v) {
  int i;
  for (i = 0; i < 4; ++i) buf[(*at)++] = (uint8_t)((v >> (8 * i)) & 0xFFu);
}

/** A float as its IEEE-754 binary32 bit pattern: NaN payloads, signed
 * zeros and infinities travel unchanged. */
static inline void fingersmc_pil_put_f32(uint8_t* buf, size_t* at, float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  fingersmc_pil_put_u32(buf, at, bits);
}

static inline void fingersmc_pil_put_f32s(uint8_t* buf, size_t* at, const float* v, int n) {
  int i;
  for (i = 0; i < n; ++i) fingersmc_pil_put_f32(buf, at, v[i]);
}

/** A double as its IEEE-754 binary64 bit pattern, low word first. */
static inline void fingersmc_pil_put_f64(uint8_t* buf, size_t* at, double v) {
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  fingersmc_pil_put_u32(buf, at, (uint32_t)(bits & 0xFFFFFFFFu));
  fingersmc_pil_put_u32(buf, at, (uint32_t)(bits >> 32));
}

static inline void fingersmc_pil_put_f64s(uint8_t* buf, size_t* at, const double* v, int n) {
  int i;
  for (i = 0; i < n; ++i) fingersmc_pil_put_f64(buf, at, v[i]);
}

static inline uint8_t fingersmc_pil_get_u8(const uint8_t* buf, size_t* at) { return buf[(*at)++]; }

static inline uint16_t fingersmc_pil_get_u16(const uint8_t* buf, size_t* at) {
  const uint16_t lo = buf[*at], hi = buf[*at + 1u];
  *at += 2u;
  return (uint16_t)(lo | (uint16_t)(hi << 8));
}

static inline uint32_t fingersmc_pil_get_u32(const uint8_t* buf, size_t* at) {
  uint32_t v = 0u;
  int i;
  for (i = 0; i < 4; ++i) v |= (uint32_t)buf[(*at)++] << (8 * i);
  return v;
}

static inline float fingersmc_pil_get_f32(const uint8_t* buf, size_t* at) {
  const uint32_t bits = fingersmc_pil_get_u32(buf, at);
  float v;
  memcpy(&v, &bits, sizeof v);
  return v;
}

static inline void fingersmc_pil_get_f32s(const uint8_t* buf, size_t* at, float* v, int n) {
  int i;
  for (i = 0; i < n; ++i) v[i] = fingersmc_pil_get_f32(buf, at);
}

static inline double fingersmc_pil_get_f64(const uint8_t* buf, size_t* at) {
  const uint64_t lo = fingersmc_pil_get_u32(buf, at);
  const uint64_t hi = fingersmc_pil_get_u32(buf, at);
  const uint64_t bits = lo | (hi << 32);
  double v;
  memcpy(&v, &bits, sizeof v);
  return v;
}

static inline void fingersmc_pil_get_f64s(const uint8_t* buf, size_t* at, double* v, int n) {
  int i;
  for (i = 0; i < n; ++i) v[i] = fingersmc_pil_get_f64(buf, at);
}

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_PIL_WIRE_H */
