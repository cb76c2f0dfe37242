// SPDX-License-Identifier: BSD-3-Clause
#include "fingersmc/pil/pil_controller.hpp"

#include <algorithm>
#include <cstdio>

#include "fingersmc/pil/messages.h"

namespace fingersmc::pil {

namespace {

const char* typeName(std::uint8_t type) {
  switch (type) {
    case FINGERSMC_PIL_HELLO:
      return "hello";
    case FINGERSMC_PIL_OPTIONS:
      return "options";
    case FINGERSMC_PIL_STATE:
      return "state";
    case FINGERSMC_PIL_RESET:
      return "reset";
    case FINGERSMC_PIL_REFERENCE:
      return "reference";
    case FINGERSMC_PIL_HANDSHAKE:
      return "handshake";
    case FINGERSMC_PIL_OPTIONS_ACK:
      return "options-ack";
    case FINGERSMC_PIL_COMMAND:
      return "command";
    case FINGERSMC_PIL_RESET_ACK:
      return "reset-ack";
    case FINGERSMC_PIL_REFERENCE_ACK:
      return "reference-ack";
    case FINGERSMC_PIL_ERROR:
      return "error";
    default:
      return "unknown";
  }
}

std::string hex32(std::uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", static_cast<unsigned>(v));
  return s;
}

/// A configuration the firmware holds differs from what the host sent
/// when the digests differ; `what` completes "the firmware ...".
void checkDigest(std::uint32_t firmware, std::uint32_t host, const char* what) {
  if (firmware != host) {
    throw PilError(PilFault::protocol, kNoSample,
                   std::string("the firmware ") + what + " than the host sent (digest " + hex32(firmware) +
                       ", host " + hex32(host) + ")");
  }
}

PilFault faultOf(fingersmc_pil_frame_result r) {
  switch (r) {
    case FINGERSMC_PIL_FRAME_BAD_LENGTH:
      return PilFault::lost_byte;
    case FINGERSMC_PIL_FRAME_BAD_CRC:
      return PilFault::crc;
    case FINGERSMC_PIL_FRAME_UNKNOWN_TYPE:
      return PilFault::protocol;
    default:
      return PilFault::framing;
  }
}

template <class Vector>
void copyIn(const float* in, Vector& v) {
  for (int i = 0; i < kJoints; ++i) v(i) = in[i];
}
template <class Vector>
void copyOut(const Vector& v, float* out) {
  for (int i = 0; i < kJoints; ++i) out[i] = v(i);
}

}  // namespace

PilController::PilController(Target& target, std::chrono::milliseconds sample_timeout,
                             std::chrono::milliseconds handshake_timeout)
    : target_(target), sample_timeout_(sample_timeout), handshake_timeout_(handshake_timeout) {}

void PilController::send(std::uint8_t type, const std::uint8_t* payload, std::size_t n, long sample) {
  std::uint8_t frame[FINGERSMC_PIL_MAX_FRAME_BYTES];
  const std::size_t m = fingersmc_pil_frame_encode(type, tx_seq_, payload, n, frame, sizeof frame);
  ++tx_seq_;
  try {
    target_.write(frame, m);
  } catch (const PilError& e) {
    if (e.sample() != kNoSample) throw;
    throw PilError(e.fault(), sample, e.detail());
  }
}

bool PilController::tryReceive(Clock::time_point deadline, long sample, Frame& out) {
  for (;;) {
    const auto end = std::find(pending_.begin(), pending_.end(), std::uint8_t{0});
    if (end != pending_.end()) {
      const std::vector<std::uint8_t> encoded(pending_.begin(), end);
      pending_.erase(pending_.begin(), end + 1);
      if (encoded.empty()) continue;  // back-to-back delimiters
      std::uint8_t scratch[FINGERSMC_PIL_MAX_RAW_BYTES];
      fingersmc_pil_frame f;
      const fingersmc_pil_frame_result r =
          fingersmc_pil_frame_decode(encoded.data(), encoded.size(), scratch, sizeof scratch, &f);
      if (r != FINGERSMC_PIL_FRAME_OK) {
        throw PilError(
            faultOf(r), sample,
            std::string("a frame from the firmware failed to decode: ") + fingersmc_pil_frame_result_name(r));
      }
      out.type = f.type;
      out.seq = f.seq;
      out.payload.assign(f.payload, f.payload + f.payload_bytes);
      return true;
    }
    if (pending_.size() > FINGERSMC_PIL_MAX_FRAME_BYTES) {
      pending_.clear();
      throw PilError(PilFault::framing, sample,
                     "the firmware sent a frame longer than any message (no delimiter)");
    }
    std::uint8_t buf[256];
    std::size_t n = 0;
    try {
      n = target_.read(buf, sizeof buf, deadline);
    } catch (const PilError& e) {
      if (e.sample() != kNoSample) throw;
      throw PilError(e.fault(), sample, e.detail());
    }
    if (n == 0) return false;
    pending_.insert(pending_.end(), buf, buf + n);
  }
}

PilController::Frame PilController::expect(std::uint8_t expected, long sample,
                                           std::chrono::milliseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    Frame f;
    if (!tryReceive(deadline, sample, f)) {
      throw PilError(PilFault::timeout, sample,
                     "the firmware did not answer within " + std::to_string(timeout.count()) + " ms (" +
                         target_.describe() + ")");
    }
    if (f.type == FINGERSMC_PIL_HANDSHAKE) {
      fingersmc_pil_handshake h;
      fingersmc_pil_decode_handshake(f.payload.data(), &h);
      if (h.cause == FINGERSMC_PIL_CAUSE_BOOT)
        throw PilError(PilFault::firmware_reset, sample, "the firmware reset (it announced a new boot)");
    }
    if (have_rx_seq_ && f.seq != next_rx_seq_) {
      throw PilError(PilFault::sequence, sample,
                     "the firmware's sequence number jumped to " + std::to_string(f.seq) + ", expected " +
                         std::to_string(next_rx_seq_) + " (a frame was repeated or lost)");
    }
    have_rx_seq_ = true;
    next_rx_seq_ = static_cast<std::uint16_t>(f.seq + 1u);
    // A late answer to a repeated hello: harmless, skip it.
    if (f.type == FINGERSMC_PIL_HANDSHAKE && expected != FINGERSMC_PIL_HANDSHAKE) continue;
    if (f.type == FINGERSMC_PIL_ERROR) {
      fingersmc_pil_error e;
      fingersmc_pil_decode_error(f.payload.data(), &e);
      throw PilError(
          PilFault::firmware_error, sample,
          std::string("the firmware rejected ") +
              (e.rejected_type != 0u ? std::string("the host's ") + typeName(e.rejected_type) + " frame"
                                     : std::string("a frame of the host")) +
              ": " + e.text + " (error code " + std::to_string(e.code) + ", detail " +
              std::to_string(e.detail) + ")");
    }
    if (f.type != expected) {
      throw PilError(PilFault::protocol, sample,
                     std::string("expected a ") + typeName(expected) + " message, the firmware sent " +
                         typeName(f.type));
    }
    return f;
  }
}

