// SPDX-License-Identifier: BSD-3-Clause
// The processor-in-the-loop firmware: the paper's SMC in float as real
// firmware, lock-step with a host that simulates the finger
// (docs/embedded.md, "Processor-in-the-loop"). It blocks on a frame from
// UART0, answers it, and blocks again: the host owns time, so the results
// never depend on wall-clock timing. The reference trajectory arrives once,
// before the run, and the firmware evaluates it at each sample itself, in
// double as the host does, so that the host's frames carry only the
// measurement. Each step is timed with SysTick; under
// QEMU's -icount shift=0 the count is deterministic.
//
// Static storage only: no heap, no exceptions, no virtual calls.
#include <cstdint>
#include <cstring>

#include "board.h"
#include "c_options.hpp"
#include "fingersmc/pil/messages.h"
#include "fingersmc/pil/reference_wire.hpp"
#include "fingersmc/pil/smc_options_wire.hpp"
#include "uart.h"

#ifndef FINGERSMC_PIL_BUILD_ID
#define FINGERSMC_PIL_BUILD_ID 0u
#endif

namespace {

using Controller = fingersmc::SlidingModeController<float>;

// The controller in one of its two interfaces (options byte 3): the C++
// class, or the C interface a C firmware would call.
Controller controller;  // default options until the host sends its own
fingersmc_smc_f c_controller;
fingersmc::pil::SmcOptions c_options;  // what c_controller was initialized with
std::uint8_t interface = FINGERSMC_PIL_INTERFACE_CPP;
bool configured = false;  // states are refused until options arrive
fingersmc::PolynomialReference<double> reference;
double dt_s = 0.0;
bool have_reference = false;  // ... and until a reference arrives
std::uint16_t tx_seq = 0;
std::uint8_t rx[FINGERSMC_PIL_MAX_FRAME_BYTES];
std::uint8_t scratch[FINGERSMC_PIL_MAX_RAW_BYTES];
std::uint8_t tx[FINGERSMC_PIL_MAX_FRAME_BYTES];

void send(std::uint8_t type, const std::uint8_t* payload, std::size_t n) {
  const std::size_t m = fingersmc_pil_frame_encode(type, tx_seq, payload, n, tx, sizeof tx);
  ++tx_seq;
  board_uart_write(tx, m);
}

void sendError(std::uint8_t code, std::uint8_t rejected_type, std::uint16_t rejected_seq,
               std::uint32_t detail, const char* text) {
  fingersmc_pil_error e{};
  e.code = code;
  e.rejected_type = rejected_type;
  e.rejected_seq = rejected_seq;
  e.detail = detail;
  std::size_t i = 0;
  for (; text[i] != '\0' && i + 1u < sizeof e.text; ++i) e.text[i] = text[i];
  std::uint8_t p[FINGERSMC_PIL_ERROR_BYTES];
  fingersmc_pil_encode_error(&e, p);
  send(FINGERSMC_PIL_ERROR, p, sizeof p);
}

// The digest of the options the controller in use holds, re-encoded from
// its own fields: it proves what the firmware runs, not what it received.
std::uint32_t runningDigest() {
  return interface == FINGERSMC_PIL_INTERFACE_C
             ? fingersmc::pil::smcOptionsDigest(c_options, interface)
             : fingersmc::pil::smcOptionsDigest(controller.options(), interface);
}

void sendHandshake(std::uint8_t cause) {
  fingersmc_pil_handshake h{};
  h.version = FINGERSMC_PIL_VERSION;
  h.scalar = FINGERSMC_PIL_SCALAR_FLOAT32;
  h.cause = cause;
  h.build_id = FINGERSMC_PIL_BUILD_ID;
  h.controllers = (1u << FINGERSMC_PIL_CONTROLLER_SMC) |
                  (1u << (FINGERSMC_PIL_C_INTERFACE_BIT + FINGERSMC_PIL_CONTROLLER_SMC));
  h.options_digest = runningDigest();
  std::uint8_t p[FINGERSMC_PIL_HANDSHAKE_BYTES];
  fingersmc_pil_encode_handshake(&h, p);
  send(FINGERSMC_PIL_HANDSHAKE, p, sizeof p);
}

#ifdef FINGERSMC_PIL_RESET_AT_SAMPLE
// The reset fault test: a system reset through the architectural AIRCR
// (ARMv7-M ARM B3.2.6: VECTKEY 0x05FA, SYSRESETREQ), as a watchdog or
// brown-out would do on a real part; the image boots again and announces
// itself with a boot handshake.
[[noreturn]] void systemReset() {
  __asm volatile("dsb" ::: "memory");
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED0Cu) = 0x05FA0004u;
  __asm volatile("dsb" ::: "memory");
  for (;;) {
  }
}
#endif

