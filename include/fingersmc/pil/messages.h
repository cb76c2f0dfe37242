/* SPDX-License-Identifier: BSD-3-Clause
 * Payloads of the processor-in-the-loop messages (protocol.h holds the
 * framing; docs/embedded.md, "Processor-in-the-loop", the tables). Reals
 * travel as IEEE-754 binary32 bit patterns (the reference's as binary64),
 * little-endian, in the order of the struct fields below; arrays index the joints MCP, PIP, DIP. Each
 * encoder fills exactly FINGERSMC_PIL_<TYPE>_BYTES; each decoder reads them
 * from a payload that fingersmc_pil_frame_decode has length-checked. */
#ifndef FINGERSMC_PIL_MESSAGES_H
#define FINGERSMC_PIL_MESSAGES_H

#include "fingersmc/pil/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Scalar types a firmware can compute in (handshake). */
enum { FINGERSMC_PIL_SCALAR_FLOAT32 = 1, FINGERSMC_PIL_SCALAR_FLOAT64 = 2 };
/** Why the firmware sent a handshake: it booted, or a HELLO asked. */
enum { FINGERSMC_PIL_CAUSE_BOOT = 0, FINGERSMC_PIL_CAUSE_HELLO = 1 };
/** Controller kinds of the options message; the handshake's `controllers`
 * has bit (1 << kind) set for each kind the firmware runs as a C++ class,
 * and bit (1 << (FINGERSMC_PIL_C_INTERFACE_BIT + kind)) for each it also
 * runs through the C interface. */
#define FINGERSMC_PIL_C_INTERFACE_BIT 16
enum {
  FINGERSMC_PIL_CONTROLLER_SMC = 1,       /**< the paper's SMC, SlidingModeController */
  FINGERSMC_PIL_CONTROLLER_SMC_MODEL = 2, /**< reserved: ModelSlidingModeController */
  FINGERSMC_PIL_CONTROLLER_CTC = 3,       /**< reserved: ComputedTorqueController */
  FINGERSMC_PIL_CONTROLLER_PID = 4        /**< reserved: PidController */
};
/** Which interface of the controller the firmware runs (options byte 3). */
enum {
  FINGERSMC_PIL_INTERFACE_CPP = 0, /**< the C++ class template, in the firmware's scalar type */
  FINGERSMC_PIL_INTERFACE_C = 1    /**< the C interface (fingersmc_smc_f, include/fingersmc/c/fingersmc.h) */
};
/** Codes of the error message: why the firmware rejected a frame. */
enum {
  FINGERSMC_PIL_ERROR_BAD_COBS = 1,
  FINGERSMC_PIL_ERROR_BAD_LENGTH = 2,
  FINGERSMC_PIL_ERROR_BAD_CRC = 3,
  FINGERSMC_PIL_ERROR_UNKNOWN_TYPE = 4,
  FINGERSMC_PIL_ERROR_TOO_LONG = 5,
  FINGERSMC_PIL_ERROR_NOT_CONFIGURED =
      6, /**< a state or reset before valid options, a state before a reference */
  FINGERSMC_PIL_ERROR_INVALID_OPTIONS = 7,  /**< the controller's validate() refused them */
  FINGERSMC_PIL_ERROR_UNSUPPORTED_KIND = 8, /**< a controller kind this image does not run */
  FINGERSMC_PIL_ERROR_UNEXPECTED_TYPE = 9,  /**< a firmware -> host type sent to the firmware */
  FINGERSMC_PIL_ERROR_INVALID_REFERENCE =
      10 /**< the reference's order, times or coefficients are out of range */
};

/** Controller-specific slots of the options message. SMC: lambda_per_s[3],
 * gamma_per_s[3], filter_tau_s, then zeros. */
#define FINGERSMC_PIL_GAIN_SLOTS 16

typedef struct {
  uint16_t version; /**< the protocol version the host speaks */
} fingersmc_pil_hello;

