// SPDX-License-Identifier: BSD-3-Clause
// The processor-in-the-loop protocol on the host alone: CRC-32, COBS, the
// frame checks that tell a lost byte from a flipped bit, the message
// layouts of docs/embedded.md and the options digest.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "fingersmc/pil/messages.h"
#include "fingersmc/pil/reference_wire.hpp"
#include "fingersmc/pil/smc_options_wire.hpp"

namespace {

std::vector<std::uint8_t> cobsEncode(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(FINGERSMC_PIL_COBS_MAX_ENCODED(in.size()));
  const std::size_t n = fingersmc_pil_cobs_encode(in.data(), in.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

std::uint32_t bitsOf(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

std::uint32_t u32At(const std::uint8_t* p, std::size_t at) { return fingersmc_pil_get_u32(p, &at); }

std::uint64_t u64At(const std::uint8_t* p, std::size_t at) {
  const std::uint64_t lo = fingersmc_pil_get_u32(p, &at);
  return lo | (static_cast<std::uint64_t>(fingersmc_pil_get_u32(p, &at)) << 32);
}

std::uint64_t bitsOf(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

// An encoded frame without its delimiter, ready for fingersmc_pil_frame_decode.
std::vector<std::uint8_t> frameOf(std::uint8_t type, std::uint16_t seq, const std::uint8_t* payload,
                                  std::size_t n) {
  std::vector<std::uint8_t> f(FINGERSMC_PIL_MAX_FRAME_BYTES);
  const std::size_t m = fingersmc_pil_frame_encode(type, seq, payload, n, f.data(), f.size());
  REQUIRE(m > 1u);
  REQUIRE(f[m - 1u] == 0u);
  f.resize(m - 1u);
  return f;
}

fingersmc_pil_frame_result decode(const std::vector<std::uint8_t>& f, fingersmc_pil_frame& out) {
  static std::uint8_t scratch[FINGERSMC_PIL_MAX_RAW_BYTES];
  return fingersmc_pil_frame_decode(f.data(), f.size(), scratch, sizeof scratch, &out);
}

}  // namespace

TEST_CASE("PIL CRC-32 is the ISO-HDLC CRC (check value of 123456789)", "[pil]") {
  const char* check = "123456789";
  CHECK(fingersmc_pil_crc32(reinterpret_cast<const std::uint8_t*>(check), 9) == 0xCBF43926u);
  CHECK(fingersmc_pil_crc32(nullptr, 0) == 0u);
}

TEST_CASE("PIL COBS encodes the published examples", "[pil]") {
  CHECK(cobsEncode({0x00}) == std::vector<std::uint8_t>{0x01, 0x01});
  CHECK(cobsEncode({0x00, 0x00}) == std::vector<std::uint8_t>{0x01, 0x01, 0x01});
  CHECK(cobsEncode({0x11, 0x22, 0x00, 0x33}) == std::vector<std::uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33});
  CHECK(cobsEncode({0x11, 0x22, 0x33, 0x44}) == std::vector<std::uint8_t>{0x05, 0x11, 0x22, 0x33, 0x44});
  std::vector<std::uint8_t> run;
  for (int i = 1; i <= 254; ++i) run.push_back(static_cast<std::uint8_t>(i));
  std::vector<std::uint8_t> expected(run.size() + 1u, 0xFF);
  std::copy(run.begin(), run.end(), expected.begin() + 1);
  CHECK(cobsEncode(run) == expected);  // a full block at the end: no empty block after it
  run.push_back(0xFF);
  expected.push_back(0x02);
  expected.push_back(0xFF);
  CHECK(cobsEncode(run) == expected);
}

TEST_CASE("PIL COBS round-trips any bytes and never emits a zero", "[pil]") {
  std::mt19937 gen(7);
  for (std::size_t n = 0; n < 700; n += 13) {
    std::vector<std::uint8_t> in(n);
    for (auto& b : in) b = static_cast<std::uint8_t>(gen() % 4u == 0u ? 0u : gen() % 256u);
    const std::vector<std::uint8_t> enc = cobsEncode(in);
    REQUIRE(!enc.empty());
    CHECK(std::find(enc.begin(), enc.end(), std::uint8_t{0}) == enc.end());
    CHECK(enc.size() <= FINGERSMC_PIL_COBS_MAX_ENCODED(n));
    std::vector<std::uint8_t> dec(n + 1);
    const std::size_t m = fingersmc_pil_cobs_decode(enc.data(), enc.size(), dec.data(), dec.size());
    REQUIRE(m == n);
    dec.resize(m);
    CHECK(dec == in);
  }
  std::uint8_t out[8];
  const std::uint8_t with_zero[] = {0x03, 0x11, 0x00};
  CHECK(fingersmc_pil_cobs_decode(with_zero, 3, out, sizeof out) == static_cast<std::size_t>(-1));
  const std::uint8_t overrun[] = {0x05, 0x11};
  CHECK(fingersmc_pil_cobs_decode(overrun, 2, out, sizeof out) == static_cast<std::size_t>(-1));
  std::uint8_t small = 0;
  CHECK(fingersmc_pil_cobs_decode(overrun + 0, 0, &small, 0) == 0u);
  const std::uint8_t too_long[] = {0x03, 0x11, 0x22};
  CHECK(fingersmc_pil_cobs_decode(too_long, 3, out, 1) == static_cast<std::size_t>(-1));
}

TEST_CASE("PIL frames tell a lost byte from a flipped bit", "[pil]") {
  fingersmc_pil_state s{};
  s.k = 0x01020304u;
  for (int i = 0; i < 3; ++i) {
    s.theta_rad[i] = 0.1f * static_cast<float>(i + 1);
  }
  s.omega_rad_s[0] = 0.0f;  // zeros exercise the stuffing
  s.omega_rad_s[1] = 2.0f;
  s.omega_rad_s[2] = -0.0f;
  std::uint8_t p[FINGERSMC_PIL_STATE_BYTES];
  fingersmc_pil_encode_state(&s, p);
  const std::vector<std::uint8_t> good = frameOf(FINGERSMC_PIL_STATE, 0xBEEF, p, sizeof p);

  fingersmc_pil_frame f;
  REQUIRE(decode(good, f) == FINGERSMC_PIL_FRAME_OK);
  CHECK(f.type == FINGERSMC_PIL_STATE);
  CHECK(f.seq == 0xBEEF);
  REQUIRE(f.payload_bytes == FINGERSMC_PIL_STATE_BYTES);
  fingersmc_pil_state back;
  fingersmc_pil_decode_state(f.payload, &back);
  CHECK(back.k == s.k);
  CHECK(std::memcmp(back.theta_rad, s.theta_rad, sizeof s.theta_rad) == 0);
  CHECK(bitsOf(back.omega_rad_s[2]) == 0x80000000u);  // -0 travels as is

  // Every single lost byte: the wrong length, or stuffing that no longer
  // parses (a code byte lost); never accepted. The type byte (encoded byte
  // 1) is the exception: without it, or with a bit of it flipped, the
  // frame reads as another type, and the check that fails is that type's
  // length or the CRC.
  const std::size_t type_at = 1;
  std::vector<std::uint8_t> no_type = good;
  no_type.erase(no_type.begin() + static_cast<long>(type_at));
  CHECK(decode(no_type, f) == FINGERSMC_PIL_FRAME_BAD_CRC);
  for (std::size_t i = 0; i < good.size(); ++i) {
    if (i == type_at) continue;
    std::vector<std::uint8_t> lost = good;
    lost.erase(lost.begin() + static_cast<long>(i));
    const fingersmc_pil_frame_result r = decode(lost, f);
    INFO("lost byte " << i << ", result " << r);
    CHECK((r == FINGERSMC_PIL_FRAME_BAD_LENGTH || r == FINGERSMC_PIL_FRAME_BAD_COBS));
  }
  // A lost data byte is a length fault, not a CRC fault.
  std::vector<std::uint8_t> lost = good;
  lost.erase(lost.begin() + 10);
  CHECK(decode(lost, f) == FINGERSMC_PIL_FRAME_BAD_LENGTH);
  // Every single flipped bit of a data byte (not a COBS code, not to zero): a CRC fault.
  std::vector<bool> is_code(good.size(), false);
  for (std::size_t at = 0; at < good.size(); at += good[at]) is_code[at] = true;
  for (std::size_t i = 0; i < good.size(); ++i) {
    if (is_code[i] || i == type_at) continue;
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> flipped = good;
      flipped[i] = static_cast<std::uint8_t>(flipped[i] ^ (1u << bit));
      if (flipped[i] == 0u) continue;
      CHECK(decode(flipped, f) == FINGERSMC_PIL_FRAME_BAD_CRC);
    }
  }
  // An intact frame of a type nobody knows.
  std::uint8_t raw[7] = {0x55, 0x01, 0x00, 0, 0, 0, 0};
  std::size_t at = 3;
  fingersmc_pil_put_u32(raw, &at, fingersmc_pil_crc32(raw, 3));
  std::vector<std::uint8_t> unknown = cobsEncode(std::vector<std::uint8_t>(raw, raw + 7));
  CHECK(decode(unknown, f) == FINGERSMC_PIL_FRAME_UNKNOWN_TYPE);
  // Encoding refuses a payload of the wrong length for its type.
  std::uint8_t out[FINGERSMC_PIL_MAX_FRAME_BYTES];
  CHECK(fingersmc_pil_frame_encode(FINGERSMC_PIL_STATE, 0, p, sizeof p - 1u, out, sizeof out) == 0u);
  CHECK(fingersmc_pil_frame_encode(FINGERSMC_PIL_STATE, 0, p, sizeof p, out, 10) == 0u);
}

TEST_CASE("PIL messages keep the documented layout", "[pil]") {
  fingersmc_pil_command c{};
  c.k = 7;
  c.u_Nm[0] = 1.25f;
  c.u_eq_hat_Nm[2] = -3.5f;
  c.status = 2;
  c.allocation_status = 1;
  c.fault = 1;
  c.fault_count = 9;
  c.step_ticks = 1234;
  std::uint8_t p[FINGERSMC_PIL_COMMAND_BYTES];
  fingersmc_pil_encode_command(&c, p);
  CHECK(u32At(p, 0) == 7u);
  CHECK(u32At(p, 4) == bitsOf(1.25f));           // u[0]
  CHECK(u32At(p, 4 + 14 * 4) == bitsOf(-3.5f));  // u_eq_hat[2], the 15th real
  CHECK(p[64] == 2u);
  CHECK(p[65] == 1u);
  CHECK(p[66] == 1u);
  CHECK(u32At(p, 68) == 9u);
  CHECK(u32At(p, 72) == 1234u);
  fingersmc_pil_command back;
  fingersmc_pil_decode_command(p, &back);
  CHECK(back.step_ticks == 1234u);
  CHECK(back.u_eq_hat_Nm[2] == -3.5f);

  fingersmc_pil_handshake h{FINGERSMC_PIL_VERSION,
                            FINGERSMC_PIL_SCALAR_FLOAT32,
                            FINGERSMC_PIL_CAUSE_HELLO,
                            0xdeadbeefu,
                            2u,
                            0x11223344u};
  std::uint8_t q[FINGERSMC_PIL_HANDSHAKE_BYTES];
  fingersmc_pil_encode_handshake(&h, q);
  CHECK(q[0] == FINGERSMC_PIL_VERSION);
  CHECK(q[2] == FINGERSMC_PIL_SCALAR_FLOAT32);
  CHECK(q[3] == FINGERSMC_PIL_CAUSE_HELLO);
  CHECK(u32At(q, 4) == 0xdeadbeefu);
  CHECK(u32At(q, 12) == 0x11223344u);

  fingersmc_pil_error e{};
  e.code = FINGERSMC_PIL_ERROR_BAD_CRC;
  std::memset(e.text, 'x', sizeof e.text);  // not terminated by the sender
  std::uint8_t r[FINGERSMC_PIL_ERROR_BYTES];
  fingersmc_pil_encode_error(&e, r);
  fingersmc_pil_error eb;
  fingersmc_pil_decode_error(r, &eb);
  CHECK(eb.code == FINGERSMC_PIL_ERROR_BAD_CRC);
  CHECK(std::strlen(eb.text) == sizeof eb.text - 1u);
}

TEST_CASE("PIL SMC options: documented order, round trip and digest", "[pil]") {
  fingersmc::pil::SmcOptions o;
  o.dt_s = 0.002f;
  o.model.mass_kg(0) = 0.0123f;
  o.lambda_per_s(1) = 42.0f;
  o.gamma_per_s(2) = 777.0f;
  o.filter_tau_s = 0.003f;
  o.allocation.max_extensor_N(2) = 5.0f;
  o.discretization = fingersmc::FilterDiscretization::backward_euler;
  o.filter_start = fingersmc::FilterStart::zero;
  const fingersmc_pil_options w = fingersmc::pil::smcOptionsToWire(o);
  std::uint8_t p[FINGERSMC_PIL_OPTIONS_BYTES];
  fingersmc_pil_encode_options(&w, p);
  CHECK(p[0] == FINGERSMC_PIL_CONTROLLER_SMC);
  CHECK(p[1] == 1u);
  CHECK(p[2] == 1u);
  CHECK(p[3] == FINGERSMC_PIL_INTERFACE_CPP);
  CHECK(u32At(p, 4) == bitsOf(0.002f));           // real 0: dt_s
  CHECK(u32At(p, 8) == bitsOf(0.0123f));          // real 1: mass_kg[0]
  CHECK(u32At(p, 4 + 4 * 38) == bitsOf(5.0f));    // real 38: max_extensor_N[2]
  CHECK(u32At(p, 4 + 4 * 40) == bitsOf(42.0f));   // real 40: gains[1] = lambda[1]
  CHECK(u32At(p, 4 + 4 * 44) == bitsOf(777.0f));  // real 44: gains[5] = gamma[2]
  CHECK(u32At(p, 4 + 4 * 45) == bitsOf(0.003f));  // real 45: gains[6] = filter_tau_s
  CHECK(u32At(p, 4 + 4 * 54) == 0u);              // last gain slot unused
  CHECK(fingersmc::pil::smcOptionsDigest(o) == fingersmc_pil_crc32(p, sizeof p));

  fingersmc_pil_options wb;
  fingersmc_pil_decode_options(p, &wb);
  fingersmc::pil::SmcOptions back;
  REQUIRE(fingersmc::pil::smcOptionsFromWire(wb, back));
  CHECK(fingersmc::pil::smcOptionsDigest(back) == fingersmc::pil::smcOptionsDigest(o));
  CHECK(back.gamma_per_s(2) == 777.0f);
  CHECK(back.allocation.max_flexor_N(0) == std::numeric_limits<float>::infinity());
  CHECK(back.filter_start == fingersmc::FilterStart::zero);

  // One ulp in one gain changes the digest.
  fingersmc::pil::SmcOptions nudged = o;
  nudged.gamma_per_s(0) = std::nextafter(nudged.gamma_per_s(0), 1e9f);
  CHECK(fingersmc::pil::smcOptionsDigest(nudged) != fingersmc::pil::smcOptionsDigest(o));
  // Another controller kind or an unknown enum is refused, not guessed.
  fingersmc_pil_options other = w;
  other.controller = FINGERSMC_PIL_CONTROLLER_PID;
  CHECK_FALSE(fingersmc::pil::smcOptionsFromWire(other, back));
  other = w;
  other.discretization = 2;
  CHECK_FALSE(fingersmc::pil::smcOptionsFromWire(other, back));
  other = w;
  other.interface = 2;
  CHECK_FALSE(fingersmc::pil::smcOptionsFromWire(other, back));
  // The interface is part of what the digest covers.
  const fingersmc_pil_options through_c = fingersmc::pil::smcOptionsToWire(o, FINGERSMC_PIL_INTERFACE_C);
  CHECK(through_c.interface == FINGERSMC_PIL_INTERFACE_C);
  CHECK(fingersmc::pil::smcOptionsDigest(o, FINGERSMC_PIL_INTERFACE_C) !=
        fingersmc::pil::smcOptionsDigest(o));
}

TEST_CASE("PIL reference: documented order, binary64 bit patterns, checks and digest", "[pil]") {
  fingersmc::PolynomialReference<double> r;
  r.order = 6;
  r.t_begin_s = 0.0;
  r.t_end_s = 0.96;
  r.t_mid_s = 0.48;
  r.half_span_s = 0.48;
  r.coeffs[0][0] = 0.1;
  r.coeffs[1][3] = -0.0;                  // -0 travels as is
  r.coeffs[2][6] = 4.9e-324;              // the smallest subnormal too
  r.coeffs[2][10] = -1.2345678901234567;  // the last slot: joint 3, power 10
  const double dt_s = 1e-3;
  const fingersmc_pil_reference w = fingersmc::pil::referenceToWire(r, dt_s);
  std::uint8_t p[FINGERSMC_PIL_REFERENCE_BYTES];
  fingersmc_pil_encode_reference(&w, p);
  CHECK(p[0] == 6u);
  CHECK((p[1] | p[2] | p[3]) == 0u);
  CHECK(u64At(p, 4) == bitsOf(1e-3));                  // dt_s
  CHECK(u64At(p, 4 + 8 * 2) == bitsOf(0.96));          // t_end_s
  CHECK(u64At(p, 4 + 8 * 4) == bitsOf(0.48));          // half_span_s
  CHECK(u64At(p, 44) == bitsOf(0.1));                  // coeffs[0][0]
  CHECK(u64At(p, 44 + 8 * (11 + 3)) == bitsOf(-0.0));  // coeffs[1][3]
  CHECK(u64At(p, 44 + 8 * (22 + 6)) == 1u);            // coeffs[2][6], subnormal
  CHECK(u64At(p, 44 + 8 * 32) == bitsOf(-1.2345678901234567));
  CHECK(44u + 8u * 33u == FINGERSMC_PIL_REFERENCE_BYTES);
  CHECK(fingersmc::pil::referenceDigest(r, dt_s) == fingersmc_pil_crc32(p, sizeof p));

  fingersmc_pil_reference wb;
  fingersmc_pil_decode_reference(p, &wb);
  fingersmc::PolynomialReference<double> back;
  double dt_back = 0.0;
  REQUIRE(fingersmc::pil::referenceFromWire(wb, back, dt_back));
  CHECK(dt_back == dt_s);
  CHECK(fingersmc::pil::referenceDigest(back, dt_back) == fingersmc::pil::referenceDigest(r, dt_s));
  for (std::uint32_t k : {0u, 1u, 480u, 961u, 2000u}) {
    const fingersmc::ReferenceSample<float> a = fingersmc::pil::floatReferenceAt(back, dt_back, k);
    const fingersmc::ReferenceSample<double> d = r.evaluate(static_cast<double>(k) * dt_s);
    CHECK(a.theta == d.theta.cast<float>());
    CHECK(a.alpha == d.alpha.cast<float>());
  }

  // One ulp of one coefficient, or of the period, changes the digest.
  fingersmc::PolynomialReference<double> nudged = r;
  nudged.coeffs[1][1] = std::nextafter(0.0, 1.0);
  CHECK(fingersmc::pil::referenceDigest(nudged, dt_s) != fingersmc::pil::referenceDigest(r, dt_s));
  CHECK(fingersmc::pil::referenceDigest(r, std::nextafter(dt_s, 1.0)) !=
        fingersmc::pil::referenceDigest(r, dt_s));

  // Each out-of-range field is refused, and nothing is written.
  const auto refused = [&](void (*spoil)(fingersmc_pil_reference&)) {
    fingersmc_pil_reference bad = w;
    spoil(bad);
    fingersmc::PolynomialReference<double> out;
    double dt_out = -1.0;
    const bool ok = fingersmc::pil::referenceFromWire(bad, out, dt_out);
    return !ok && dt_out == -1.0 && out.order == 0;
  };
  CHECK(refused([](fingersmc_pil_reference& b) { b.order = 11; }));
  CHECK(refused([](fingersmc_pil_reference& b) { b.dt_s = 0.0; }));
  CHECK(refused([](fingersmc_pil_reference& b) { b.dt_s = std::numeric_limits<double>::infinity(); }));
  CHECK(refused([](fingersmc_pil_reference& b) { b.half_span_s = -0.48; }));
  CHECK(refused([](fingersmc_pil_reference& b) { b.t_end_s = -1.0; }));
  CHECK(refused([](fingersmc_pil_reference& b) { b.t_mid_s = std::numeric_limits<double>::quiet_NaN(); }));
  CHECK(
      refused([](fingersmc_pil_reference& b) { b.coeffs[2][9] = std::numeric_limits<double>::quiet_NaN(); }));
}
