/* SPDX-License-Identifier: BSD-3-Clause
 * Frames of the processor-in-the-loop protocol (docs/embedded.md,
 * "Processor-in-the-loop"). A frame is
 *     type (1 byte) | seq (2 bytes, LE) | payload | CRC-32 (4 bytes, LE)
 * COBS-encoded and followed by one 0x00 delimiter. The CRC covers type, seq
 * and payload. Every type has one payload length, so a frame that lost (or
 * gained) a byte is told from one with a flipped bit. Plain C99, no heap,
 * caller buffers: the same code runs in the firmware and on the host. */
#ifndef FINGERSMC_PIL_PROTOCOL_H
#define FINGERSMC_PIL_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#include "fingersmc/pil/cobs.h"
#include "fingersmc/pil/crc32.h"
#include "fingersmc/pil/wire.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Version of this protocol; a change of any layout increments it. */
#define FINGERSMC_PIL_VERSION 2u

/** Message types: host -> firmware below 0x80, firmware -> host above. */
enum {
  FINGERSMC_PIL_HELLO = 0x01,         /**< asks for a handshake */
  FINGERSMC_PIL_OPTIONS = 0x02,       /**< configures the controller */
  FINGERSMC_PIL_STATE = 0x03,         /**< one sample: the measurement */
  FINGERSMC_PIL_RESET = 0x04,         /**< controller reset at th(0) */
  FINGERSMC_PIL_REFERENCE = 0x05,     /**< the reference polynomial and the sample period */
  FINGERSMC_PIL_HANDSHAKE = 0x81,     /**< identity and configured options' digest */
  FINGERSMC_PIL_OPTIONS_ACK = 0x82,   /**< options accepted, with their digest */
  FINGERSMC_PIL_COMMAND = 0x83,       /**< one sample's control output */
  FINGERSMC_PIL_RESET_ACK = 0x84,     /**< reset done */
  FINGERSMC_PIL_REFERENCE_ACK = 0x85, /**< reference accepted, with its digest */
  FINGERSMC_PIL_ERROR = 0xEE          /**< the firmware rejected a frame */
};

/** Payload lengths [bytes], one per type (messages.h holds the layouts). */
#define FINGERSMC_PIL_HELLO_BYTES 4u
#define FINGERSMC_PIL_OPTIONS_BYTES 224u
#define FINGERSMC_PIL_STATE_BYTES 28u
#define FINGERSMC_PIL_RESET_BYTES 12u
#define FINGERSMC_PIL_REFERENCE_BYTES 308u
#define FINGERSMC_PIL_HANDSHAKE_BYTES 16u
#define FINGERSMC_PIL_OPTIONS_ACK_BYTES 4u
#define FINGERSMC_PIL_COMMAND_BYTES 76u
#define FINGERSMC_PIL_RESET_ACK_BYTES 0u
#define FINGERSMC_PIL_REFERENCE_ACK_BYTES 4u
#define FINGERSMC_PIL_ERROR_BYTES 40u

#define FINGERSMC_PIL_HEADER_BYTES 3u
#define FINGERSMC_PIL_CRC_BYTES 4u
/** Largest frame before COBS (the reference frame). */
#define FINGERSMC_PIL_MAX_RAW_BYTES \
  (FINGERSMC_PIL_HEADER_BYTES + FINGERSMC_PIL_REFERENCE_BYTES + FINGERSMC_PIL_CRC_BYTES)
/** Largest frame on the line: COBS-encoded, with its delimiter. */
#define FINGERSMC_PIL_MAX_FRAME_BYTES (FINGERSMC_PIL_COBS_MAX_ENCODED(FINGERSMC_PIL_MAX_RAW_BYTES) + 1u)

/** The payload length of a message type, or -1 for an unknown type. */
static inline long fingersmc_pil_payload_bytes(uint8_t type) {
  switch (type) {
    case FINGERSMC_PIL_HELLO:
      return FINGERSMC_PIL_HELLO_BYTES;
    case FINGERSMC_PIL_OPTIONS:
      return FINGERSMC_PIL_OPTIONS_BYTES;
    case FINGERSMC_PIL_STATE:
      return FINGERSMC_PIL_STATE_BYTES;
    case FINGERSMC_PIL_RESET:
      return FINGERSMC_PIL_RESET_BYTES;
    case FINGERSMC_PIL_REFERENCE:
      return FINGERSMC_PIL_REFERENCE_BYTES;
    case FINGERSMC_PIL_HANDSHAKE:
      return FINGERSMC_PIL_HANDSHAKE_BYTES;
    case FINGERSMC_PIL_OPTIONS_ACK:
      return FINGERSMC_PIL_OPTIONS_ACK_BYTES;
    case FINGERSMC_PIL_COMMAND:
      return FINGERSMC_PIL_COMMAND_BYTES;
    case FINGERSMC_PIL_RESET_ACK:
      return FINGERSMC_PIL_RESET_ACK_BYTES;
    case FINGERSMC_PIL_REFERENCE_ACK:
      return FINGERSMC_PIL_REFERENCE_ACK_BYTES;
    case FINGERSMC_PIL_ERROR:
      return FINGERSMC_PIL_ERROR_BYTES;
    default:
      return -1;
  }
}