typedef struct {
  uint16_t version;        /**< FINGERSMC_PIL_VERSION of the firmware */
  uint8_t scalar;          /**< FINGERSMC_PIL_SCALAR_* of its controller */
  uint8_t cause;           /**< FINGERSMC_PIL_CAUSE_* */
  uint32_t build_id;       /**< identifies the image (its source revision) */
  uint32_t controllers;    /**< bit (1 << kind) per controller kind it runs */
  uint32_t options_digest; /**< digest of the options it runs now (defaults after boot) */
} fingersmc_pil_handshake;

/** The options of one controller; the common part is that of every
 * fingersmc controller (ControllerBase). */
typedef struct {
  uint8_t controller;     /**< FINGERSMC_PIL_CONTROLLER_* */
  uint8_t discretization; /**< FilterDiscretization: 0 zero-order hold, 1 backward Euler */
  uint8_t filter_start;   /**< FilterStart: 0 gravity, 1 zero */
  uint8_t interface;      /**< FINGERSMC_PIL_INTERFACE_* */
  float dt_s;
  float mass_kg[3], inertia_kgm2[3], length_m[3], com_m[3], attach_m[3], diameter_m[3];
  float tendon_angle_rad[3], viscous_Nms[3], gravity_mps2[2];
  float max_abs_angle_rad, max_abs_rate_rad_s, max_abs_torque_Nm[3];
  float pretension_N, max_flexor_N[3], max_extensor_N[3];
  float gains[FINGERSMC_PIL_GAIN_SLOTS];
} fingersmc_pil_options;

/** Coefficients per joint in the reference message: powers 0..10. */
#define FINGERSMC_PIL_REFERENCE_COEFFS 11

/** One measurement; the firmware evaluates the reference itself at
 * t_k = k dt_s from the reference message, so each sample's frame carries
 * only what the host alone knows. */
typedef struct {
  uint32_t k; /**< sample index */
  float theta_rad[3], omega_rad_s[3];
} fingersmc_pil_state;

/** The reference trajectory (fingersmc::PolynomialReference<double>) and
 * the sample period, in double: the firmware evaluates it at t_k = k dt_s
 * in double and rounds the sample to float, as the host's float loop does,
 * so its reference is the host's to the bit. */
typedef struct {
  uint8_t order; /**< polynomial order, 0..10 */
  double dt_s;   /**< sample period [s] */
  double t_begin_s, t_end_s, t_mid_s, half_span_s;
  double coeffs[3][FINGERSMC_PIL_REFERENCE_COEFFS]; /**< [joint][power], rad */
} fingersmc_pil_reference;

typedef struct {
  uint32_t digest; /**< fingersmc_pil_reference_digest of the reference as the firmware holds it */
} fingersmc_pil_reference_ack;

typedef struct {
  float theta0_rad[3];
} fingersmc_pil_reset;

typedef struct {
  uint32_t digest; /**< fingersmc_pil_options_digest of the options as the firmware runs them */
} fingersmc_pil_options_ack;

typedef struct {
  uint32_t k; /**< the sample this answers */
  float u_Nm[3], flexor_N[3], extensor_N[3], sigma_rad_s[3], u_eq_hat_Nm[3];
  uint8_t status;            /**< fingersmc Status of the step */
  uint8_t allocation_status; /**< fingersmc Status of the tendon allocation */
  uint8_t fault;             /**< 1 when the step faulted (bad measurement) */
  uint32_t fault_count;      /**< faulted steps since the options were set */
  uint32_t step_ticks;       /**< duration of the step, in the firmware's tick (SysTick clocks) */
} fingersmc_pil_command;

typedef struct {
  uint8_t code;          /**< FINGERSMC_PIL_ERROR_* */
  uint8_t rejected_type; /**< type of the rejected frame (0 when unknown) */
  uint16_t rejected_seq; /**< its seq (0 when unknown) */
  uint32_t detail;       /**< code-specific (e.g. the options' first bad field index) */
  char text[32];         /**< NUL-padded description */
} fingersmc_pil_error;

static inline void fingersmc_pil_encode_hello(const fingersmc_pil_hello* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u16(p, &at, m->version);
  fingersmc_pil_put_u16(p, &at, 0u);
}
static inline void fingersmc_pil_decode_hello(const uint8_t* p, fingersmc_pil_hello* m) {
  size_t at = 0;
  m->version = fingersmc_pil_get_u16(p, &at);
}

