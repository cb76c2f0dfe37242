// SPDX-License-Identifier: BSD-3-Clause
// The sines and cosines of one configuration, computed once and shared by
// the kinematics, M, C, G and the tendon map.
#pragma once

#include <cmath>

#include "fingersmc/types.hpp"

namespace fingersmc {

/// Sines and cosines of a configuration theta (spec 1). Three sin/cos pairs
/// are evaluated; the sums theta_12, theta_123 (absolute link angles) and
/// theta_23 (link 3 relative to link 1) come from the addition theorems,
/// which cost a few multiplications instead of three more sin/cos pairs.
template <class Scalar>
struct Trig {
  Scalar s1, c1, s2, c2, s3, c3;  ///< sin/cos of the joint angles theta_i
  Scalar s12, c12;                ///< sin/cos(theta_1 + theta_2)
  Scalar s23, c23;                ///< sin/cos(theta_2 + theta_3)
  Scalar s123, c123;              ///< sin/cos(theta_1 + theta_2 + theta_3)

  explicit Trig(const JointVector<Scalar>& theta) noexcept {
    using std::cos;
    using std::sin;
    s1 = sin(theta(0));
    c1 = cos(theta(0));
    s2 = sin(theta(1));
    c2 = cos(theta(1));
    s3 = sin(theta(2));
    c3 = cos(theta(2));
    s12 = s1 * c2 + c1 * s2;
    c12 = c1 * c2 - s1 * s2;
    s23 = s2 * c3 + c2 * s3;
    c23 = c2 * c3 - s2 * s3;
    s123 = s12 * c3 + c12 * s3;
    c123 = c12 * c3 - s12 * s3;
  }
};

}  // namespace fingersmc
