/* SPDX-License-Identifier: BSD-3-Clause
 * test_c_api: the C interface (include/fingersmc/c/fingersmc.h) called from
 * C11. Each check prints what failed; the exit status counts the failures.
 * - The C controller equals the C++ SlidingModeController run directly
 *   (cpp_reference.cpp) on the same inputs, float and double, with the
 *   default options and with a variant that touches every option group.
 * - sigma and the u_eq_hat recursion are recomputed here from spec 5.
 * - Faults, validation messages, NULL arguments and storage sizes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cpp_reference.h"
#include "fingersmc/c/fingersmc.h"

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

#define CHECK_CONTAINS(text, part)                                                                    \
  do {                                                                                                \
    if (strstr((text), (part)) == NULL) {                                                             \
      fprintf(stderr, "%s:%d: \"%s\" does not contain \"%s\"\n", __FILE__, __LINE__, (text), (part)); \
      ++failures;                                                                                     \
    }                                                                                                 \
  } while (0)

enum { kSamples = 600 };
static const double kDt = 0.001;

/* A closing-like reference, th_r,i = A_i (1 - cos(w t)), and a measured
 * state that lags it with a few tenths of a degree of error, so that sigma,
 * the filter and both tendon directions are exercised. */
static void make_trajectory(fingersmc_state_d* x, fingersmc_reference_d* r) {
  const double amplitude[3] = {0.5, 0.7, 0.4};
  const double w = 6.0;
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kDt;
    for (int i = 0; i < 3; ++i) {
      const double a = amplitude[i];
      r[k].theta_rad[i] = a * (1.0 - cos(w * t));
      r[k].omega_rad_s[i] = a * w * sin(w * t);
      r[k].alpha_rad_s2[i] = a * w * w * cos(w * t);
      const double err = 0.004 * sin(23.0 * t + i) * (1.0 + i);
      x[k].theta_rad[i] = r[k].theta_rad[i] - err;
      x[k].omega_rad_s[i] = r[k].omega_rad_s[i] - 23.0 * 0.004 * cos(23.0 * t + i) * (1.0 + i);
    }
  }
}

static void to_float(const fingersmc_state_d* xd, const fingersmc_reference_d* rd, fingersmc_state_f* xf,
                     fingersmc_reference_f* rf) {
  for (int k = 0; k < kSamples; ++k) {
    for (int i = 0; i < 3; ++i) {
      xf[k].theta_rad[i] = (float)xd[k].theta_rad[i];
      xf[k].omega_rad_s[i] = (float)xd[k].omega_rad_s[i];
      rf[k].theta_rad[i] = (float)rd[k].theta_rad[i];
      rf[k].omega_rad_s[i] = (float)rd[k].omega_rad_s[i];
      rf[k].alpha_rad_s2[i] = (float)rd[k].alpha_rad_s2[i];
    }
  }
}

static fingersmc_state_d xd[kSamples];
static fingersmc_reference_d rd[kSamples];
static fingersmc_state_f xf[kSamples];
static fingersmc_reference_f rf[kSamples];
static cref_sample_d want_d[kSamples];
static cref_sample_f want_f[kSamples];

/* The C layer against the C++ controller, double. Tolerance: 1e-13 of the
 * run's largest |u| (and 1e-13 of the largest force): both sides run the
 * same template instantiation on the same doubles, so they agree to a few
 * ulps at most (only code generation can differ); any wiring error
 * (swapped argument, lost option, float rounding) is >= 1e-7. */