static inline void fingersmc_pil_encode_handshake(const fingersmc_pil_handshake* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u16(p, &at, m->version);
  fingersmc_pil_put_u8(p, &at, m->scalar);
  fingersmc_pil_put_u8(p, &at, m->cause);
  fingersmc_pil_put_u32(p, &at, m->build_id);
  fingersmc_pil_put_u32(p, &at, m->controllers);
  fingersmc_pil_put_u32(p, &at, m->options_digest);
}
static inline void fingersmc_pil_decode_handshake(const uint8_t* p, fingersmc_pil_handshake* m) {
  size_t at = 0;
  m->version = fingersmc_pil_get_u16(p, &at);
  m->scalar = fingersmc_pil_get_u8(p, &at);
  m->cause = fingersmc_pil_get_u8(p, &at);
  m->build_id = fingersmc_pil_get_u32(p, &at);
  m->controllers = fingersmc_pil_get_u32(p, &at);
  m->options_digest = fingersmc_pil_get_u32(p, &at);
}

/** The options' bytes: controller, discretization, filter_start,
 * interface, then the 55 reals in field order (dt_s, the model's 26, the
 * safety limits' 5, the allocation's 7, the 16 gain slots). */
static inline void fingersmc_pil_encode_options(const fingersmc_pil_options* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u8(p, &at, m->controller);
  fingersmc_pil_put_u8(p, &at, m->discretization);
  fingersmc_pil_put_u8(p, &at, m->filter_start);
  fingersmc_pil_put_u8(p, &at, m->interface);
  fingersmc_pil_put_f32(p, &at, m->dt_s);
  fingersmc_pil_put_f32s(p, &at, m->mass_kg, 3);
  fingersmc_pil_put_f32s(p, &at, m->inertia_kgm2, 3);
  fingersmc_pil_put_f32s(p, &at, m->length_m, 3);
  fingersmc_pil_put_f32s(p, &at, m->com_m, 3);
  fingersmc_pil_put_f32s(p, &at, m->attach_m, 3);
  fingersmc_pil_put_f32s(p, &at, m->diameter_m, 3);
  fingersmc_pil_put_f32s(p, &at, m->tendon_angle_rad, 3);
  fingersmc_pil_put_f32s(p, &at, m->viscous_Nms, 3);
  fingersmc_pil_put_f32s(p, &at, m->gravity_mps2, 2);
  fingersmc_pil_put_f32(p, &at, m->max_abs_angle_rad);
  fingersmc_pil_put_f32(p, &at, m->max_abs_rate_rad_s);
  fingersmc_pil_put_f32s(p, &at, m->max_abs_torque_Nm, 3);
  fingersmc_pil_put_f32(p, &at, m->pretension_N);
  fingersmc_pil_put_f32s(p, &at, m->max_flexor_N, 3);
  fingersmc_pil_put_f32s(p, &at, m->max_extensor_N, 3);
  fingersmc_pil_put_f32s(p, &at, m->gains, FINGERSMC_PIL_GAIN_SLOTS);
}
static inline void fingersmc_pil_decode_options(const uint8_t* p, fingersmc_pil_options* m) {
  size_t at = 0;
  m->controller = fingersmc_pil_get_u8(p, &at);
  m->discretization = fingersmc_pil_get_u8(p, &at);
  m->filter_start = fingersmc_pil_get_u8(p, &at);
  m->interface = fingersmc_pil_get_u8(p, &at);
  m->dt_s = fingersmc_pil_get_f32(p, &at);
  fingersmc_pil_get_f32s(p, &at, m->mass_kg, 3);
  fingersmc_pil_get_f32s(p, &at, m->inertia_kgm2, 3);
  fingersmc_pil_get_f32s(p, &at, m->length_m, 3);
  fingersmc_pil_get_f32s(p, &at, m->com_m, 3);
  fingersmc_pil_get_f32s(p, &at, m->attach_m, 3);
  fingersmc_pil_get_f32s(p, &at, m->diameter_m, 3);
  fingersmc_pil_get_f32s(p, &at, m->tendon_angle_rad, 3);
  fingersmc_pil_get_f32s(p, &at, m->viscous_Nms, 3);
  fingersmc_pil_get_f32s(p, &at, m->gravity_mps2, 2);
  m->max_abs_angle_rad = fingersmc_pil_get_f32(p, &at);
  m->max_abs_rate_rad_s = fingersmc_pil_get_f32(p, &at);
  fingersmc_pil_get_f32s(p, &at, m->max_abs_torque_Nm, 3);
  m->pretension_N = fingersmc_pil_get_f32(p, &at);
  fingersmc_pil_get_f32s(p, &at, m->max_flexor_N, 3);
  fingersmc_pil_get_f32s(p, &at, m->max_extensor_N, 3);
  fingersmc_pil_get_f32s(p, &at, m->gains, FINGERSMC_PIL_GAIN_SLOTS);
}

