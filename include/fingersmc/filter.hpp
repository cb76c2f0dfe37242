// SPDX-License-Identifier: BSD-3-Clause
// The discrete first-order low-pass filter that estimates the equivalent
// control (paper eq. (15); spec 5).
#pragma once

#include <cmath>
#include <cstdint>

namespace fingersmc {

/// How the continuous filter 1 / (T s + 1) is turned into a sampled one.
enum class FilterDiscretization : std::uint8_t {
  /// Exact for an input held constant over each sample (spec 5, default):
  /// y_k = p y_{k-1} + (1 - p) x_{k-1}, p = exp(-dt / T).
  zero_order_hold,
  /// Backward Euler, T (y_k - y_{k-1}) / dt = x_{k-1} - y_k:
  /// y_k = p y_{k-1} + (1 - p) x_{k-1}, p = T / (T + dt). Slightly slower
  /// (p is larger) and the customary choice of many firmware codes.
  backward_euler,
};

/// The pole p of the sampled filter y_k = p y_{k-1} + (1 - p) x_{k-1}, for
/// dt > 0 and T > 0; T = 0 gives p = 0 (no filtering: y_k = x_{k-1}).
template <class Scalar>
Scalar filterPole(FilterDiscretization d, Scalar dt_s, Scalar tau_s) noexcept {
  using std::exp;
  if (!(tau_s > Scalar(0))) return Scalar(0);
  return d == FilterDiscretization::zero_order_hold ? exp(-dt_s / tau_s) : tau_s / (tau_s + dt_s);
}

/// One sample of the filter, y_k = p y_{k-1} + (1 - p) x_{k-1} (spec 5):
/// the previous output y_prev and the previous input x_prev in, y_k out.
/// Works on scalars and on fixed-size Eigen vectors alike.
template <class Scalar, class Value>
Value filterStep(Scalar pole, const Value& y_prev, const Value& x_prev) noexcept {
  return pole * y_prev + (Scalar(1) - pole) * x_prev;
}

}  // namespace fingersmc
