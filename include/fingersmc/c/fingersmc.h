/* SPDX-License-Identifier: BSD-3-Clause
 * fingersmc's C interface: the paper's sliding-mode controller (spec 5) and
 * the pull-only tendon allocation (spec 4) for firmware written in C.
 *
 * - Plain structs and float/double arrays, SI units with the unit in each
 *   name (spec 2), arrays of 3 indexed MCP, PIP, DIP.
 * - No heap: the caller provides the controller's storage (a struct of
 *   known size, for example a static variable), and validation writes its
 *   messages into a caller's char buffer.
 * - Two controller types: fingersmc_smc_f computes in float (firmware on
 *   a single-precision FPU), fingersmc_smc_d in double. Options are double.
 * - Names are snake_case with the prefix fingersmc_, the C convention; the
 *   C++ API (namespace fingersmc) is the reference for every formula.
 *
 * Typical use:
 *   static fingersmc_smc_f ctl;
 *   fingersmc_smc_options o;
 *   char err[256];
 *   fingersmc_smc_options_default(&o);
 *   if (fingersmc_smc_f_init(&ctl, &o, err, sizeof err) != FINGERSMC_OK) { report(err); }
 *   fingersmc_smc_f_reset(&ctl, theta0_rad);
 *   every dt_s: fingersmc_smc_f_step_tendons(&ctl, &state, &ref, u_Nm, &forces);
 * Requires C11 or C++11 (for the storage alignment). */
#ifndef FINGERSMC_C_FINGERSMC_H
#define FINGERSMC_C_FINGERSMC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#define FINGERSMC_C_ALIGNAS(n) alignas(n)
#else
#define FINGERSMC_C_ALIGNAS(n) _Alignas(n)
#endif

/** Number of joints (MCP, PIP, DIP) and of tendon pairs. */
#define FINGERSMC_JOINTS 3

/** Outcome of a call (values equal those of fingersmc::Status). */
typedef enum fingersmc_status {
  FINGERSMC_OK = 0,               /**< everything as asked */
  FINGERSMC_INVALID_ARGUMENT = 1, /**< an option or argument is out of its domain */
  FINGERSMC_CLIPPED = 2,          /**< a torque or force limit was active */
  FINGERSMC_SINGULAR = 3,         /**< a tendon lever arm vanished */
  FINGERSMC_NON_FINITE = 4        /**< an input was NaN, infinite or absurd; a safe output was held */
} fingersmc_status;

/** A short, stable name of a status ("ok", "clipped", ...). */
const char* fingersmc_status_string(fingersmc_status status);

/** The finger's physical parameters (spec 2; paper Table 1), SI units.
 * fingersmc_params_default() fills the paper's values. */
typedef struct fingersmc_params {
  double mass_kg[FINGERSMC_JOINTS];          /**< M_i: link masses */
  double inertia_kgm2[FINGERSMC_JOINTS];     /**< I_i: about the centre of mass, out of plane */
  double length_m[FINGERSMC_JOINTS];         /**< L_i: link lengths */
  double com_m[FINGERSMC_JOINTS];            /**< a, b, c: centre of mass from the proximal joint */
  double attach_m[FINGERSMC_JOINTS];         /**< a_i: tendon attachment from joint i, along the link */
  double diameter_m[FINGERSMC_JOINTS];       /**< t_i: link diameter at the attachment */
  double tendon_angle_rad[FINGERSMC_JOINTS]; /**< beta_i: tendon-to-link angle (10 deg) */
  double viscous_Nms[FINGERSMC_JOINTS];      /**< b_i: viscous friction on the relative joint rate */
  double gravity_mps2[2];                    /**< g in the base frame (0, -9.81) */
} fingersmc_params;

/** Filter discretization (spec 5). */
typedef enum fingersmc_filter_discretization {
  FINGERSMC_FILTER_ZERO_ORDER_HOLD = 0, /**< exact for a held input, p = exp(-dt/T) (default) */
  FINGERSMC_FILTER_BACKWARD_EULER = 1   /**< p = T / (T + dt) */
} fingersmc_filter_discretization;

/** Filter start at reset (spec 7). */
typedef enum fingersmc_filter_start {
  FINGERSMC_FILTER_START_GRAVITY = 0, /**< u_eq_hat and u_{-1} start at G(th(0)) (default) */
  FINGERSMC_FILTER_START_ZERO = 1     /**< cold start at 0 */
} fingersmc_filter_start;

/** Options of the sliding-mode controller, the fields of
 * fingersmc::SlidingModeController<Scalar>::Options flattened.
 * fingersmc_smc_options_default() fills the defaults noted here. */