/** Outcome of decoding one frame. */
typedef enum {
  FINGERSMC_PIL_FRAME_OK = 0,
  FINGERSMC_PIL_FRAME_BAD_COBS = 1,   /**< the stuffing is malformed (a corrupted code byte) */
  FINGERSMC_PIL_FRAME_BAD_LENGTH = 2, /**< decodes to the wrong length for its type: a byte lost or gained */
  FINGERSMC_PIL_FRAME_BAD_CRC = 3,    /**< the CRC does not match: corrupted bits */
  FINGERSMC_PIL_FRAME_UNKNOWN_TYPE = 4, /**< intact, but of a type this side does not know */
  FINGERSMC_PIL_FRAME_TOO_LONG = 5      /**< longer than any frame (no delimiter seen in time) */
} fingersmc_pil_frame_result;

/** A short name of a decode result ("CRC mismatch", ...). */
static inline const char* fingersmc_pil_frame_result_name(fingersmc_pil_frame_result r) {
  switch (r) {
    case FINGERSMC_PIL_FRAME_OK:
      return "ok";
    case FINGERSMC_PIL_FRAME_BAD_COBS:
      return "malformed COBS stuffing";
    case FINGERSMC_PIL_FRAME_BAD_LENGTH:
      return "wrong frame length (a byte was lost or added)";
    case FINGERSMC_PIL_FRAME_BAD_CRC:
      return "CRC mismatch (corrupted bits)";
    case FINGERSMC_PIL_FRAME_UNKNOWN_TYPE:
      return "unknown message type";
    case FINGERSMC_PIL_FRAME_TOO_LONG:
      return "frame too long (no delimiter)";
  }
  return "unknown decode result";
}

/** A decoded frame; `payload` points into the caller's scratch buffer. */
typedef struct {
  uint8_t type;
  uint16_t seq;
  const uint8_t* payload;
  size_t payload_bytes;
} fingersmc_pil_frame;

/** Writes one complete frame (COBS bytes and the 0x00 delimiter) to `out`.
 * Returns the bytes written, or 0 when `payload_bytes` is not the type's
 * length or `capacity` is below FINGERSMC_PIL_MAX_FRAME_BYTES. */
static inline size_t fingersmc_pil_frame_encode(uint8_t type, uint16_t seq, const uint8_t* payload,
                                                size_t payload_bytes, uint8_t* out, size_t capacity) {
  uint8_t raw[FINGERSMC_PIL_MAX_RAW_BYTES];
  size_t at = 0, n;
  const long expected = fingersmc_pil_payload_bytes(type);
  if (expected < 0 || (size_t)expected != payload_bytes || capacity < FINGERSMC_PIL_MAX_FRAME_BYTES) return 0;
  fingersmc_pil_put_u8(raw, &at, type);
  fingersmc_pil_put_u16(raw, &at, seq);
  if (payload_bytes > 0u) memcpy(raw + at, payload, payload_bytes);
  at += payload_bytes;
  fingersmc_pil_put_u32(raw, &at, fingersmc_pil_crc32(raw, at));
  n = fingersmc_pil_cobs_encode(raw, at, out, capacity - 1u);
  if (n == 0u) return 0;
  out[n] = 0u;
  return n + 1u;
}

/** Decodes the `n` bytes received between two delimiters into `scratch`
 * (at least FINGERSMC_PIL_MAX_RAW_BYTES). The length is checked before the
 * CRC, so a lost byte reports BAD_LENGTH and a flipped bit BAD_CRC; an
 * unknown type is reported only for a frame whose CRC holds. */
static inline fingersmc_pil_frame_result fingersmc_pil_frame_decode(const uint8_t* in, size_t n,
                                                                    uint8_t* scratch, size_t capacity,
                                                                    fingersmc_pil_frame* frame) {
  size_t at = 0, m, body;
  long expected;
  uint32_t crc;
  if (n > FINGERSMC_PIL_MAX_FRAME_BYTES) return FINGERSMC_PIL_FRAME_TOO_LONG;
  m = fingersmc_pil_cobs_decode(in, n, scratch, capacity);
  if (m == (size_t)-1) return FINGERSMC_PIL_FRAME_BAD_COBS;
  if (m < FINGERSMC_PIL_HEADER_BYTES + FINGERSMC_PIL_CRC_BYTES) return FINGERSMC_PIL_FRAME_BAD_LENGTH;
  body = m - FINGERSMC_PIL_CRC_BYTES;
  expected = fingersmc_pil_payload_bytes(scratch[0]);
  if (expected >= 0 && (size_t)expected + FINGERSMC_PIL_HEADER_BYTES != body)
    return FINGERSMC_PIL_FRAME_BAD_LENGTH;
  at = body;
  crc = fingersmc_pil_get_u32(scratch, &at);
  if (crc != fingersmc_pil_crc32(scratch, body)) return FINGERSMC_PIL_FRAME_BAD_CRC;
  if (expected < 0) return FINGERSMC_PIL_FRAME_UNKNOWN_TYPE;
  at = 0;
  frame->type = fingersmc_pil_get_u8(scratch, &at);
  frame->seq = fingersmc_pil_get_u16(scratch, &at);
  frame->payload = scratch + at;
  frame->payload_bytes = body - at;
  return FINGERSMC_PIL_FRAME_OK;
}

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_PIL_PROTOCOL_H */
