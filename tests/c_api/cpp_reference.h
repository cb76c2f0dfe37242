/* SPDX-License-Identifier: BSD-3-Clause
 * The C++ side of test_c_api: the same runs done directly with
 * fingersmc::SlidingModeController (no C layer), for the C test to compare. */
#ifndef FINGERSMC_TESTS_C_API_CPP_REFERENCE_H
#define FINGERSMC_TESTS_C_API_CPP_REFERENCE_H

#include "fingersmc/c/fingersmc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which options both sides use: 0 the defaults; 1 a variant touching every
 * group (slopes, backward Euler, cold start, torque limit, pretension, force
 * limit, a heavier model), set on the C++ side with the C++ Options. */
enum { CREF_DEFAULTS = 0, CREF_VARIANT = 1 };

/** Sets the C options of a variant, as the C side sees them. */
void cref_c_options(int variant, fingersmc_smc_options* options);

/** One recorded sample of the C++ controller. */
typedef struct cref_sample_f {
  float u_Nm[3], sigma_rad_s[3], u_eq_hat_Nm[3], flexor_N[3], extensor_N[3];
  int status, fault;
} cref_sample_f;
typedef struct cref_sample_d {
  double u_Nm[3], sigma_rad_s[3], u_eq_hat_Nm[3], flexor_N[3], extensor_N[3];
  int status, fault;
} cref_sample_d;

/** Runs SlidingModeController<float> / <double> (reset from states[0],
 * then step() with forces) over n samples and records each. */
void cref_run_f(int variant, int n, const fingersmc_state_f* states, const fingersmc_reference_f* refs,
                cref_sample_f* out);
void cref_run_d(int variant, int n, const fingersmc_state_d* states, const fingersmc_reference_d* refs,
                cref_sample_d* out);

#ifdef __cplusplus
}
#endif

#endif