typedef struct fingersmc_smc_options {
  double lambda_per_s[FINGERSMC_JOINTS];      /**< Lambda, sliding slopes [1/s]; 50 each (spec 7) */
  double gamma_per_s[FINGERSMC_JOINTS];       /**< Gamma, reaching gains [1/s]; (200, 400, 600) (Table 2) */
  double filter_tau_s;                        /**< T, equivalent-control filter [s]; 0.001; 0 = no filter */
  double dt_s;                                /**< sampling time [s]; 0.001 (1 kHz) */
  int discretization;                         /**< a fingersmc_filter_discretization; zero-order hold */
  int filter_start;                           /**< a fingersmc_filter_start; gravity */
  fingersmc_params model;                     /**< the controller's own model; Table 1 */
  double max_abs_angle_rad;                   /**< |theta_i| above this is a fault [rad]; 2 pi */
  double max_abs_rate_rad_s;                  /**< |omega_i| above this is a fault [rad/s]; 1000 */
  double max_abs_torque_Nm[FINGERSMC_JOINTS]; /**< |u_i| clamp [N m]; INFINITY (no limit) */
  double pretension_N;                        /**< minimum force on every tendon [N]; 0 */
  double max_flexor_N[FINGERSMC_JOINTS];      /**< flexor force limits [N]; INFINITY */
  double max_extensor_N[FINGERSMC_JOINTS];    /**< extensor force limits [N]; INFINITY */
} fingersmc_smc_options;

/** A measured state and a reference sample (spec 5, 6), float. */
typedef struct fingersmc_state_f {
  float theta_rad[FINGERSMC_JOINTS];   /**< measured joint angles */
  float omega_rad_s[FINGERSMC_JOINTS]; /**< measured joint rates */
} fingersmc_state_f;
typedef struct fingersmc_reference_f {
  float theta_rad[FINGERSMC_JOINTS];    /**< th_r */
  float omega_rad_s[FINGERSMC_JOINTS];  /**< th_r' */
  float alpha_rad_s2[FINGERSMC_JOINTS]; /**< th_r'' */
} fingersmc_reference_f;
typedef struct fingersmc_tendon_forces_f {
  float flexor_N[FINGERSMC_JOINTS];   /**< F_1..F_3, >= 0 */
  float extensor_N[FINGERSMC_JOINTS]; /**< F'_1..F'_3, >= 0 */
} fingersmc_tendon_forces_f;

/** The same in double. */
typedef struct fingersmc_state_d {
  double theta_rad[FINGERSMC_JOINTS];
  double omega_rad_s[FINGERSMC_JOINTS];
} fingersmc_state_d;
typedef struct fingersmc_reference_d {
  double theta_rad[FINGERSMC_JOINTS];
  double omega_rad_s[FINGERSMC_JOINTS];
  double alpha_rad_s2[FINGERSMC_JOINTS];
} fingersmc_reference_d;
typedef struct fingersmc_tendon_forces_d {
  double flexor_N[FINGERSMC_JOINTS];
  double extensor_N[FINGERSMC_JOINTS];
} fingersmc_tendon_forces_d;

/** Storage of a controller, provided by the caller (static, on the stack,
 * in a struct). Its content is private; the implementation checks at
 * compile time that the C++ controller fits. The sizes hold on every
 * target the library is built for (checked by a static_assert). */
#define FINGERSMC_SMC_F_STORAGE_BYTES 640
#define FINGERSMC_SMC_D_STORAGE_BYTES 1216
#define FINGERSMC_STORAGE_ALIGN 16
typedef struct fingersmc_smc_f {
  FINGERSMC_C_ALIGNAS(FINGERSMC_STORAGE_ALIGN) unsigned char storage_[FINGERSMC_SMC_F_STORAGE_BYTES];
} fingersmc_smc_f;
typedef struct fingersmc_smc_d {
  FINGERSMC_C_ALIGNAS(FINGERSMC_STORAGE_ALIGN) unsigned char storage_[FINGERSMC_SMC_D_STORAGE_BYTES];
} fingersmc_smc_d;

/** Fills the paper's Table 1 parameters (spec 2). */
void fingersmc_params_default(fingersmc_params* params);

/** Fills the default options (spec 7; noted at each field). */
void fingersmc_smc_options_default(fingersmc_smc_options* options);

/** Checks every option (in double). Returns the number of problems found
 * (0: valid). When error is not NULL, writes them into it as one line,
 * "field[index]: problem (got value)" separated by "; ", for example
 * "lambda_per_s[1]: must be positive and finite (got -3); model.mass_kg[0]:
 * must be positive (got 0)", always NUL-terminated and cut (ending in
 * "...") at error_size - 1 characters; "" when valid. A NULL options is
 * one problem. No heap, no stdio. */
int fingersmc_smc_options_validate(const fingersmc_smc_options* options, char* error, size_t error_size);

/** Builds a float controller in *controller from the options, validated as
 * fingersmc_smc_options_validate() does (and in float). On
 * FINGERSMC_INVALID_ARGUMENT the error buffer names the bad fields and
 * the controller is left in a state whose step() outputs zero torque with
 * the fault flag raised. Call fingersmc_smc_f_reset() before the first step
 * (or step() resets itself from the first measured angles). */
