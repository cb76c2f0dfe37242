// SPDX-License-Identifier: BSD-3-Clause
// The host side of the processor-in-the-loop link without QEMU: the
// PilController against a scripted firmware (each protocol check and its
// one-line message), QemuTarget's start-up failures, and SerialTarget's raw
// mode on a pseudo-terminal pair.
#include <fcntl.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <deque>
#include <string>
#include <thread>
#include <vector>

#include "fingersmc/pil/link.hpp"
#include "fingersmc/pil/messages.h"

namespace {

using namespace fingersmc;
using pil::PilError;
using pil::PilFault;

/// An in-process firmware that answers like apps/pil_firmware, with knobs
/// that break one rule each.
class ScriptedFirmware final : public pil::Target {
 public:
  std::uint16_t version = FINGERSMC_PIL_VERSION;
  std::uint8_t scalar = FINGERSMC_PIL_SCALAR_FLOAT32;
  std::uint32_t digest_offset = 0;            // added to the options digest it reports
  std::uint32_t reference_digest_offset = 0;  // added to the reference digest it reports
  bool have_reference = false;                // a reference arrived (states before it are a host error)
  long answer_k_offset = 0;                   // added to the sample it answers
  bool silent_on_state = false;               // never answers a state
  bool error_on_state = false;                // rejects every state
  bool reset_ack_for_state = false;           // answers a state with the wrong type
  bool noise_before_hello = true;             // a boot announcement and line noise precede the hello
  bool silent_on_hello = false;               // never answers a hello (no firmware on the line)
  bool gone_on_state = false;                 // the link fails while the host sends a state

  void write(const std::uint8_t* data, std::size_t n) override {
    rx_.insert(rx_.end(), data, data + n);
    for (;;) {
      auto end = std::find(rx_.begin(), rx_.end(), std::uint8_t{0});
      if (end == rx_.end()) return;
      std::vector<std::uint8_t> enc(rx_.begin(), end);
      rx_.erase(rx_.begin(), end + 1);
      std::uint8_t scratch[FINGERSMC_PIL_MAX_RAW_BYTES];
      fingersmc_pil_frame f{};
      REQUIRE(fingersmc_pil_frame_decode(enc.data(), enc.size(), scratch, sizeof scratch, &f) ==
              FINGERSMC_PIL_FRAME_OK);
      answer(f);
    }
  }
  std::size_t read(std::uint8_t* data, std::size_t capacity, pil::Clock::time_point deadline) override {
    if (tx_.empty()) {
      std::this_thread::sleep_until(deadline);  // as a real line: nothing until the deadline
      return 0;
    }
    std::size_t n = 0;
    while (n < capacity && !tx_.empty()) {
      data[n++] = tx_.front();
      tx_.pop_front();
    }
    return n;
  }
  std::string describe() const override { return "scripted firmware"; }
  int hellos = 0;