/** The options' digest: CRC-32 over their encoded bytes, so host and
 * firmware agree exactly when every field has the same bit pattern. */
static inline uint32_t fingersmc_pil_options_digest(const fingersmc_pil_options* m) {
  uint8_t p[FINGERSMC_PIL_OPTIONS_BYTES];
  fingersmc_pil_encode_options(m, p);
  return fingersmc_pil_crc32(p, sizeof p);
}

static inline void fingersmc_pil_encode_state(const fingersmc_pil_state* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u32(p, &at, m->k);
  fingersmc_pil_put_f32s(p, &at, m->theta_rad, 3);
  fingersmc_pil_put_f32s(p, &at, m->omega_rad_s, 3);
}
static inline void fingersmc_pil_decode_state(const uint8_t* p, fingersmc_pil_state* m) {
  size_t at = 0;
  m->k = fingersmc_pil_get_u32(p, &at);
  fingersmc_pil_get_f32s(p, &at, m->theta_rad, 3);
  fingersmc_pil_get_f32s(p, &at, m->omega_rad_s, 3);
}

/** The reference's bytes: order, three zero bytes, then the 38 doubles in
 * field order (dt_s, t_begin_s, t_end_s, t_mid_s, half_span_s, the
 * coefficients joint by joint). */
static inline void fingersmc_pil_encode_reference(const fingersmc_pil_reference* m, uint8_t* p) {
  size_t at = 0;
  int i;
  fingersmc_pil_put_u8(p, &at, m->order);
  for (i = 0; i < 3; ++i) fingersmc_pil_put_u8(p, &at, 0u);
  fingersmc_pil_put_f64(p, &at, m->dt_s);
  fingersmc_pil_put_f64(p, &at, m->t_begin_s);
  fingersmc_pil_put_f64(p, &at, m->t_end_s);
  fingersmc_pil_put_f64(p, &at, m->t_mid_s);
  fingersmc_pil_put_f64(p, &at, m->half_span_s);
  for (i = 0; i < 3; ++i) fingersmc_pil_put_f64s(p, &at, m->coeffs[i], FINGERSMC_PIL_REFERENCE_COEFFS);
}
static inline void fingersmc_pil_decode_reference(const uint8_t* p, fingersmc_pil_reference* m) {
  size_t at = 4;
  int i;
  m->order = p[0];
  m->dt_s = fingersmc_pil_get_f64(p, &at);
  m->t_begin_s = fingersmc_pil_get_f64(p, &at);
  m->t_end_s = fingersmc_pil_get_f64(p, &at);
  m->t_mid_s = fingersmc_pil_get_f64(p, &at);
  m->half_span_s = fingersmc_pil_get_f64(p, &at);
  for (i = 0; i < 3; ++i) fingersmc_pil_get_f64s(p, &at, m->coeffs[i], FINGERSMC_PIL_REFERENCE_COEFFS);
}

/** The reference's digest: CRC-32 over its encoded bytes. */
static inline uint32_t fingersmc_pil_reference_digest(const fingersmc_pil_reference* m) {
  uint8_t p[FINGERSMC_PIL_REFERENCE_BYTES];
  fingersmc_pil_encode_reference(m, p);
  return fingersmc_pil_crc32(p, sizeof p);
}