// Out of line, and the SysTick reads are volatile, so the step's work
// cannot move out of the timed interval.
__attribute__((noinline)) void timedStep(const fingersmc::JointState<float>& x,
                                         const fingersmc::ReferenceSample<float>& r,
                                         fingersmc::JointVector<float>& u,
                                         fingersmc::TendonForces<float>& f) {
  u = controller.step(x, r, f);
}

__attribute__((noinline)) fingersmc_status timedStepC(const fingersmc_state_f& x,
                                                      const fingersmc_reference_f& r, float* u,
                                                      fingersmc_tendon_forces_f& f) {
  return fingersmc_smc_f_step_tendons(&c_controller, &x, &r, u, &f);
}

template <class Vector>
void copyOut(const Vector& v, float* out) {
  for (int i = 0; i < fingersmc::kJoints; ++i) out[i] = v(i);
}

// One step through the C interface; the C interface reports no separate
// allocation status, so the command's allocation_status stays 0.
void stepC(const fingersmc_pil_state& s, const fingersmc::ReferenceSample<float>& ref,
           fingersmc_pil_command& c) {
  fingersmc_state_f x;
  fingersmc_reference_f r;
  for (int i = 0; i < fingersmc::kJoints; ++i) {
    x.theta_rad[i] = s.theta_rad[i];
    x.omega_rad_s[i] = s.omega_rad_s[i];
    r.theta_rad[i] = ref.theta(i);
    r.omega_rad_s[i] = ref.omega(i);
    r.alpha_rad_s2[i] = ref.alpha(i);
  }
  fingersmc_tendon_forces_f f;
  board_systick_free_running();
  const std::uint32_t t0 = board_systick_now();
  const fingersmc_status status = timedStepC(x, r, c.u_Nm, f);
  const std::uint32_t t1 = board_systick_now();
  for (int i = 0; i < fingersmc::kJoints; ++i) {
    c.flexor_N[i] = f.flexor_N[i];
    c.extensor_N[i] = f.extensor_N[i];
  }
  fingersmc_smc_f_sigma(&c_controller, c.sigma_rad_s);
  fingersmc_smc_f_u_eq_hat(&c_controller, c.u_eq_hat_Nm);
  c.status = static_cast<std::uint8_t>(status);
  c.fault = fingersmc_smc_f_fault(&c_controller) != 0 ? 1u : 0u;
  c.fault_count = fingersmc_smc_f_fault_count(&c_controller);
  c.step_ticks = board_systick_elapsed(t0, t1);
}

void stepCpp(const fingersmc_pil_state& s, const fingersmc::ReferenceSample<float>& r,
             fingersmc_pil_command& c);

void onState(const fingersmc_pil_frame& frame) {
  if (!configured) {
    sendError(FINGERSMC_PIL_ERROR_NOT_CONFIGURED, frame.type, frame.seq, 0u, "state before options");
    return;
  }
  if (!have_reference) {
    sendError(FINGERSMC_PIL_ERROR_NOT_CONFIGURED, frame.type, frame.seq, 1u, "state before reference");
    return;
  }
  fingersmc_pil_state s;
  fingersmc_pil_decode_state(frame.payload, &s);
#ifdef FINGERSMC_PIL_RESET_AT_SAMPLE
  if (s.k == FINGERSMC_PIL_RESET_AT_SAMPLE) systemReset();
#endif
  // Outside the timed step: a firmware that follows a trajectory computes
  // its samples too, but they are not the controller's cost.
  const fingersmc::ReferenceSample<float> r = fingersmc::pil::floatReferenceAt(reference, dt_s, s.k);
  fingersmc_pil_command c{};
  c.k = s.k;
  if (interface == FINGERSMC_PIL_INTERFACE_C) {
    stepC(s, r, c);
  } else {
    stepCpp(s, r, c);
  }
  std::uint8_t p[FINGERSMC_PIL_COMMAND_BYTES];
  fingersmc_pil_encode_command(&c, p);
  send(FINGERSMC_PIL_COMMAND, p, sizeof p);
}