PilController::Frame PilController::awaitHello() {
  // Hello until an answer: a board may still be booting, and a
  // pseudo-terminal may drop what arrives before it is connected. Boot
  // announcements and line noise from before the hello are skipped.
  const Clock::time_point give_up = Clock::now() + handshake_timeout_;
  Frame f;
  for (;;) {
    if (Clock::now() >= give_up) {
      throw PilError(PilFault::timeout, kNoSample,
                     "the firmware did not answer the hello within " +
                         std::to_string(handshake_timeout_.count()) + " ms (" + target_.describe() + ")");
    }
    fingersmc_pil_hello hello{FINGERSMC_PIL_VERSION};
    std::uint8_t p[FINGERSMC_PIL_HELLO_BYTES];
    fingersmc_pil_encode_hello(&hello, p);
    send(FINGERSMC_PIL_HELLO, p, sizeof p, kNoSample);
    const Clock::time_point retry = std::min(give_up, Clock::now() + std::chrono::milliseconds(500));
    for (;;) {
      try {
        if (!tryReceive(retry, kNoSample, f)) break;
      } catch (const PilError& e) {
        if (e.fault() == PilFault::target_exited || e.fault() == PilFault::io) throw;
        continue;
      }
      if (f.type != FINGERSMC_PIL_HANDSHAKE || f.payload.size() != FINGERSMC_PIL_HANDSHAKE_BYTES) continue;
      fingersmc_pil_handshake h;
      fingersmc_pil_decode_handshake(f.payload.data(), &h);
      if (h.cause == FINGERSMC_PIL_CAUSE_HELLO) return f;
    }
  }
}

