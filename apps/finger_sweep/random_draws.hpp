// SPDX-License-Identifier: BSD-3-Clause
// The random parameters of one sweep run, drawn from a portable
// generator so that the same (seed, run index) gives the same numbers on
// every compiler, standard library and thread count: SplitMix64 and an
// explicit uniform transform, never <random>'s distributions.
#pragma once

#include <cstdint>
#include <limits>

#include "fingersmc/types.hpp"

namespace finger_sweep {

/// SplitMix64 (Steele, Lea, Flood 2014): 64-bit state, one multiply-xorshift
/// mix per output. Fast, full period 2^64, passes BigCrush; ample for
/// drawing a few dozen parameters per run.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) noexcept : state_(state) {}
  std::uint64_t next() noexcept {
    state_ += 0x9E3779B97F4A7C15ULL;
    return mix(state_);
  }
  /// Uniform in [0, 1): the top 53 bits times 2^-53 (every value exact).
  double uniform01() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// The output function alone (a bijection of 64-bit words).
  static std::uint64_t mix(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// The generator state of run `index` of a sweep with `seed`: both mixed,
/// so neighbouring seeds and neighbouring runs give unrelated streams.
inline std::uint64_t runSeed(std::uint64_t seed, std::uint64_t index) noexcept {
  return SplitMix64::mix(seed ^ SplitMix64::mix(index + 0x632BE59BD9B4E019ULL));
}

/// A closed interval [min, max] a parameter is drawn from, uniformly
/// (min == max: the value is fixed).
struct Range {
  double min = 0;
  double max = 0;
  double draw(SplitMix64& g) const noexcept { return min + (max - min) * g.uniform01(); }
};

/// What the sweep draws from, per run.
struct DrawRanges {
  /// Model error: each mass, inertia, length and viscous friction of the
  /// controller's model is the plant's times (1 + U(-f, f)), independently.
  double model_error_fraction = 0.2;
  Range fault_mu_Nm{5e-4, 5e-4};
  Range fault_time_s{0.5, 0.5};
  Range angle_noise_std_rad{0, 0};
  Range rate_noise_std_rad_s{0, 0};
  Range angle_quantum_rad{0, 0};
  /// Probability that a run has the one-sample measurement delay.
  double delay_probability = 0;
  /// Tendon force limit [N] on all six tendons; infinite: no limit.
  Range force_limit_N{0, 0};
  bool force_limited = false;
};

/// The drawn values of one run (the first columns of its CSV row).
struct RunDraw {
  std::uint64_t run_seed = 0;  ///< generator state the run started from
  fingersmc::JointVector<double> mass_scale = fingersmc::JointVector<double>::Ones();
  fingersmc::JointVector<double> inertia_scale = fingersmc::JointVector<double>::Ones();
  fingersmc::JointVector<double> length_scale = fingersmc::JointVector<double>::Ones();
  fingersmc::JointVector<double> viscous_scale = fingersmc::JointVector<double>::Ones();
  double fault_mu_Nm = 0;
  double fault_time_s = 0;
  double angle_noise_std_rad = 0;
  double rate_noise_std_rad_s = 0;
  double angle_quantum_rad = 0;
  bool delay = false;
  double force_limit_N = 0;       ///< +inf when not limited
  std::uint64_t sensor_seed = 0;  ///< seed of the run's measurement noise
};

/// Draws run `index`. The order of the draws is fixed and every value is
/// always drawn (a fixed range consumes its draw too), so that changing one
/// range never shifts the others: 12 model scales (mass, inertia, length,
/// viscous; MCP, PIP, DIP each), mu, t_fault, angle noise, rate noise,
/// quantum, delay, force limit, sensor seed.
inline RunDraw drawRun(const DrawRanges& r, std::uint64_t seed, std::uint64_t index) noexcept {
  RunDraw d;
  d.run_seed = runSeed(seed, index);
  SplitMix64 g(d.run_seed);
  const Range scale{1.0 - r.model_error_fraction, 1.0 + r.model_error_fraction};
  for (fingersmc::JointVector<double>* v :
       {&d.mass_scale, &d.inertia_scale, &d.length_scale, &d.viscous_scale}) {
    for (int i = 0; i < fingersmc::kJoints; ++i) (*v)(i) = scale.draw(g);
  }
  d.fault_mu_Nm = r.fault_mu_Nm.draw(g);
  d.fault_time_s = r.fault_time_s.draw(g);
  d.angle_noise_std_rad = r.angle_noise_std_rad.draw(g);
  d.rate_noise_std_rad_s = r.rate_noise_std_rad_s.draw(g);
  d.angle_quantum_rad = r.angle_quantum_rad.draw(g);
  d.delay = g.uniform01() < r.delay_probability;
  const double limit = r.force_limit_N.draw(g);
  d.force_limit_N = r.force_limited ? limit : std::numeric_limits<double>::infinity();
  d.sensor_seed = g.next();
  return d;
}

}  // namespace finger_sweep