void stepCpp(const fingersmc_pil_state& s, const fingersmc::ReferenceSample<float>& r,
             fingersmc_pil_command& c) {
  fingersmc::JointState<float> x;
  for (int i = 0; i < fingersmc::kJoints; ++i) {
    x.theta(i) = s.theta_rad[i];
    x.omega(i) = s.omega_rad_s[i];
  }
  fingersmc::JointVector<float> u;
  fingersmc::TendonForces<float> f;
  // Restarting the counter just before the step fixes its phase to the
  // step's first instruction: under -icount the count is then the same in
  // every run, whatever the wall-clock time the core slept in WFI before.
  board_systick_free_running();
  const std::uint32_t t0 = board_systick_now();
  timedStep(x, r, u, f);
  const std::uint32_t t1 = board_systick_now();
  copyOut(u, c.u_Nm);
  copyOut(f.flexor, c.flexor_N);
  copyOut(f.extensor, c.extensor_N);
  copyOut(controller.sigma(), c.sigma_rad_s);
  copyOut(controller.uEqHat(), c.u_eq_hat_Nm);
  c.status = static_cast<std::uint8_t>(controller.status());
  c.allocation_status = static_cast<std::uint8_t>(controller.allocationStatus());
  c.fault = controller.fault() ? 1u : 0u;
  c.fault_count = controller.faultCount();
  c.step_ticks = board_systick_elapsed(t0, t1);
}

void onOptions(const fingersmc_pil_frame& frame) {
  fingersmc_pil_options w;
  fingersmc_pil_decode_options(frame.payload, &w);
  fingersmc::pil::SmcOptions o;
  if (w.controller != FINGERSMC_PIL_CONTROLLER_SMC) {
    sendError(FINGERSMC_PIL_ERROR_UNSUPPORTED_KIND, frame.type, frame.seq, w.controller,
              "controller kind not in image");
    return;
  }
  if (!fingersmc::pil::smcOptionsFromWire(w, o)) {
    sendError(FINGERSMC_PIL_ERROR_INVALID_OPTIONS, frame.type, frame.seq, 0u, "bad enum or interface");
    return;
  }
  const fingersmc::ValidationReport report = Controller::validate(o);
  if (!report.ok()) {
    sendError(FINGERSMC_PIL_ERROR_INVALID_OPTIONS, frame.type, frame.seq,
              static_cast<std::uint32_t>(report.total()), report[0].field);
    return;
  }
  if (w.interface == FINGERSMC_PIL_INTERFACE_C) {
    const fingersmc_smc_options co = pil_firmware::toC(o);
    char error[32];
    if (fingersmc_smc_f_init(&c_controller, &co, error, sizeof error) != FINGERSMC_OK) {
      sendError(FINGERSMC_PIL_ERROR_INVALID_OPTIONS, frame.type, frame.seq, 1u, error);
      return;
    }
    c_options = pil_firmware::fromC(co);
  } else {
    controller = Controller(o);
  }
  interface = w.interface;
  configured = true;
  fingersmc_pil_options_ack a{};
  a.digest = runningDigest();
  std::uint8_t p[FINGERSMC_PIL_OPTIONS_ACK_BYTES];
  fingersmc_pil_encode_options_ack(&a, p);
  send(FINGERSMC_PIL_OPTIONS_ACK, p, sizeof p);
}

void onReset(const fingersmc_pil_frame& frame) {
  if (!configured) {
    sendError(FINGERSMC_PIL_ERROR_NOT_CONFIGURED, frame.type, frame.seq, 0u, "reset before options");
    return;
  }
  fingersmc_pil_reset m;
  fingersmc_pil_decode_reset(frame.payload, &m);
  if (interface == FINGERSMC_PIL_INTERFACE_C) {
    fingersmc_smc_f_reset(&c_controller, m.theta0_rad);
  } else {
    controller.reset(fingersmc::JointVector<float>(m.theta0_rad[0], m.theta0_rad[1], m.theta0_rad[2]));
  }
  send(FINGERSMC_PIL_RESET_ACK, nullptr, 0u);
}

