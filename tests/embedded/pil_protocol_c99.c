/* SPDX-License-Identifier: BSD-3-Clause
 * The processor-in-the-loop protocol headers from C99 (a C firmware's
 * view): a command frame through encode, COBS and decode. Exit 0 when the
 * decoded command equals the encoded one. */
#include <stdio.h>
#include <string.h>

#include "fingersmc/pil/messages.h"

int main(void) {
  fingersmc_pil_command c, back;
  uint8_t payload[FINGERSMC_PIL_COMMAND_BYTES];
  uint8_t line[FINGERSMC_PIL_MAX_FRAME_BYTES];
  uint8_t scratch[FINGERSMC_PIL_MAX_RAW_BYTES];
  fingersmc_pil_frame frame;
  size_t n;
  int i;
  memset(&c, 0, sizeof c);
  c.k = 960u;
  for (i = 0; i < 3; ++i) {
    c.u_Nm[i] = 0.001f * (float)(i + 1);
    c.flexor_N[i] = 0.0f;
    c.u_eq_hat_Nm[i] = -2.5f;
  }
  c.step_ticks = 21u;
  fingersmc_pil_encode_command(&c, payload);
  n = fingersmc_pil_frame_encode(FINGERSMC_PIL_COMMAND, 7u, payload, sizeof payload, line, sizeof line);
  if (n == 0u || line[n - 1u] != 0u || memchr(line, 0, n - 1u) != NULL) {
    puts("pil_protocol_c99: encoding failed");
    return 1;
  }
  if (fingersmc_pil_frame_decode(line, n - 1u, scratch, sizeof scratch, &frame) != FINGERSMC_PIL_FRAME_OK ||
      frame.type != FINGERSMC_PIL_COMMAND || frame.seq != 7u) {
    puts("pil_protocol_c99: decoding failed");
    return 1;
  }
  memset(&back, 0, sizeof back);
  fingersmc_pil_decode_command(frame.payload, &back);
  if (memcmp(&back, &c, sizeof c) != 0) {
    puts("pil_protocol_c99: the command changed on its way");
    return 1;
  }
  puts("pil_protocol_c99: ok");
  return 0;
}
