// SPDX-License-Identifier: BSD-3-Clause
// The reference trajectory as plain data: one polynomial per joint in a
// scaled time s = (t - t_mid) / half_span (spec 6), evaluated by Horner's
// rule. Fitting it to sampled angles is host code (fingersmc/io); firmware
// only evaluates it.
#pragma once

#include <array>

#include "fingersmc/types.hpp"

namespace fingersmc {

/// theta_r,i(t) = sum_j coeffs[i][j] s^j, s = (t - t_mid_s) / half_span_s,
/// on [t_begin_s, t_end_s]; outside it the end value with zero derivatives
/// (spec 6: a sixth-order polynomial runs away fast). Angles in rad.
template <class Scalar>
struct PolynomialReference {
  static constexpr int kMaxOrder = 10;

  int order = 0;                   ///< polynomial order, 0..kMaxOrder
  Scalar t_begin_s = Scalar(0);    ///< first sample time
  Scalar t_end_s = Scalar(0);      ///< last sample time
  Scalar t_mid_s = Scalar(0);      ///< (t_begin + t_end) / 2
  Scalar half_span_s = Scalar(1);  ///< (t_end - t_begin) / 2, > 0
  /// coeffs[joint][power] in the scaled time, [rad]; powers above order are 0.
  std::array<std::array<Scalar, kMaxOrder + 1>, kJoints> coeffs{};

  /// th_r, th_r', th_r'' at time t [s] (Horner on the polynomial and its
  /// two derivatives at once). Constant time, no heap.
  ReferenceSample<Scalar> evaluate(Scalar t_s) const noexcept {
    const bool before = t_s < t_begin_s;
    const bool after = t_s > t_end_s;
    const Scalar tc = before ? t_begin_s : (after ? t_end_s : t_s);
    const Scalar s = (tc - t_mid_s) / half_span_s;
    const Scalar inv = Scalar(1) / half_span_s;
    ReferenceSample<Scalar> r;
    for (int i = 0; i < kJoints; ++i) {
      const auto& c = coeffs[static_cast<std::size_t>(i)];
      Scalar p = c[static_cast<std::size_t>(order)], d = Scalar(0), dd = Scalar(0);
      for (int j = order - 1; j >= 0; --j) {
        dd = dd * s + Scalar(2) * d;
        d = d * s + p;
        p = p * s + c[static_cast<std::size_t>(j)];
      }
      r.theta(i) = p;
      r.omega(i) = (before || after) ? Scalar(0) : d * inv;
      r.alpha(i) = (before || after) ? Scalar(0) : dd * inv * inv;
    }
    return r;
  }

  /// The same polynomial in another scalar type.
  template <class Other>
  PolynomialReference<Other> cast() const noexcept {
    PolynomialReference<Other> o;
    o.order = order;
    o.t_begin_s = static_cast<Other>(t_begin_s);
    o.t_end_s = static_cast<Other>(t_end_s);
    o.t_mid_s = static_cast<Other>(t_mid_s);
    o.half_span_s = static_cast<Other>(half_span_s);
    for (std::size_t i = 0; i < coeffs.size(); ++i)
      for (std::size_t j = 0; j < coeffs[i].size(); ++j) o.coeffs[i][j] = static_cast<Other>(coeffs[i][j]);
    return o;
  }
};

}  // namespace fingersmc
