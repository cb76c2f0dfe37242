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

// Several sin/cos pairs at once: the same kernel, operation for operation,
// on SIMD lanes (GCC/Clang vector extensions: SSE2 on x86-64, no
// intrinsics). Same IEEE operations in the same order, so each lane equals
// the scalar sinCos() bit for bit (tests/test_trig.cpp); the scalar kernel
// stays the one firmware uses. FINGERSMC_NO_SIMD_TRIG turns it off.
#if (defined(__SSE2__) || defined(__ARM_NEON)) && !defined(__FAST_MATH__) && !defined(FINGERSMC_NO_SIMD_TRIG)
#define FINGERSMC_SIMD_TRIG 1
typedef double Double2 __attribute__((vector_size(16)));
typedef std::uint64_t Uint64x2 __attribute__((vector_size(16)));
typedef float Float4 __attribute__((vector_size(16)));
typedef std::uint32_t Uint32x4 __attribute__((vector_size(16)));

/// The same bits as another lane type (std::memcpy: no aliasing issue).
template <class To, class From>
inline To laneCast(const From& from) noexcept {
  static_assert(sizeof(To) == sizeof(From), "same size");
  To to;
  std::memcpy(&to, &from, sizeof to);
  return to;
}

/// sinCos() of both lanes of x; every |x| must be <= kSinCosKernelBound.
inline void sinCosLanes(Double2 x, Double2& s, Double2& c) noexcept {
  constexpr double kShift = 6755399441055744.0;
  const Double2 t = x * 0.63661977236758134308 + kShift;
  const Double2 k = t - kShift;
  const Uint64x2 q = laneCast<Uint64x2>(t);
  const Double2 r = ((x - k * 1.57079632673412561417e+00) - k * 6.07710050630396597660e-11) -
                    k * 2.02226624879595063154e-21;
  const Double2 z = r * r;
  const Double2 sp =
      r + z * r *
              (-1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 +
                              z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const Double2 z2 = z * z;
  const Double2 cr =
      z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 + z * 2.48015872894767294178e-05)) +
      z2 * z2 *
          (-2.75573143513906633035e-07 + z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11));
  const Double2 hz = 0.5 * z;
  const Double2 w = 1.0 - hz;
  const Double2 cp = w + (((1.0 - w) - hz) + z * cr);
  const Uint64x2 bs = laneCast<Uint64x2>(sp);
  const Uint64x2 bc = laneCast<Uint64x2>(cp);
  const Uint64x2 odd = std::uint64_t(0) - (q & 1u);
  const Uint64x2 bs_out = ((bs & ~odd) | (bc & odd)) ^ ((q & 2u) << 62);
  const Uint64x2 bc_out = ((bc & ~odd) | (bs & odd)) ^ (((q + 1u) & 2u) << 62);
  s = laneCast<Double2>(bs_out);
  c = laneCast<Double2>(bc_out);
}

/// sinCos() of the four lanes of x; every |x| must be <= kSinCosKernelBound.
inline void sinCosLanes(Float4 x, Float4& s, Float4& c) noexcept {
  constexpr float kShift = 12582912.0f;
  const Float4 t = x * 0.636619772f + kShift;
  const Float4 k = t - kShift;
  const Uint32x4 q = laneCast<Uint32x4>(t);
  const Float4 r = (((x - k * 1.5703125f) - k * 4.837512969970703125e-4f) - k * 7.549533620476722717e-8f) -
                   k * 2.5633440682570896e-12f;
  const Float4 z = r * r;
  const Float4 sp = r + r * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
  const Float4 cp =
      (1.0f - 0.5f * z) +
      z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
  const Uint32x4 bs = laneCast<Uint32x4>(sp);
  const Uint32x4 bc = laneCast<Uint32x4>(cp);
  const Uint32x4 odd = 0u - (q & 1u);
  const Uint32x4 bs_out = ((bs & ~odd) | (bc & odd)) ^ ((q & 2u) << 30);
  const Uint32x4 bc_out = ((bc & ~odd) | (bs & odd)) ^ (((q + 1u) & 2u) << 30);
  s = laneCast<Float4>(bs_out);
  c = laneCast<Float4>(bc_out);
}
#endif

/// sinCos() of N angles (N <= 4) at once: on SIMD lanes where the build
/// has them and every angle is in the kernel's range, else one by one.
/// Each result equals the scalar sinCos() of its angle exactly.
template <class Scalar, int N>
inline void sinCosMany(const Scalar (&x)[N], Scalar (&s)[N], Scalar (&c)[N]) noexcept {
  static_assert(N >= 1 && N <= 4, "one to four angles");
#if defined(FINGERSMC_SIMD_TRIG)
  if constexpr (std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>) {
    bool in_range = true;
    for (int i = 0; i < N; ++i)
      in_range = in_range && std::abs(x[i]) <= static_cast<Scalar>(kSinCosKernelBound);
    if (in_range) {
      if constexpr (std::is_same_v<Scalar, float>) {
        Float4 v = {0.0f, 0.0f, 0.0f, 0.0f}, vs, vc;
        for (int i = 0; i < N; ++i) v[i] = x[i];
        sinCosLanes(v, vs, vc);
        for (int i = 0; i < N; ++i) {
          s[i] = vs[i];
          c[i] = vc[i];
        }
      } else {
        for (int i = 0; i < N; i += 2) {
          Double2 v = {x[i], i + 1 < N ? x[i + 1] : 0.0}, vs, vc;
          sinCosLanes(v, vs, vc);
          s[i] = vs[0];
          c[i] = vc[0];
          if (i + 1 < N) {
            s[i + 1] = vs[1];
            c[i + 1] = vc[1];
          }
        }
      }
      return;
    }
  }
#endif
  for (int i = 0; i < N; ++i) sinCos(x[i], s[i], c[i]);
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
    const Scalar x[2] = {theta(1), theta(2)};
    Scalar s[2], c[2];
    detail::sinCosMany(x, s, c);
    s2 = s[0];
    c2 = c[0];
    s3 = s[1];
    c3 = c[1];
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
    const Scalar x[3] = {theta(0), theta(1), theta(2)};
    Scalar s[3], c[3];
    detail::sinCosMany(x, s, c);
    s1 = s[0];
    c1 = c[0];
    this->s2 = s[1];
    this->c2 = c[1];
    this->s3 = s[2];
    this->c3 = c[2];
    this->sums();
    s12 = s1 * this->c2 + c1 * this->s2;
    c12 = c1 * this->c2 - s1 * this->s2;
    s123 = s12 * this->c3 + c12 * this->s3;
    c123 = c12 * this->c3 - s12 * this->s3;
  }
};

}  // namespace fingersmc