static void check_double_against_cpp(int variant) {
  fingersmc_smc_options o;
  cref_c_options(variant, &o);
  static fingersmc_smc_d c; /* static: the storage is the caller's, no heap */
  char err[256];
  CHECK(fingersmc_smc_d_init(&c, &o, err, sizeof err) == FINGERSMC_OK);
  CHECK(strcmp(err, "") == 0);
  fingersmc_smc_d_reset(&c, xd[0].theta_rad);
  cref_run_d(variant, kSamples, xd, rd, want_d);
  double u_max = 0.0, f_max = 0.0, du = 0.0, df = 0.0;
  int statuses_equal = 1, clipped = 0;
  for (int k = 0; k < kSamples; ++k) {
    double u[3], sigma[3], ueq[3];
    fingersmc_tendon_forces_d f, f_kept;
    const fingersmc_status s = fingersmc_smc_d_step_tendons(&c, &xd[k], &rd[k], u, &f);
    fingersmc_smc_d_sigma(&c, sigma);
    fingersmc_smc_d_u_eq_hat(&c, ueq);
    fingersmc_smc_d_tendon_forces(&c, &f_kept);
    statuses_equal &= (int)s == want_d[k].status && fingersmc_smc_d_fault(&c) == want_d[k].fault;
    clipped += s == FINGERSMC_CLIPPED;
    for (int i = 0; i < 3; ++i) {
      u_max = fmax(u_max, fabs(want_d[k].u_Nm[i]));
      f_max = fmax(f_max, fmax(want_d[k].flexor_N[i], want_d[k].extensor_N[i]));
      du = fmax(du, fabs(u[i] - want_d[k].u_Nm[i]));
      du = fmax(du, fabs(ueq[i] - want_d[k].u_eq_hat_Nm[i]));
      df = fmax(df, fabs(f.flexor_N[i] - want_d[k].flexor_N[i]));
      df = fmax(df, fabs(f.extensor_N[i] - want_d[k].extensor_N[i]));
      df = fmax(df, fabs(f_kept.flexor_N[i] - f.flexor_N[i]) + fabs(f_kept.extensor_N[i] - f.extensor_N[i]));
      CHECK(fabs(sigma[i] - want_d[k].sigma_rad_s[i]) <= 1e-12 * (1.0 + fabs(sigma[i])));
    }
  }
  CHECK(u_max > 1e-4); /* the run does something */
  CHECK(du <= 1e-13 * u_max);
  CHECK(df <= 1e-13 * f_max);
  CHECK(statuses_equal);
  CHECK(fingersmc_smc_d_tick(&c) == kSamples);
  /* The variant's 2e-3 N m limit and 0.8 N force limit must be active. */
  if (variant == CREF_VARIANT) CHECK(clipped > 0);
  if (du > 1e-13 * u_max || df > 1e-13 * f_max)
    fprintf(stderr, "double variant %d: |du| %.3g, |dF| %.3g (max |u| %.3g, max F %.3g)\n", variant, du, df,
            u_max, f_max);
}

/* The same in float. Tolerance: 1e-5 of the largest |u| and force: the
 * two sides are the same float code, which agree to a few ulps, and the
 * filter's open-loop recursion (u_eq_hat sums past corrections) can add up
 * ulp-level differences over the 600 steps; a wiring error is >= 1e-2. */
static void check_float_against_cpp(int variant) {
  fingersmc_smc_options o;
  cref_c_options(variant, &o);
  static fingersmc_smc_f c;
  char err[256];
  CHECK(fingersmc_smc_f_init(&c, &o, err, sizeof err) == FINGERSMC_OK);
  fingersmc_smc_f_reset(&c, xf[0].theta_rad);
  cref_run_f(variant, kSamples, xf, rf, want_f);
  double u_max = 0.0, f_max = 0.0, du = 0.0, df = 0.0;
  int statuses_equal = 1;
  for (int k = 0; k < kSamples; ++k) {
    float u[3];
    fingersmc_tendon_forces_f f;
    const fingersmc_status s = fingersmc_smc_f_step_tendons(&c, &xf[k], &rf[k], u, &f);
    statuses_equal &= (int)s == want_f[k].status;
    for (int i = 0; i < 3; ++i) {
      u_max = fmax(u_max, fabs(want_f[k].u_Nm[i]));
      f_max = fmax(f_max, fmax(want_f[k].flexor_N[i], want_f[k].extensor_N[i]));
      du = fmax(du, fabs((double)u[i] - (double)want_f[k].u_Nm[i]));
      df = fmax(df, fabs((double)f.flexor_N[i] - (double)want_f[k].flexor_N[i]));
      df = fmax(df, fabs((double)f.extensor_N[i] - (double)want_f[k].extensor_N[i]));
    }
  }
  CHECK(u_max > 1e-4);
  CHECK(du <= 1e-5 * u_max);
  CHECK(df <= 1e-5 * f_max);
  CHECK(statuses_equal);
  if (du > 1e-5 * u_max || df > 1e-5 * f_max)
    fprintf(stderr, "float variant %d: |du| %.3g, |dF| %.3g\n", variant, du, df);
}

