/* SPDX-License-Identifier: BSD-3-Clause
 * A downstream firmware's use of the C interface (fingersmc::c): the
 * paper's controller with its default options, 100 periods of a step to a
 * held reference, from a finger at rest. Exits 0 when every step returned
 * FINGERSMC_OK with finite torques and a flexor force (the reference lies
 * ahead of the finger, so the controller must pull), 1 otherwise. No heap,
 * no stdio: the storage is static, the console is the board's. */
#include <math.h>

#include "board.h"
#include "fingersmc/c/fingersmc.h"

static fingersmc_smc_f controller;
static char init_error[256];

int main(void) {
  fingersmc_smc_options options;
  fingersmc_smc_options_default(&options);
  if (fingersmc_smc_f_init(&controller, &options, init_error, sizeof init_error) != FINGERSMC_OK) {
    board_write("consumer: ");
    board_write(init_error);
    board_write("\n");
    return 1;
  }
  fingersmc_state_f x = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
  fingersmc_smc_f_reset(&controller, x.theta_rad);
  const fingersmc_reference_f r = {{0.3f, 0.4f, 0.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
  int ok = 1;
  float peak_flexor_N = 0.0f;
  for (int k = 0; k < 100; ++k) {
    float u_Nm[3];
    fingersmc_tendon_forces_f forces;
    if (fingersmc_smc_f_step_tendons(&controller, &x, &r, u_Nm, &forces) != FINGERSMC_OK) ok = 0;
    for (int i = 0; i < 3; ++i) {
      if (!isfinite(u_Nm[i])) ok = 0;
      peak_flexor_N = fmaxf(peak_flexor_N, forces.flexor_N[i]);
    }
  }
  ok = ok && peak_flexor_N > 0.0f && fingersmc_smc_f_fault_count(&controller) == 0u;
  board_write(ok ? "consumer (C interface): ok\n" : "consumer (C interface): FAILED\n");
  return ok ? 0 : 1;
}