fingersmc_status fingersmc_smc_f_init(fingersmc_smc_f* controller, const fingersmc_smc_options* options,
                                      char* error, size_t error_size);

/** Starts a run at tick 0 from the measured angles (spec 7, filter start). */
void fingersmc_smc_f_reset(fingersmc_smc_f* controller, const float theta0_rad[FINGERSMC_JOINTS]);

/** One sample (spec 5): writes u_k [N m] into u_Nm. Returns FINGERSMC_OK,
 * FINGERSMC_CLIPPED (torque limit active), FINGERSMC_NON_FINITE (NaN,
 * infinite or absurd input: the previous output is held and the fault
 * flag raised) or FINGERSMC_INVALID_ARGUMENT (init failed, or a NULL
 * argument: u_Nm, when not NULL, is then 0). */
fingersmc_status fingersmc_smc_f_step(fingersmc_smc_f* controller, const fingersmc_state_f* state,
                                      const fingersmc_reference_f* reference, float u_Nm[FINGERSMC_JOINTS]);

/** step() plus the pull-only tendon allocation (spec 4), sharing the sines
 * and cosines between M(th) and the tendon map. forces may be NULL (they
 * are kept in the controller, see fingersmc_smc_f_tendon_forces()).
 * Returns the controller's status, or the allocation's when the controller
 * is ok and the allocation is not (clipped, singular). On a fault the
 * forces hold the pretension. */
fingersmc_status fingersmc_smc_f_step_tendons(fingersmc_smc_f* controller, const fingersmc_state_f* state,
                                              const fingersmc_reference_f* reference,
                                              float u_Nm[FINGERSMC_JOINTS],
                                              fingersmc_tendon_forces_f* forces);

/** The tendon forces of the last fingersmc_smc_f_step_tendons() [N]. */
void fingersmc_smc_f_tendon_forces(const fingersmc_smc_f* controller, fingersmc_tendon_forces_f* forces);
/** 1 when the last step faulted (bad input or invalid options), else 0. */
int fingersmc_smc_f_fault(const fingersmc_smc_f* controller);
/** Number of faulted steps since reset. */
uint32_t fingersmc_smc_f_fault_count(const fingersmc_smc_f* controller);
/** Steps since reset: the sample index k of the next step. */
uint32_t fingersmc_smc_f_tick(const fingersmc_smc_f* controller);
/** sigma_k [rad/s], u_eq_hat_k [N m] and u_k [N m] of the last step. */
void fingersmc_smc_f_sigma(const fingersmc_smc_f* controller, float sigma_rad_s[FINGERSMC_JOINTS]);
void fingersmc_smc_f_u_eq_hat(const fingersmc_smc_f* controller, float u_eq_hat_Nm[FINGERSMC_JOINTS]);
void fingersmc_smc_f_u(const fingersmc_smc_f* controller, float u_Nm[FINGERSMC_JOINTS]);

/** The same functions for the double controller. */
fingersmc_status fingersmc_smc_d_init(fingersmc_smc_d* controller, const fingersmc_smc_options* options,
                                      char* error, size_t error_size);
void fingersmc_smc_d_reset(fingersmc_smc_d* controller, const double theta0_rad[FINGERSMC_JOINTS]);
fingersmc_status fingersmc_smc_d_step(fingersmc_smc_d* controller, const fingersmc_state_d* state,
                                      const fingersmc_reference_d* reference, double u_Nm[FINGERSMC_JOINTS]);
fingersmc_status fingersmc_smc_d_step_tendons(fingersmc_smc_d* controller, const fingersmc_state_d* state,
                                              const fingersmc_reference_d* reference,
                                              double u_Nm[FINGERSMC_JOINTS],
                                              fingersmc_tendon_forces_d* forces);
void fingersmc_smc_d_tendon_forces(const fingersmc_smc_d* controller, fingersmc_tendon_forces_d* forces);
int fingersmc_smc_d_fault(const fingersmc_smc_d* controller);
uint32_t fingersmc_smc_d_fault_count(const fingersmc_smc_d* controller);
uint32_t fingersmc_smc_d_tick(const fingersmc_smc_d* controller);
void fingersmc_smc_d_sigma(const fingersmc_smc_d* controller, double sigma_rad_s[FINGERSMC_JOINTS]);
void fingersmc_smc_d_u_eq_hat(const fingersmc_smc_d* controller, double u_eq_hat_Nm[FINGERSMC_JOINTS]);
void fingersmc_smc_d_u(const fingersmc_smc_d* controller, double u_Nm[FINGERSMC_JOINTS]);

#ifdef __cplusplus
} /* extern "C" */
#endif

#undef FINGERSMC_C_ALIGNAS

#endif /* FINGERSMC_C_FINGERSMC_H */