static inline void fingersmc_pil_encode_reference_ack(const fingersmc_pil_reference_ack* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u32(p, &at, m->digest);
}
static inline void fingersmc_pil_decode_reference_ack(const uint8_t* p, fingersmc_pil_reference_ack* m) {
  size_t at = 0;
  m->digest = fingersmc_pil_get_u32(p, &at);
}

static inline void fingersmc_pil_encode_reset(const fingersmc_pil_reset* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_f32s(p, &at, m->theta0_rad, 3);
}
static inline void fingersmc_pil_decode_reset(const uint8_t* p, fingersmc_pil_reset* m) {
  size_t at = 0;
  fingersmc_pil_get_f32s(p, &at, m->theta0_rad, 3);
}

static inline void fingersmc_pil_encode_options_ack(const fingersmc_pil_options_ack* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u32(p, &at, m->digest);
}
static inline void fingersmc_pil_decode_options_ack(const uint8_t* p, fingersmc_pil_options_ack* m) {
  size_t at = 0;
  m->digest = fingersmc_pil_get_u32(p, &at);
}

static inline void fingersmc_pil_encode_command(const fingersmc_pil_command* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u32(p, &at, m->k);
  fingersmc_pil_put_f32s(p, &at, m->u_Nm, 3);
  fingersmc_pil_put_f32s(p, &at, m->flexor_N, 3);
  fingersmc_pil_put_f32s(p, &at, m->extensor_N, 3);
  fingersmc_pil_put_f32s(p, &at, m->sigma_rad_s, 3);
  fingersmc_pil_put_f32s(p, &at, m->u_eq_hat_Nm, 3);
  fingersmc_pil_put_u8(p, &at, m->status);
  fingersmc_pil_put_u8(p, &at, m->allocation_status);
  fingersmc_pil_put_u8(p, &at, m->fault);
  fingersmc_pil_put_u8(p, &at, 0u);
  fingersmc_pil_put_u32(p, &at, m->fault_count);
  fingersmc_pil_put_u32(p, &at, m->step_ticks);
}
static inline void fingersmc_pil_decode_command(const uint8_t* p, fingersmc_pil_command* m) {
  size_t at = 0;
  m->k = fingersmc_pil_get_u32(p, &at);
  fingersmc_pil_get_f32s(p, &at, m->u_Nm, 3);
  fingersmc_pil_get_f32s(p, &at, m->flexor_N, 3);
  fingersmc_pil_get_f32s(p, &at, m->extensor_N, 3);
  fingersmc_pil_get_f32s(p, &at, m->sigma_rad_s, 3);
  fingersmc_pil_get_f32s(p, &at, m->u_eq_hat_Nm, 3);
  m->status = fingersmc_pil_get_u8(p, &at);
  m->allocation_status = fingersmc_pil_get_u8(p, &at);
  m->fault = fingersmc_pil_get_u8(p, &at);
  (void)fingersmc_pil_get_u8(p, &at);
  m->fault_count = fingersmc_pil_get_u32(p, &at);
  m->step_ticks = fingersmc_pil_get_u32(p, &at);
}

static inline void fingersmc_pil_encode_error(const fingersmc_pil_error* m, uint8_t* p) {
  size_t at = 0;
  fingersmc_pil_put_u8(p, &at, m->code);
  fingersmc_pil_put_u8(p, &at, m->rejected_type);
  fingersmc_pil_put_u16(p, &at, m->rejected_seq);
  fingersmc_pil_put_u32(p, &at, m->detail);
  memcpy(p + at, m->text, sizeof m->text);
}
/** Decodes an error; the text is NUL-terminated even if the sender's was not. */
static inline void fingersmc_pil_decode_error(const uint8_t* p, fingersmc_pil_error* m) {
  size_t at = 0;
  m->code = fingersmc_pil_get_u8(p, &at);
  m->rejected_type = fingersmc_pil_get_u8(p, &at);
  m->rejected_seq = fingersmc_pil_get_u16(p, &at);
  m->detail = fingersmc_pil_get_u32(p, &at);
  memcpy(m->text, p + at, sizeof m->text);
  m->text[sizeof m->text - 1u] = '\0';
}

#ifdef __cplusplus
}
#endif

#endif /* FINGERSMC_PIL_MESSAGES_H */