void onReference(const fingersmc_pil_frame& frame) {
  fingersmc_pil_reference w;
  fingersmc_pil_decode_reference(frame.payload, &w);
  if (!fingersmc::pil::referenceFromWire(w, reference, dt_s)) {
    have_reference = false;  // a host whose reference was refused must not run on an older one
    sendError(FINGERSMC_PIL_ERROR_INVALID_REFERENCE, frame.type, frame.seq, w.order, "bad reference");
    return;
  }
  have_reference = true;
  fingersmc_pil_reference_ack a{};
  a.digest = fingersmc::pil::referenceDigest(reference, dt_s);  // re-encoded from what it holds
  std::uint8_t p[FINGERSMC_PIL_REFERENCE_ACK_BYTES];
  fingersmc_pil_encode_reference_ack(&a, p);
  send(FINGERSMC_PIL_REFERENCE_ACK, p, sizeof p);
}

// Short texts: the error message holds 31 characters.
const char* shortName(fingersmc_pil_frame_result r) {
  switch (r) {
    case FINGERSMC_PIL_FRAME_BAD_COBS:
      return "malformed COBS";
    case FINGERSMC_PIL_FRAME_BAD_LENGTH:
      return "wrong frame length";
    case FINGERSMC_PIL_FRAME_BAD_CRC:
      return "CRC mismatch";
    case FINGERSMC_PIL_FRAME_UNKNOWN_TYPE:
      return "unknown message type";
    default:
      return "frame too long";
  }
}

// Decode failures map one to one onto error codes (messages.h).
std::uint8_t errorCode(fingersmc_pil_frame_result r) {
  switch (r) {
    case FINGERSMC_PIL_FRAME_BAD_COBS:
      return FINGERSMC_PIL_ERROR_BAD_COBS;
    case FINGERSMC_PIL_FRAME_BAD_LENGTH:
      return FINGERSMC_PIL_ERROR_BAD_LENGTH;
    case FINGERSMC_PIL_FRAME_BAD_CRC:
      return FINGERSMC_PIL_ERROR_BAD_CRC;
    case FINGERSMC_PIL_FRAME_UNKNOWN_TYPE:
      return FINGERSMC_PIL_ERROR_UNKNOWN_TYPE;
    default:
      return FINGERSMC_PIL_ERROR_TOO_LONG;
  }
}

void onFrame(std::size_t n) {
  fingersmc_pil_frame frame;
  const fingersmc_pil_frame_result r = fingersmc_pil_frame_decode(rx, n, scratch, sizeof scratch, &frame);
  if (r != FINGERSMC_PIL_FRAME_OK) {
    sendError(errorCode(r), 0u, 0u, static_cast<std::uint32_t>(n), shortName(r));
    return;
  }
  switch (frame.type) {
    case FINGERSMC_PIL_HELLO:
      sendHandshake(FINGERSMC_PIL_CAUSE_HELLO);
      break;
    case FINGERSMC_PIL_OPTIONS:
      onOptions(frame);
      break;
    case FINGERSMC_PIL_STATE:
      onState(frame);
      break;
    case FINGERSMC_PIL_RESET:
      onReset(frame);
      break;
    case FINGERSMC_PIL_REFERENCE:
      onReference(frame);
      break;
    default:
      sendError(FINGERSMC_PIL_ERROR_UNEXPECTED_TYPE, frame.type, frame.seq, 0u, "not a host message");
      break;
  }
}

}  // namespace

int main() {
  board_uart_init();
  sendHandshake(FINGERSMC_PIL_CAUSE_BOOT);
  std::size_t n = 0;
  bool overflow = false;
  for (;;) {
    const std::uint8_t b = board_uart_read_byte();
    if (b != 0u) {
      if (n < sizeof rx) {
        rx[n++] = b;
      } else {
        overflow = true;  // keep discarding until the next delimiter
      }
      continue;
    }
    if (overflow) {
      sendError(FINGERSMC_PIL_ERROR_TOO_LONG, 0u, 0u, 0u, shortName(FINGERSMC_PIL_FRAME_TOO_LONG));
    } else if (n > 0u) {
      onFrame(n);
    }
    n = 0;
    overflow = false;
  }
}