/* spec 5 recomputed here, independently of the C++ code: sigma_k =
 * Lambda (th_r - th) + (th_r' - th'), u_eq_hat_k = p u_eq_hat_{k-1} + (1 - p)
 * u_{k-1} with p = exp(-dt/T). Tolerance 1e-12 relative (double, a handful
 * of operations on O(1) numbers). Tendon forces: pull-only (spec 4), each
 * >= 0 and the idle one of a pair at the pretension (0). */
static void check_spec5_formulas(void) {
  fingersmc_smc_options o;
  fingersmc_smc_options_default(&o);
  o.filter_start = FINGERSMC_FILTER_START_ZERO;
  static fingersmc_smc_d c;
  CHECK(fingersmc_smc_d_init(&c, &o, NULL, 0) == FINGERSMC_OK);
  fingersmc_smc_d_reset(&c, xd[0].theta_rad);
  const double p = exp(-o.dt_s / o.filter_tau_s);
  double ueq_prev[3] = {0, 0, 0}, u_prev[3] = {0, 0, 0}; /* cold start: both 0 */
  int flexing = 0, extending = 0;
  for (int k = 0; k < kSamples; ++k) {
    double u[3], sigma[3], ueq[3];
    fingersmc_tendon_forces_d f;
    CHECK(fingersmc_smc_d_step_tendons(&c, &xd[k], &rd[k], u, &f) == FINGERSMC_OK);
    fingersmc_smc_d_sigma(&c, sigma);
    fingersmc_smc_d_u_eq_hat(&c, ueq);
    for (int i = 0; i < 3; ++i) {
      const double s = o.lambda_per_s[i] * (rd[k].theta_rad[i] - xd[k].theta_rad[i]) +
                       (rd[k].omega_rad_s[i] - xd[k].omega_rad_s[i]);
      CHECK(fabs(sigma[i] - s) <= 1e-12 * (1.0 + fabs(s)));
      const double e = p * ueq_prev[i] + (1.0 - p) * u_prev[i];
      CHECK(fabs(ueq[i] - e) <= 1e-12 * (1e-3 + fabs(e)));
      CHECK(f.flexor_N[i] >= 0.0 && f.extensor_N[i] >= 0.0);
      CHECK(f.flexor_N[i] == 0.0 || f.extensor_N[i] == 0.0);
      flexing += f.flexor_N[i] > 0.0;
      extending += f.extensor_N[i] > 0.0;
      ueq_prev[i] = ueq[i];
      u_prev[i] = u[i];
    }
  }
  CHECK(flexing > 0 && extending > 0); /* both directions exercised */
}

/* A NaN, an infinity or an absurd state: the output is held (finite), the
 * fault flag is raised and counted, and the next good sample clears it. */