PilIdentity PilController::handshake(const SmcOptions& options, PilInterface interface) {
  const Frame f = awaitHello();
  have_rx_seq_ = true;
  next_rx_seq_ = static_cast<std::uint16_t>(f.seq + 1u);
  fingersmc_pil_handshake h;
  fingersmc_pil_decode_handshake(f.payload.data(), &h);
  if (h.version != FINGERSMC_PIL_VERSION) {
    throw PilError(PilFault::protocol, kNoSample,
                   "the firmware speaks protocol version " + std::to_string(h.version) +
                       ", this host version " + std::to_string(FINGERSMC_PIL_VERSION));
  }
  if (h.scalar != FINGERSMC_PIL_SCALAR_FLOAT32) {
    throw PilError(PilFault::protocol, kNoSample,
                   "the firmware computes in scalar type " + std::to_string(h.scalar) +
                       "; this host runs float32 (1) controllers only");
  }
  const bool c_api = interface == PilInterface::c;
  const unsigned bit = (c_api ? FINGERSMC_PIL_C_INTERFACE_BIT : 0u) + FINGERSMC_PIL_CONTROLLER_SMC;
  if ((h.controllers & (1u << bit)) == 0u) {
    throw PilError(
        PilFault::protocol, kNoSample,
        std::string("the firmware does not run the paper's SMC") + (c_api ? " through the C interface" : ""));
  }

  const fingersmc_pil_options w = smcOptionsToWire(options, static_cast<std::uint8_t>(interface));
  std::uint8_t p[FINGERSMC_PIL_OPTIONS_BYTES];
  fingersmc_pil_encode_options(&w, p);
  const Frame ack = sendSetting(FINGERSMC_PIL_OPTIONS, p, sizeof p, FINGERSMC_PIL_OPTIONS_ACK);
  fingersmc_pil_options_ack a;
  fingersmc_pil_decode_options_ack(ack.payload.data(), &a);
  checkDigest(a.digest, fingersmc_pil_options_digest(&w), "runs other options");
  PilIdentity id;
  id.version = h.version;
  id.scalar = h.scalar;
  id.build_id = h.build_id;
  id.controllers = h.controllers;
  id.options_digest = a.digest;
  return id;
}

void PilController::loadReference(const PolynomialReference<double>& reference, double dt_s) {
  const fingersmc_pil_reference w = referenceToWire(reference, dt_s);
  std::uint8_t p[FINGERSMC_PIL_REFERENCE_BYTES];
  fingersmc_pil_encode_reference(&w, p);
  const Frame ack = sendSetting(FINGERSMC_PIL_REFERENCE, p, sizeof p, FINGERSMC_PIL_REFERENCE_ACK);
  fingersmc_pil_reference_ack a;
  fingersmc_pil_decode_reference_ack(ack.payload.data(), &a);
  checkDigest(a.digest, fingersmc_pil_reference_digest(&w), "holds another reference");
}

PilController::Frame PilController::sendSetting(std::uint8_t type, const std::uint8_t* payload, std::size_t n,
                                                std::uint8_t ack_type) {
  send(type, payload, n, kNoSample);
  return expect(ack_type, kNoSample, handshake_timeout_);
}

void PilController::reset(const JointVector<float>& theta0_rad) {
  fingersmc_pil_reset m;
  copyOut(theta0_rad, m.theta0_rad);
  std::uint8_t p[FINGERSMC_PIL_RESET_BYTES];
  fingersmc_pil_encode_reset(&m, p);
  send(FINGERSMC_PIL_RESET, p, sizeof p, 0);
  (void)expect(FINGERSMC_PIL_RESET_ACK, 0, sample_timeout_);
}

PilCommand PilController::step(long k, const JointState<float>& measured) {
  fingersmc_pil_state s;
  s.k = static_cast<std::uint32_t>(k);
  copyOut(measured.theta, s.theta_rad);
  copyOut(measured.omega, s.omega_rad_s);
  std::uint8_t p[FINGERSMC_PIL_STATE_BYTES];
  fingersmc_pil_encode_state(&s, p);
  send(FINGERSMC_PIL_STATE, p, sizeof p, k);
  const Frame f = expect(FINGERSMC_PIL_COMMAND, k, sample_timeout_);
  fingersmc_pil_command c;
  fingersmc_pil_decode_command(f.payload.data(), &c);
  if (c.k != s.k) {
    throw PilError(PilFault::sequence, k, "the firmware answered sample " + std::to_string(c.k));
  }
  PilCommand out;
  out.k = k;
  copyIn(c.u_Nm, out.u_Nm);
  copyIn(c.flexor_N, out.forces.flexor);
  copyIn(c.extensor_N, out.forces.extensor);
  copyIn(c.sigma_rad_s, out.sigma_rad_s);
  copyIn(c.u_eq_hat_Nm, out.u_eq_hat_Nm);
  out.status = static_cast<Status>(c.status);
  out.allocation_status = static_cast<Status>(c.allocation_status);
  out.fault = c.fault != 0u;
  out.fault_count = c.fault_count;
  out.step_ticks = c.step_ticks;
  return out;
}

}  // namespace fingersmc::pil