 private:
  void send(std::uint8_t type, const std::uint8_t* p, std::size_t n) {
    std::uint8_t out[FINGERSMC_PIL_MAX_FRAME_BYTES];
    const std::size_t m = fingersmc_pil_frame_encode(type, seq_++, p, n, out, sizeof out);
    tx_.insert(tx_.end(), out, out + m);
  }
  void handshake(std::uint8_t cause) {
    fingersmc_pil_handshake h{version, scalar, cause, 0x1234abcdu, 1u << FINGERSMC_PIL_CONTROLLER_SMC, 0u};
    std::uint8_t p[FINGERSMC_PIL_HANDSHAKE_BYTES];
    fingersmc_pil_encode_handshake(&h, p);
    send(FINGERSMC_PIL_HANDSHAKE, p, sizeof p);
  }
  void answer(const fingersmc_pil_frame& f) {
    if (f.type == FINGERSMC_PIL_HELLO) {
      ++hellos;
      if (silent_on_hello) return;
      if (noise_before_hello) {
        handshake(FINGERSMC_PIL_CAUSE_BOOT);
        const std::uint8_t noise[] = {0x42, 0x13, 0x00, 0x07, 0x00};
        tx_.insert(tx_.end(), noise, noise + sizeof noise);
      }
      handshake(FINGERSMC_PIL_CAUSE_HELLO);
    } else if (f.type == FINGERSMC_PIL_OPTIONS) {
      fingersmc_pil_options w;
      fingersmc_pil_decode_options(f.payload, &w);
      pil::SmcOptions o;
      REQUIRE(pil::smcOptionsFromWire(w, o));
      fingersmc_pil_options_ack a{pil::smcOptionsDigest(o) + digest_offset};
      std::uint8_t p[FINGERSMC_PIL_OPTIONS_ACK_BYTES];
      fingersmc_pil_encode_options_ack(&a, p);
      send(FINGERSMC_PIL_OPTIONS_ACK, p, sizeof p);
    } else if (f.type == FINGERSMC_PIL_REFERENCE) {
      fingersmc_pil_reference w;
      fingersmc_pil_decode_reference(f.payload, &w);
      PolynomialReference<double> r;
      double dt_s = 0.0;
      REQUIRE(pil::referenceFromWire(w, r, dt_s));
      have_reference = true;
      fingersmc_pil_reference_ack a{pil::referenceDigest(r, dt_s) + reference_digest_offset};
      std::uint8_t p[FINGERSMC_PIL_REFERENCE_ACK_BYTES];
      fingersmc_pil_encode_reference_ack(&a, p);
      send(FINGERSMC_PIL_REFERENCE_ACK, p, sizeof p);
    } else if (f.type == FINGERSMC_PIL_RESET) {
      send(FINGERSMC_PIL_RESET_ACK, nullptr, 0);
    } else if (f.type == FINGERSMC_PIL_STATE) {
      if (gone_on_state) throw PilError(PilFault::target_exited, pil::kNoSample, "the target went away");
      REQUIRE(have_reference);
      fingersmc_pil_state s;
      fingersmc_pil_decode_state(f.payload, &s);
      if (silent_on_state) return;
      if (reset_ack_for_state) return send(FINGERSMC_PIL_RESET_ACK, nullptr, 0);
      if (error_on_state) {
        fingersmc_pil_error e{FINGERSMC_PIL_ERROR_NOT_CONFIGURED, f.type, f.seq, 0u, "state before options"};
        std::uint8_t p[FINGERSMC_PIL_ERROR_BYTES];
        fingersmc_pil_encode_error(&e, p);
        return send(FINGERSMC_PIL_ERROR, p, sizeof p);
      }
      fingersmc_pil_command c{};
      c.k = s.k + static_cast<std::uint32_t>(answer_k_offset);
      for (int i = 0; i < 3; ++i) c.u_Nm[i] = 2.0f * s.theta_rad[i];
      c.step_ticks = 21;
      std::uint8_t p[FINGERSMC_PIL_COMMAND_BYTES];
      fingersmc_pil_encode_command(&c, p);
      send(FINGERSMC_PIL_COMMAND, p, sizeof p);
    }
  }
  std::vector<std::uint8_t> rx_;
  std::deque<std::uint8_t> tx_;
  std::uint16_t seq_ = 0;
};

JointState<float> stateAt(float theta) {
  JointState<float> x;
  x.theta.setConstant(theta);
  return x;
}

/// The fault and message of what `f` throws.
template <class F>
PilError caught(F f) {
  try {
    f();
  } catch (const PilError& e) {
    return e;
  }
  FAIL("no PilError thrown");
  return PilError(PilFault::io, -1, "");
}

using std::chrono::milliseconds;

/// A reference of order 2 with distinct coefficients.
PolynomialReference<double> someReference() {
  PolynomialReference<double> r;
  r.order = 2;
  r.t_end_s = 1.0;
  r.t_mid_s = 0.5;
  r.half_span_s = 0.5;
  r.coeffs[0] = {0.1, 0.2, 0.3};
  r.coeffs[1] = {-0.4, 0.5, -0.6};
  r.coeffs[2] = {0.7, -0.8, 0.9};
  return r;
}

/// The host's side of a session: the handshake and the reference, then
/// `steps` samples.
void handshakeAndStep(ScriptedFirmware& fw, long steps) {
  pil::PilController c(fw, milliseconds(50), milliseconds(200));
  c.handshake(pil::SmcOptions{});
  c.loadReference(someReference(), 1e-3);
  for (long k = 0; k < steps; ++k) c.step(k, stateAt(0.1f));
}

// Each check below sets one ScriptedFirmware knob and expects the fault and
// the message that name that broken rule (and the sample, or "during
// set-up").

void checkProtocolVersion() {
  ScriptedFirmware fw;
  fw.version = 1;
  const PilError e = caught([&] { handshakeAndStep(fw, 0); });
  CHECK(e.fault() == PilFault::protocol);
  CHECK(std::string(e.what()) ==
        "pil: the firmware speaks protocol version 1, this host version 2 during set-up");
}

void checkCInterfaceMissing() {
  ScriptedFirmware fw;  // announces the SMC as a C++ class only
  pil::PilController c(fw, milliseconds(50), milliseconds(200));
  const PilError e = caught([&] { c.handshake(pil::SmcOptions{}, pil::PilInterface::c); });
  CHECK(e.fault() == PilFault::protocol);
  CHECK(std::string(e.what()) ==
        "pil: the firmware does not run the paper's SMC through the C interface during set-up");
}

void checkScalarType() {
  ScriptedFirmware fw;
  fw.scalar = FINGERSMC_PIL_SCALAR_FLOAT64;
  CHECK(caught([&] { handshakeAndStep(fw, 0); }).fault() == PilFault::protocol);
}

void checkOptionsDigest() {
  ScriptedFirmware fw;
  fw.digest_offset = 1;
  const PilError e = caught([&] { handshakeAndStep(fw, 0); });
  CHECK(e.fault() == PilFault::protocol);
  CHECK(std::string(e.what()).find("runs other options than the host sent") != std::string::npos);
}

void checkReferenceDigest() {
  ScriptedFirmware fw;
  fw.reference_digest_offset = 1;
  const PilError e = caught([&] { handshakeAndStep(fw, 0); });
  CHECK(e.fault() == PilFault::protocol);
  CHECK(std::string(e.what()).find("holds another reference than the host sent") != std::string::npos);
}

void checkAnswerForAnotherSample() {
  ScriptedFirmware fw;
  fw.answer_k_offset = 1;
  const PilError e = caught([&] { handshakeAndStep(fw, 3); });
  CHECK(e.fault() == PilFault::sequence);
  CHECK(std::string(e.what()) == "pil: the firmware answered sample 1 at sample 0");
}

void checkNoAnswer() {
  ScriptedFirmware fw;
  fw.silent_on_state = true;
  const PilError e = caught([&] { handshakeAndStep(fw, 3); });
  CHECK(e.fault() == PilFault::timeout);
  CHECK(e.sample() == 0);
  CHECK(std::string(e.what()) ==
        "pil: the firmware did not answer within 50 ms (scripted firmware) at sample 0");
}

void checkLinkFailsWhileSending() {
  ScriptedFirmware fw;
  fw.gone_on_state = true;
  const PilError e = caught([&] { handshakeAndStep(fw, 3); });
  CHECK(e.fault() == PilFault::target_exited);
  CHECK(std::string(e.what()) == "pil: the target went away at sample 0");
}

void checkErrorMessage() {
  ScriptedFirmware fw;
  fw.error_on_state = true;
  const PilError e = caught([&] { handshakeAndStep(fw, 3); });
  CHECK(e.fault() == PilFault::firmware_error);
  CHECK(std::string(e.what()).find("rejected the host's state frame: state before options (error code 6") !=
        std::string::npos);
}

void checkWrongMessageType() {
  ScriptedFirmware fw;
  fw.reset_ack_for_state = true;
  const PilError e = caught([&] { handshakeAndStep(fw, 3); });
  CHECK(e.fault() == PilFault::protocol);
  CHECK(std::string(e.what()) == "pil: expected a command message, the firmware sent reset-ack at sample 0");
}

void checkNoHandshake() {
  ScriptedFirmware fw;
  fw.silent_on_hello = true;
  pil::PilController c(fw, milliseconds(50), milliseconds(1200));
  const PilError e = caught([&] { c.handshake(pil::SmcOptions{}); });
  CHECK(e.fault() == PilFault::timeout);
  CHECK(std::string(e.what()) ==
        "pil: the firmware did not answer the hello within 1200 ms (scripted firmware) during set-up");
  CHECK(fw.hellos == 3);  // at 0, 500 and 1000 ms
}

}  // namespace

