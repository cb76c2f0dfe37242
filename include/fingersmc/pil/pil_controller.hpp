// SPDX-License-Identifier: BSD-3-Clause
// The firmware's controller seen from the host (host only): the
// processor-in-the-loop protocol (protocol.h, messages.h) over a Target,
// lock-step, one state and one command per sample, each answer awaited
// for at most a per-sample timeout. The reference goes to the firmware
// once, before the run; it evaluates it at each sample itself.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "fingersmc/pil/pil_error.hpp"
#include "fingersmc/pil/reference_wire.hpp"
#include "fingersmc/pil/smc_options_wire.hpp"
#include "fingersmc/pil/target.hpp"

namespace fingersmc::pil {

/// Which interface of the controller the firmware is to run.
enum class PilInterface : std::uint8_t {
  cpp = 0,  ///< SlidingModeController<float> (FINGERSMC_PIL_INTERFACE_CPP)
  c = 1,    ///< the C interface fingersmc_smc_f (FINGERSMC_PIL_INTERFACE_C)
};

/// What the firmware reported in its handshake and options answer.
struct PilIdentity {
  std::uint16_t version = 0;         ///< its protocol version
  std::uint8_t scalar = 0;           ///< FINGERSMC_PIL_SCALAR_*
  std::uint32_t build_id = 0;        ///< its source revision
  std::uint32_t controllers = 0;     ///< bit (1 << kind) per kind it runs
  std::uint32_t options_digest = 0;  ///< digest of the options it runs (equal to the host's)
};

/// One sample's answer of the firmware.
struct PilCommand {
  long k = 0;
  JointVector<float> u_Nm = JointVector<float>::Zero();
  TendonForces<float> forces{};
  JointVector<float> sigma_rad_s = JointVector<float>::Zero();
  JointVector<float> u_eq_hat_Nm = JointVector<float>::Zero();
  Status status = Status::ok;
  Status allocation_status = Status::ok;
  bool fault = false;
  std::uint32_t fault_count = 0;
  std::uint32_t step_ticks = 0;  ///< the step's duration in the firmware's tick (SysTick clocks)
};

class PilController {
 public:
  /// `sample_timeout`: longest wait for each answer in the run;
  /// `handshake_timeout`: for the first answer (a target that boots).
  explicit PilController(Target& target, std::chrono::milliseconds sample_timeout = std::chrono::seconds(2),
                         std::chrono::milliseconds handshake_timeout = std::chrono::seconds(10));

  /// Hello until the firmware answers (boot announcements are skipped),
  /// checks its protocol version and scalar type, sends `options` for the
  /// controller behind `interface` and checks the digest of the options it
  /// runs against the host's.
  PilIdentity handshake(const SmcOptions& options, PilInterface interface = PilInterface::cpp);
  /// Sends the reference and the sample period (after the handshake,
  /// before the first step) and checks the digest of what the firmware
  /// holds against the host's. Its samples are then floatReferenceAt(
  /// reference, dt_s, k).
  void loadReference(const PolynomialReference<double>& reference, double dt_s);
  /// Controller reset at th(0) (sample 0 of a run, before its step).
  void reset(const JointVector<float>& theta0_rad);
  /// One sample: sends the measurement of sample k, returns the firmware's
  /// command for k (computed against its own reference sample k).
  PilCommand step(long k, const JointState<float>& measured);

 private:
  struct Frame {
    std::uint8_t type = 0;
    std::uint16_t seq = 0;
    std::vector<std::uint8_t> payload;
  };
  /// Sends one frame; a link failure throws PilError at `sample`.
  void send(std::uint8_t type, const std::uint8_t* payload, std::size_t n, long sample);
  /// Sends hello until a handshake answers it (handshake_timeout_).
  Frame awaitHello();
  /// The next frame into `out`; false at the deadline; a frame that fails
  /// to decode throws PilError at `sample`.
  bool tryReceive(Clock::time_point deadline, long sample, Frame& out);
  /// Sends a setting (options, reference) during set-up and returns its
  /// acknowledgement of type `ack_type` (handshake_timeout_).
  Frame sendSetting(std::uint8_t type, const std::uint8_t* payload, std::size_t n, std::uint8_t ack_type);
  /// The answer of type `expected` to the frame just sent, within
  /// `timeout`; checks the sequence number and turns boot handshakes and
  /// error messages into PilError.
  Frame expect(std::uint8_t expected, long sample, std::chrono::milliseconds timeout);

  Target& target_;
  std::chrono::milliseconds sample_timeout_, handshake_timeout_;
  std::uint16_t tx_seq_ = 0;
  bool have_rx_seq_ = false;
  std::uint16_t next_rx_seq_ = 0;
  std::vector<std::uint8_t> pending_;  // received bytes not yet framed
};

}  // namespace fingersmc::pil
