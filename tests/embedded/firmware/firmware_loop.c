/* SPDX-License-Identifier: BSD-3-Clause
 * A firmware-style translation unit in C: the paper's controller and the
 * tendon allocation through the C interface, run by a 1 kHz SysTick
 * interrupt (spec 7: dt = 1 ms), as a prosthesis controller would be.
 *
 * The sensor and actuator drivers are stand-ins (read_sensors() follows
 * the reference with a small lag, write_tendon_drives() stores to a
 * volatile block as a DAC would). The run lasts kPeriods periods, checks
 * that no period overran and no step faulted, prints a summary through
 * semihosting and exits with status 0 (1 on a failure).
 *
 * No heap, no stdio: everything is static, formatted by hand. */
#include <math.h>
#include <stdint.h>

#include "board.h"
#include "fingersmc/c/fingersmc.h"

enum { kPeriods = 200 };
#define LOOP_RATE_HZ 1000u

/* Controller storage: caller-provided, static (fingersmc.h). */
static fingersmc_smc_f controller;
static char init_error[256];

/* Set by the SysTick interrupt once per period, cleared by the loop. */
static volatile uint32_t period_ticks = 0;
void SysTick_Handler(void) { period_ticks = period_ticks + 1u; }

/* Stand-in for the tendon motor drives (a DAC or PWM block). */
static volatile float tendon_drive_N[6];

/* The reference: a smooth closing of each joint from 0 to its target over
 * 0.4 s (a quintic, zero rate and acceleration at both ends). */
static void reference_at(uint32_t k, fingersmc_reference_f* r) {
  static const float target_rad[3] = {0.6f, 0.9f, 0.5f};
  const float duration_s = 0.4f;
  float s = (float)k * 0.001f / duration_s;
  if (s > 1.0f) s = 1.0f;
  const float p = s * s * s * (10.0f + s * (-15.0f + 6.0f * s));
  const float dp = 30.0f * s * s * (1.0f - s) * (1.0f - s) / duration_s;
  const float ddp = 60.0f * s * (1.0f - s) * (1.0f - 2.0f * s) / (duration_s * duration_s);
  for (int i = 0; i < 3; ++i) {
    r->theta_rad[i] = target_rad[i] * p;
    r->omega_rad_s[i] = target_rad[i] * dp;
    r->alpha_rad_s2[i] = target_rad[i] * ddp;
  }
}

/* Stand-in for the encoder driver: the finger lags the reference by 1 ms. */
static void read_sensors(uint32_t k, fingersmc_state_f* x) {
  fingersmc_reference_f lagged;
  reference_at(k >= 1u ? k - 1u : 0u, &lagged);
  for (int i = 0; i < 3; ++i) {
    x->theta_rad[i] = lagged.theta_rad[i];
    x->omega_rad_s[i] = lagged.omega_rad_s[i];
  }
}

static void write_tendon_drives(const fingersmc_tendon_forces_f* f) {
  for (int i = 0; i < 3; ++i) {
    tendon_drive_N[i] = f->flexor_N[i];
    tendon_drive_N[3 + i] = f->extensor_N[i];
  }
}

static void write_uint(uint32_t v) {
  char text[12];
  int n = 11;
  text[n] = '\0';
  do {
    text[--n] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v != 0u && n > 0);
  board_write(text + n);
}

int main(void) {
  fingersmc_smc_options options;
  fingersmc_smc_options_default(&options); /* spec 7: the paper's gains at 1 kHz */
  if (fingersmc_smc_f_init(&controller, &options, init_error, sizeof init_error) != FINGERSMC_OK) {
    board_write("firmware_loop: ");
    board_write(init_error);
    board_write("\n");
    return 1;
  }
  fingersmc_state_f x;
  read_sensors(0u, &x);
  fingersmc_smc_f_reset(&controller, x.theta_rad);

  board_systick_periodic(BOARD_CPU_CLOCK_HZ / LOOP_RATE_HZ);
  uint32_t overruns = 0, not_ok = 0, handled = 0;
  float peak_force_N = 0.0f;
  while (handled < kPeriods) {
    while (period_ticks == handled) board_wait_for_interrupt();
    if (period_ticks != handled + 1u) ++overruns; /* a period was missed */
    const uint32_t k = handled;
    handled = period_ticks;

    fingersmc_reference_f r;
    float u_Nm[3];
    fingersmc_tendon_forces_f forces;
    read_sensors(k, &x);
    reference_at(k, &r);
    if (fingersmc_smc_f_step_tendons(&controller, &x, &r, u_Nm, &forces) != FINGERSMC_OK) ++not_ok;
    write_tendon_drives(&forces);
    for (int i = 0; i < 3; ++i) {
      peak_force_N = fmaxf(peak_force_N, fmaxf(forces.flexor_N[i], forces.extensor_N[i]));
    }
  }

  board_write("firmware_loop: periods ");
  write_uint(handled);
  board_write(", overruns ");
  write_uint(overruns);
  board_write(", steps not ok ");
  write_uint(not_ok);
  board_write(", faults ");
  write_uint(fingersmc_smc_f_fault_count(&controller));
  board_write(", peak tendon force ");
  write_uint((uint32_t)(peak_force_N * 1000.0f));
  board_write(" mN\n");
  /* A lagging finger needs flexor force; zero means the loop did nothing. */
  const int ok = overruns == 0u && not_ok == 0u && fingersmc_smc_f_fault_count(&controller) == 0u &&
                 peak_force_N > 0.0f && isfinite(peak_force_N);
  return ok ? 0 : 1;
}