TEST_CASE("PilController runs the protocol with a conforming firmware", "[pil]") {
  ScriptedFirmware fw;
  pil::PilController c(fw, std::chrono::milliseconds(50), std::chrono::milliseconds(200));
  const pil::PilIdentity id = c.handshake(pil::SmcOptions{});
  CHECK(id.version == FINGERSMC_PIL_VERSION);
  CHECK(id.build_id == 0x1234abcdu);
  CHECK(id.options_digest == pil::smcOptionsDigest(pil::SmcOptions{}));
  c.loadReference(someReference(), 1e-3);
  CHECK(fw.have_reference);
  c.reset(JointVector<float>::Zero());
  for (long k = 0; k < 3; ++k) {
    const pil::PilCommand cmd = c.step(k, stateAt(0.25f * static_cast<float>(k)));
    CHECK(cmd.k == k);
    CHECK(cmd.u_Nm(1) == 0.5f * static_cast<float>(k));
    CHECK(cmd.step_ticks == 21u);
  }
}

TEST_CASE("PilController names each protocol fault and its sample", "[pil]") {
  SECTION("protocol version") { checkProtocolVersion(); }
  SECTION("the C interface asked of a firmware without it") { checkCInterfaceMissing(); }
  SECTION("scalar type") { checkScalarType(); }
  SECTION("options digest") { checkOptionsDigest(); }
  SECTION("reference digest") { checkReferenceDigest(); }
  SECTION("answer for another sample") { checkAnswerForAnotherSample(); }
  SECTION("no answer") { checkNoAnswer(); }
  SECTION("a link that fails while the host sends") { checkLinkFailsWhileSending(); }
  SECTION("error message") { checkErrorMessage(); }
  SECTION("wrong message type") { checkWrongMessageType(); }
  SECTION("no handshake at all: hellos repeat until the handshake timeout") { checkNoHandshake(); }
}

