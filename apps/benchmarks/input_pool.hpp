// SPDX-License-Identifier: BSD-3-Clause
// A pool of varied, plausible inputs that every benchmark cycles through,
// so that the compiler cannot fold a constant input and the branch
// predictor cannot learn one path (docs/performance.md, "Method").
#pragma once

#include <cstddef>
#include <random>
#include <vector>

#include "fingersmc/types.hpp"

namespace fingersmc::bench {

/// Pool size: a power of two (the index is masked, not divided), long
/// enough that a branch predictor cannot learn the sequence. The pool
/// (152 KiB at double) lives in L2 and is read in order, which the
/// hardware prefetcher hides.
inline constexpr std::size_t kPoolSize = 1024;
inline constexpr std::size_t kPoolMask = kPoolSize - 1;

/// One input sample: a state, a torque and a reference.
template <class Scalar>
struct InputSample {
  JointState<Scalar> state;     ///< th in a finger's range, th' up to 10 rad/s
  JointVector<Scalar> u_Nm;     ///< generalized torque of the scenario's size
  ReferenceSample<Scalar> ref;  ///< reference near the state
  Scalar t_s = Scalar(0);       ///< a time inside the default reference's span
};

/// The pool, from a fixed seed so that every run times the same inputs.
/// Angles -0.3..1.7 rad (past straight to fully flexed), rates +-10 rad/s,
/// torques +-10 mN m (the paper scenario's peak is a few mN m), the
/// reference within 0.05 rad / 0.5 rad/s of the state (a tracking loop).
template <class Scalar>
std::vector<InputSample<Scalar>> makeInputPool(unsigned seed = 20070611u) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-0.3, 1.7), rate(-10.0, 10.0), torque(-0.01, 0.01),
      near(-1.0, 1.0), time(0.0, 0.96);
  std::vector<InputSample<Scalar>> pool(kPoolSize);
  for (InputSample<Scalar>& s : pool) {
    for (int i = 0; i < kJoints; ++i) {
      s.state.theta(i) = static_cast<Scalar>(angle(rng));
      s.state.omega(i) = static_cast<Scalar>(rate(rng));
      s.u_Nm(i) = static_cast<Scalar>(torque(rng));
      s.ref.theta(i) = s.state.theta(i) + static_cast<Scalar>(0.05 * near(rng));
      s.ref.omega(i) = s.state.omega(i) + static_cast<Scalar>(0.5 * near(rng));
      s.ref.alpha(i) = static_cast<Scalar>(50.0 * near(rng));
    }
    s.t_s = static_cast<Scalar>(time(rng));
  }
  return pool;
}

}  // namespace fingersmc::bench