static void check_fault_handling(void) {
  fingersmc_smc_options o;
  fingersmc_smc_options_default(&o);
  static fingersmc_smc_f c;
  CHECK(fingersmc_smc_f_init(&c, &o, NULL, 0) == FINGERSMC_OK);
  fingersmc_smc_f_reset(&c, xf[0].theta_rad);
  float u_good[3], u[3];
  CHECK(fingersmc_smc_f_step(&c, &xf[0], &rf[0], u_good) == FINGERSMC_OK);
  CHECK(fingersmc_smc_f_fault(&c) == 0);
  fingersmc_state_f bad = xf[1];
  bad.theta_rad[1] = NAN;
  CHECK(fingersmc_smc_f_step(&c, &bad, &rf[1], u) == FINGERSMC_NON_FINITE);
  CHECK(fingersmc_smc_f_fault(&c) == 1);
  for (int i = 0; i < 3; ++i) CHECK(u[i] == u_good[i]);
  bad = xf[1];
  bad.omega_rad_s[0] = INFINITY;
  fingersmc_tendon_forces_f f;
  CHECK(fingersmc_smc_f_step_tendons(&c, &bad, &rf[1], u, &f) == FINGERSMC_NON_FINITE);
  for (int i = 0; i < 3; ++i) CHECK(u[i] == u_good[i] && f.flexor_N[i] == 0.0f && f.extensor_N[i] == 0.0f);
  bad = xf[1];
  bad.theta_rad[2] = 100.0f; /* 100 rad: no finger posture */
  CHECK(fingersmc_smc_f_step(&c, &bad, &rf[1], u) == FINGERSMC_NON_FINITE);
  CHECK(fingersmc_smc_f_fault_count(&c) == 3);
  CHECK(fingersmc_smc_f_step(&c, &xf[1], &rf[1], u) == FINGERSMC_OK);
  CHECK(fingersmc_smc_f_fault(&c) == 0);
  for (int i = 0; i < 3; ++i) CHECK(isfinite(u[i]));
  CHECK(strcmp(fingersmc_status_string(FINGERSMC_NON_FINITE), "non_finite") == 0);
}

/* Validation names each bad field with its index and value, in one line. */
static void check_validation_messages(void) {
  fingersmc_smc_options o;
  char err[512];
  fingersmc_smc_options_default(&o);
  CHECK(fingersmc_smc_options_validate(&o, err, sizeof err) == 0);
  CHECK(strcmp(err, "") == 0);

  o.lambda_per_s[1] = -3.0;
  o.model.mass_kg[0] = 0.0;
  o.dt_s = NAN;
  o.discretization = 7;
  o.filter_tau_s = -0.00025;
  o.max_abs_rate_rad_s = -123456789.0;
  CHECK(fingersmc_smc_options_validate(&o, err, sizeof err) == 6);
  CHECK_CONTAINS(err, "lambda_per_s[1]: must be positive and finite (got -3)");
  CHECK_CONTAINS(err, "model.mass_kg[0]: must be positive (got 0)");
  CHECK_CONTAINS(err, "dt_s: must be positive and finite (got nan)");
  CHECK_CONTAINS(err, "discretization: must be 0 (zero-order hold) or 1 (backward Euler) (got 7)");
  CHECK_CONTAINS(err, "filter_tau_s: must be finite and not negative (got -0.00025)");
  CHECK_CONTAINS(err, "max_abs_rate_rad_s: must be positive (got -1.23457e+08)");
  CHECK(strchr(err, '\n') == NULL); /* one line */

  /* A small buffer: cut, NUL-terminated, ending in "...". */
  char small[16];
  memset(small, 'x', sizeof small);
  CHECK(fingersmc_smc_options_validate(&o, small, sizeof small) == 6);
  CHECK(strlen(small) == sizeof small - 1);
  CHECK(strcmp(small + strlen(small) - 3, "...") == 0);
  CHECK(fingersmc_smc_options_validate(&o, NULL, 0) == 6);
  CHECK(fingersmc_smc_options_validate(NULL, err, sizeof err) == 1);
  CHECK_CONTAINS(err, "options: must not be NULL");

  /* Valid in double, not in float: 1e-50 s underflows to 0 as a float. */
  fingersmc_smc_options_default(&o);
  o.dt_s = 1e-50;
  o.filter_tau_s = 0.0;
  CHECK(fingersmc_smc_options_validate(&o, err, sizeof err) == 0);
  static fingersmc_smc_f cf;
  CHECK(fingersmc_smc_f_init(&cf, &o, err, sizeof err) == FINGERSMC_INVALID_ARGUMENT);
  CHECK_CONTAINS(err, "dt_s: must be positive and finite (got 0)");
  /* An invalid controller faults with zero torque on every step. */
  float u[3] = {1, 1, 1};
  CHECK(fingersmc_smc_f_step(&cf, &xf[0], &rf[0], u) == FINGERSMC_INVALID_ARGUMENT);
  CHECK(u[0] == 0.0f && u[1] == 0.0f && u[2] == 0.0f);
  CHECK(fingersmc_smc_f_fault(&cf) == 1);
}

