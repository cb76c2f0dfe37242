// SPDX-License-Identifier: BSD-3-Clause
// Portable noise (xoshiro256**, Box-Muller) and the sensor model.
#include "fingersmc/sim/measurement.hpp"

#include <cmath>

#include "fingersmc/constants.hpp"

namespace fingersmc::sim {

ValidationReport MeasurementOptions::validate(const MeasurementOptions& o) noexcept {
  ValidationReport r;
  checkNonNegativeFinite(r, "angle_noise_std_rad", o.angle_noise_std_rad);
  checkNonNegativeFinite(r, "rate_noise_std_rad_s", o.rate_noise_std_rad_s);
  checkNonNegativeFinite(r, "angle_quantum_rad", o.angle_quantum_rad);
  return r;
}

namespace {
std::uint64_t splitMix64(std::uint64_t& x) noexcept {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
}  // namespace

NormalGenerator::NormalGenerator(std::uint64_t seed) noexcept {
  // SplitMix64 fills the state, as the xoshiro authors recommend (never all zero).
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitMix64(x);
}

std::uint64_t NormalGenerator::nextBits() noexcept {
  // xoshiro256** 1.0 (Blackman, Vigna 2018).
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double NormalGenerator::nextUniform() noexcept {
  // The top 53 bits, offset by half a unit: strictly inside (0, 1).
  return (static_cast<double>(nextBits() >> 11) + 0.5) * 0x1.0p-53;
}

double NormalGenerator::nextNormal() noexcept {
  if (has_cached_) {
    has_cached_ = false;
    return cached_;
  }
  // Box-Muller: two uniforms give two independent standard normals.
  const double u1 = nextUniform();
  const double u2 = nextUniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = Constants<double>::two_pi * u2;
  cached_ = radius * std::sin(angle);
  has_cached_ = true;
  return radius * std::cos(angle);
}

Sensor::Sensor(const MeasurementOptions& o) noexcept : o_(o), gen_(o.seed) {}

JointState<double> Sensor::measure(const JointState<double>& truth) noexcept {
  JointState<double> m = truth;
  if (o_.angle_noise_std_rad > 0.0) {
    for (int i = 0; i < kJoints; ++i) m.theta(i) += o_.angle_noise_std_rad * gen_.nextNormal();
  }
  if (o_.rate_noise_std_rad_s > 0.0) {
    for (int i = 0; i < kJoints; ++i) m.omega(i) += o_.rate_noise_std_rad_s * gen_.nextNormal();
  }
  if (o_.angle_quantum_rad > 0.0) {
    for (int i = 0; i < kJoints; ++i)
      m.theta(i) = o_.angle_quantum_rad * std::round(m.theta(i) / o_.angle_quantum_rad);
  }
  if (!o_.one_sample_delay) return m;
  const JointState<double> seen = has_previous_ ? previous_ : m;
  previous_ = m;
  has_previous_ = true;
  return seen;
}

}  // namespace fingersmc::sim
