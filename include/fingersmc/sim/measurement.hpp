// SPDX-License-Identifier: BSD-3-Clause
// The sensor between the simulated finger and the controller: Gaussian
// noise, angle quantization and a one-sample delay, reproducible on every
// platform (an explicit PRNG and Box-Muller instead of <random>'s
// distributions, whose output differs between standard libraries). Host only.
#pragma once

#include <cstdint>

#include "fingersmc/status.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc::sim {

/// Sensor model. The default is a perfect sensor.
struct MeasurementOptions {
  /// Standard deviation of white Gaussian noise on each angle [rad]. Default 0.
  double angle_noise_std_rad = 0;
  /// Standard deviation of white Gaussian noise on each rate [rad/s]. Default 0.
  double rate_noise_std_rad_s = 0;
  /// Encoder resolution [rad]: the noisy angle is rounded to the nearest
  /// multiple. Default 0 (no quantization).
  double angle_quantum_rad = 0;
  /// The controller at t_k sees the measurement taken at t_{k-1} (at k = 0
  /// the one at t_0). Default false.
  bool one_sample_delay = false;
  /// Seed of the noise generator; equal seeds give equal noise everywhere.
  std::uint64_t seed = 1;

  /// Reports each bad field ("angle_noise_std_rad", ...): negative or
  /// non-finite values.
  static ValidationReport validate(const MeasurementOptions& o) noexcept;
};

/// A portable generator: SplitMix64 seeding xoshiro256** (Blackman and
/// Vigna), standard normals by the Box-Muller transform. Same sequence on
/// every compiler and standard library.
class NormalGenerator {
 public:
  explicit NormalGenerator(std::uint64_t seed) noexcept;
  /// Next 64 random bits.
  std::uint64_t nextBits() noexcept;
  /// Uniform in (0, 1) (never 0, so log() is safe).
  double nextUniform() noexcept;
  /// Standard normal N(0, 1); Box-Muller yields pairs, the second is cached.
  double nextNormal() noexcept;

 private:
  std::uint64_t s_[4];
  double cached_ = 0;
  bool has_cached_ = false;
};

/// Applies the sensor model once per sample: measure(true state at t_k)
/// returns what the controller sees at t_k.
class Sensor {
 public:
  explicit Sensor(const MeasurementOptions& o) noexcept;
  /// Angle: round(theta + noise, quantum); rate: omega + noise; then the
  /// optional one-sample delay. Noise draws: 3 angle then 3 rate normals
  /// per call, only for a non-zero standard deviation.
  JointState<double> measure(const JointState<double>& truth) noexcept;

 private:
  MeasurementOptions o_;
  NormalGenerator gen_;
  JointState<double> previous_{};
  bool has_previous_ = false;
};

}  // namespace fingersmc::sim
