// SPDX-License-Identifier: BSD-3-Clause
// The sines and cosines of one configuration, computed once and shared by
// the kinematics, M, C, G and the tendon map.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "fingersmc/types.hpp"

namespace fingersmc {

namespace detail {
/// |x| up to which sinCos() uses its inline kernel: 5 turns, far beyond a
/// finger's range and SafetyLimits' 2 pi; larger, NaN or infinite
/// arguments go to std::sin/std::cos.
inline constexpr double kSinCosKernelBound = 32.0;

/// sin and cos of x at once, inline, branch-free and without errno, for
/// double and float: the three pairs of a configuration are most of the
/// cost of M, C, G and R (docs/performance.md). Cody-Waite reduction by
/// pi/2 (pi/2 split so that k * part is exact for |k| < 2^12), then
/// fdlibm's minimax polynomials (__kernel_sin, __kernel_cos) in double and
/// Cephes' sinf/cosf polynomials in float on [-pi/4, pi/4]; the quadrant
/// comes from the low bits of the rounding shift. Error against glibc
/// for |x| <= kSinCosKernelBound: at most 2 ulp (double and float),
/// checked at start-up by apps/benchmarks/bench_core.cpp. Other scalar types
/// and -ffast-math builds (which would fold the rounding shift) use std.
template <class Scalar>
inline void sinCos(Scalar x, Scalar& s, Scalar& c) noexcept {
  using std::abs;
  using std::cos;
  using std::sin;
#if !defined(__FAST_MATH__)
  if constexpr (std::is_same_v<Scalar, double>) {
    if (abs(x) <= kSinCosKernelBound) {                      // false for NaN
      constexpr double kShift = 6755399441055744.0;          // 1.5 * 2^52: rounds to an integer
      const double t = x * 0.63661977236758134308 + kShift;  // 2/pi
      const double k = t - kShift;
      std::uint64_t q;  // k mod 4 in the low bits of t
      std::memcpy(&q, &t, sizeof q);
      const double r = ((x - k * 1.57079632673412561417e+00) - k * 6.07710050630396597660e-11) -
                       k * 2.02226624879595063154e-21;
      const double z = r * r;
      const double sp =
          r + z * r *
                  (-1.66666666666666324348e-01 +
                   z * (8.33333333332248946124e-03 +
                        z * (-1.98412698298579493134e-04 +
                             z * (2.75573137070700676789e-06 +
                                  z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
      const double z2 = z * z;
      const double cr = z * (4.16666666666666019037e-02 +
                             z * (-1.38888888888741095749e-03 + z * 2.48015872894767294178e-05)) +
                        z2 * z2 *
                            (-2.75573143513906633035e-07 +
                             z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11));
      const double hz = 0.5 * z;
      const double w = 1.0 - hz;
      const double cp = w + (((1.0 - w) - hz) + z * cr);  // fdlibm: 1 - z/2 without losing its low bits
      std::uint64_t bs, bc;
      std::memcpy(&bs, &sp, sizeof bs);
      std::memcpy(&bc, &cp, sizeof bc);
      const std::uint64_t odd = std::uint64_t(0) - (q & 1u);  // quadrants 1, 3 swap sin and cos
      const std::uint64_t bs_out = ((bs & ~odd) | (bc & odd)) ^ ((q & 2u) << 62);  // sign: quadrants 2, 3
      const std::uint64_t bc_out =
          ((bc & ~odd) | (bs & odd)) ^ (((q + 1u) & 2u) << 62);  // sign: quadrants 1, 2
      std::memcpy(&s, &bs_out, sizeof s);
      std::memcpy(&c, &bc_out, sizeof c);
      return;
    }
  } else if constexpr (std::is_same_v<Scalar, float>) {
    if (abs(x) <= static_cast<float>(kSinCosKernelBound)) {  // false for NaN
      constexpr float kShift = 12582912.0f;                  // 1.5 * 2^23
      const float t = x * 0.636619772f + kShift;
      const float k = t - kShift;
      std::uint32_t q;
      std::memcpy(&q, &t, sizeof q);
      const float r = (((x - k * 1.5703125f) - k * 4.837512969970703125e-4f) - k * 7.549533620476722717e-8f) -
                      k * 2.5633440682570896e-12f;
      const float z = r * r;
      const float sp = r + r * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
      const float cp =
          (1.0f - 0.5f * z) +
          z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
      std::uint32_t bs, bc;
      std::memcpy(&bs, &sp, sizeof bs);
      std::memcpy(&bc, &cp, sizeof bc);
      const std::uint32_t odd = 0u - (q & 1u);
      const std::uint32_t bs_out = ((bs & ~odd) | (bc & odd)) ^ ((q & 2u) << 30);
      const std::uint32_t bc_out = ((bc & ~odd) | (bs & odd)) ^ (((q + 1u) & 2u) << 30);
      std::memcpy(&s, &bs_out, sizeof s);
      std::memcpy(&c, &bc_out, sizeof c);
      return;
    }
  }
#endif
  s = sin(x);
  c = cos(x);
}
}  // namespace detail

/// Sines and cosines of the relative angles theta_2, theta_3 and
/// theta_2 + theta_3 only. The mass matrix, the Coriolis terms and the
/// tendon map depend on the shape of the finger, not on its orientation
/// (docs/model.md), so they need two sin/cos pairs, not three: the
/// paper's controller (M(th) alone) and the tendon allocation build this.
template <class Scalar>
struct RelativeTrig {
  Scalar s2, c2, s3, c3;  ///< sin/cos of theta_2, theta_3
  Scalar s23, c23;        ///< sin/cos(theta_2 + theta_3), by the addition theorem

  explicit RelativeTrig(const JointVector<Scalar>& theta) noexcept {
    detail::sinCos(theta(1), s2, c2);
    detail::sinCos(theta(2), s3, c3);
    sums();
  }

 protected:
  RelativeTrig() noexcept = default;
  void sums() noexcept {
    s23 = s2 * c3 + c2 * s3;
    c23 = c2 * c3 - s2 * s3;
  }
};

/// Sines and cosines of a whole configuration theta (spec 1): the relative
/// ones and those of the absolute link angles, for gravity and kinematics.
/// Three sin/cos pairs are evaluated; theta_12, theta_123 and theta_23 come
/// from the addition theorems, which cost a few multiplications instead of
/// three more sin/cos pairs. A Trig binds wherever a RelativeTrig is asked.
template <class Scalar>
struct Trig : RelativeTrig<Scalar> {
  Scalar s1, c1;      ///< sin/cos of theta_1, the proximal link's absolute angle
  Scalar s12, c12;    ///< sin/cos(theta_1 + theta_2)
  Scalar s123, c123;  ///< sin/cos(theta_1 + theta_2 + theta_3)

  explicit Trig(const JointVector<Scalar>& theta) noexcept {
    detail::sinCos(theta(0), s1, c1);
    detail::sinCos(theta(1), this->s2, this->c2);
    detail::sinCos(theta(2), this->s3, this->c3);
    this->sums();
    s12 = s1 * this->c2 + c1 * this->s2;
    c12 = c1 * this->c2 - s1 * this->s2;
    s123 = s12 * this->c3 + c12 * this->s3;
    c123 = c12 * this->c3 - s12 * this->s3;
  }
};

}  // namespace fingersmc