TEST_CASE("QemuTarget reports a missing QEMU, a missing image and a QEMU that exits", "[pil]") {
  pil::QemuOptions q;
  q.image = "/nonexistent/pil_firmware.elf";
  CHECK(caught([&] { pil::QemuTarget t(q); }).fault() == PilFault::io);
  q.image = "/dev/null";
  q.executable = "fingersmc-no-such-qemu";
  const PilError missing = caught([&] { pil::QemuTarget t(q); });
  CHECK(missing.fault() == PilFault::qemu_missing);
  CHECK(std::string(missing.what()) ==
        "pil: fingersmc-no-such-qemu not found on PATH (scripts/install-deps.sh --embedded installs it) "
        "during set-up");
  q.executable = "false";  // exits with status 1 at once, as a QEMU refusing its arguments
  const PilError exited = caught([&] { pil::QemuTarget t(q); });
  CHECK(exited.fault() == PilFault::target_exited);
  CHECK(std::string(exited.what()) ==
        "pil: QEMU (null) exited with status 1 before opening its UART socket during set-up");
}

TEST_CASE("SerialTarget passes every byte value through raw mode", "[pil]") {
  CHECK_THROWS_AS(pil::SerialTarget("/dev/null", 123), std::invalid_argument);
  CHECK(caught([] { pil::SerialTarget t("/dev/null", 115200); }).fault() == PilFault::io);

  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  REQUIRE(master >= 0);
  REQUIRE(::grantpt(master) == 0);
  REQUIRE(::unlockpt(master) == 0);
  const std::string slave = ::ptsname(master);
  {
    pil::SerialTarget t(slave, 115200);
    // 0x00 delimiters, XON/XOFF, CR, LF, ^C, ^D and 0xFF: a cooked terminal would eat or change each.
    const std::vector<std::uint8_t> bytes = {0x00, 0x11, 0x13, 0x0D, 0x0A, 0x03, 0x04, 0x7F, 0xFF, 0x00};
    t.write(bytes.data(), bytes.size());
    std::vector<std::uint8_t> got(bytes.size());
    std::size_t n = 0;
    while (n < got.size()) {
      const ssize_t r = ::read(master, got.data() + n, got.size() - n);
      REQUIRE(r > 0);
      n += static_cast<std::size_t>(r);
    }
    CHECK(got == bytes);
    REQUIRE(::write(master, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()));
    std::vector<std::uint8_t> back(bytes.size());
    n = 0;
    const auto deadline = pil::Clock::now() + std::chrono::seconds(5);
    while (n < back.size()) {
      const std::size_t r = t.read(back.data() + n, back.size() - n, deadline);
      REQUIRE(r > 0);
      n += r;
    }
    CHECK(back == bytes);
    // Nothing more: a read returns 0 at its deadline.
    std::uint8_t extra;
    CHECK(t.read(&extra, 1, pil::Clock::now() + std::chrono::milliseconds(20)) == 0u);
  }
  ::close(master);
}