/* Storage that was never initialized (a zeroed static) and NULL arguments
 * are refused, never dereferenced as a controller. */
static void check_uninitialized_and_null(void) {
  static fingersmc_smc_f never; /* zero-initialized */
  float u[3] = {1, 1, 1};
  CHECK(fingersmc_smc_f_step(&never, &xf[0], &rf[0], u) == FINGERSMC_INVALID_ARGUMENT);
  CHECK(u[0] == 0.0f && u[1] == 0.0f && u[2] == 0.0f);
  CHECK(fingersmc_smc_f_fault(&never) == 1);
  CHECK(fingersmc_smc_f_step(NULL, &xf[0], &rf[0], u) == FINGERSMC_INVALID_ARGUMENT);
  fingersmc_smc_options o;
  fingersmc_smc_options_default(&o);
  char err[64];
  CHECK(fingersmc_smc_d_init(NULL, &o, err, sizeof err) == FINGERSMC_INVALID_ARGUMENT);
  CHECK_CONTAINS(err, "controller: must not be NULL");
  static fingersmc_smc_f c;
  CHECK(fingersmc_smc_f_init(&c, &o, NULL, 0) == FINGERSMC_OK);
  CHECK(fingersmc_smc_f_step(&c, NULL, &rf[0], u) == FINGERSMC_INVALID_ARGUMENT);
}

/* The defaults are the paper's (spec 2, 7), and the storage is what the
 * header says it is. */
static void check_defaults_and_sizes(void) {
  fingersmc_smc_options o;
  fingersmc_smc_options_default(&o);
  CHECK(o.model.mass_kg[0] == 0.0090 && o.model.mass_kg[1] == 0.0032 && o.model.mass_kg[2] == 0.0010);
  CHECK(o.model.inertia_kgm2[2] == 2.3656e-8);
  CHECK(o.model.length_m[0] == 0.038 && o.model.attach_m[1] == 0.0038 && o.model.diameter_m[2] == 0.0075);
  CHECK(fabs(o.model.tendon_angle_rad[1] - 10.0 * 3.14159265358979323846 / 180.0) < 1e-15);
  CHECK(o.model.gravity_mps2[0] == 0.0 && o.model.gravity_mps2[1] == -9.81);
  CHECK(o.gamma_per_s[0] == 200.0 && o.gamma_per_s[1] == 400.0 && o.gamma_per_s[2] == 600.0);
  CHECK(o.lambda_per_s[2] == 50.0 && o.filter_tau_s == 0.001 && o.dt_s == 0.001);
  CHECK(o.discretization == FINGERSMC_FILTER_ZERO_ORDER_HOLD &&
        o.filter_start == FINGERSMC_FILTER_START_GRAVITY);
  CHECK(isinf(o.max_abs_torque_Nm[0]) && o.pretension_N == 0.0);
  CHECK(sizeof(fingersmc_smc_f) == FINGERSMC_SMC_F_STORAGE_BYTES);
  CHECK(sizeof(fingersmc_smc_d) == FINGERSMC_SMC_D_STORAGE_BYTES);
  CHECK(_Alignof(fingersmc_smc_d) == FINGERSMC_STORAGE_ALIGN);
}

int main(void) {
  make_trajectory(xd, rd);
  to_float(xd, rd, xf, rf);
  check_defaults_and_sizes();
  check_double_against_cpp(CREF_DEFAULTS);
  check_double_against_cpp(CREF_VARIANT);
  check_float_against_cpp(CREF_DEFAULTS);
  check_float_against_cpp(CREF_VARIANT);
  check_spec5_formulas();
  check_fault_handling();
  check_validation_messages();
  check_uninitialized_and_null();
  if (failures > 0) {
    fprintf(stderr, "test_c_api: %d check(s) failed\n", failures);
    return 1;
  }
  printf("test_c_api: all checks passed\n");
  return 0;
}
