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

/// The same bits as another type of the same size (std::memcpy: no
/// aliasing issue; compiles to a register move).
template <class To, class From>
inline To laneCast(const From& from) noexcept {
  static_assert(sizeof(To) == sizeof(From), "same size");
  To to;
  std::memcpy(&to, &from, sizeof to);
  return to;
}

/// A constant in every lane of V (V = the scalar itself, or a GCC vector
/// of 2 or 4 of them).
template <class V, class S>
constexpr V splat(S c) noexcept {
  if constexpr (sizeof(V) == sizeof(S)) {
    return c;
  } else if constexpr (sizeof(V) == 2 * sizeof(S)) {
    return V{c, c};
  } else {
    static_assert(sizeof(V) == 4 * sizeof(S), "1, 2 or 4 lanes");
    return V{c, c, c, c};
  }
}

/// The address of a kernel's constant table, for V = a scalar as is (the
/// compiler folds the constants into the code as literals), for V = a
/// vector hidden from the optimizer: GCC 12 turns a vector constant whose
/// lanes are equal into a scalar load and a shuffle at every use (two
/// instructions, a quarter of a lane kernel), while from a table it
/// can only load the vector, one instruction or a memory operand.
template <class V, class Table>
inline const Table* laneConstants(const Table* table) noexcept {
  if constexpr (!std::is_arithmetic_v<V>) __asm__("" : "+r"(table));
  return table;
}

/// The constants of sinCosKernel64(), each in every lane of V.
template <class V, class U>
struct SinCos64Constants {
  V shift, two_over_pi, pio2_1, pio2_2,
      pio2_3;                // 1.5 * 2^52 (rounds to an integer), 2/pi, pi/2 in three parts
  V s1, s2, s3, s4, s5, s6;  // fdlibm __kernel_sin
  V c1, c2, c3, c4, c5, c6;  // fdlibm __kernel_cos
  V half, one;
  U bit0, bit1;
};
template <class V, class U>
inline constexpr SinCos64Constants<V, U> kSinCos64{splat<V>(6755399441055744.0),
                                                   splat<V>(0.63661977236758134308),
                                                   splat<V>(1.57079632673412561417e+00),
                                                   splat<V>(6.07710050630396597660e-11),
                                                   splat<V>(2.02226624879595063154e-21),
                                                   splat<V>(-1.66666666666666324348e-01),
                                                   splat<V>(8.33333333332248946124e-03),
                                                   splat<V>(-1.98412698298579493134e-04),
                                                   splat<V>(2.75573137070700676789e-06),
                                                   splat<V>(-2.50507602534068634195e-08),
                                                   splat<V>(1.58969099521155010221e-10),
                                                   splat<V>(4.16666666666666019037e-02),
                                                   splat<V>(-1.38888888888741095749e-03),
                                                   splat<V>(2.48015872894767294178e-05),
                                                   splat<V>(-2.75573143513906633035e-07),
                                                   splat<V>(2.08757232129817482790e-09),
                                                   splat<V>(-1.13596475577881948265e-11),
                                                   splat<V>(0.5),
                                                   splat<V>(1.0),
                                                   splat<U>(std::uint64_t(1)),
                                                   splat<U>(std::uint64_t(2))};

/// The double kernel of sinCos(), for V = double (U = std::uint64_t) or a
/// vector of doubles (U = a vector of std::uint64_t of the same lanes): one
/// text for both, so that a lane computes exactly what the scalar does.
/// Every |x| must be <= kSinCosKernelBound.
template <class V, class U>
inline void sinCosKernel64(V x, V& s, V& c) noexcept {
  const SinCos64Constants<V, U>& k = *laneConstants<V>(&kSinCos64<V, U>);
  const V t = x * k.two_over_pi + k.shift;
  const V n = t - k.shift;
  const U q = laneCast<U>(t);  // n mod 4 in the low bits of t
  const V r = ((x - n * k.pio2_1) - n * k.pio2_2) - n * k.pio2_3;
  const V z = r * r;
  const V sp = r + z * r * (k.s1 + z * (k.s2 + z * (k.s3 + z * (k.s4 + z * (k.s5 + z * k.s6)))));
  const V z2 = z * z;
  const V cr = z * (k.c1 + z * (k.c2 + z * k.c3)) + z2 * z2 * (k.c4 + z * (k.c5 + z * k.c6));
  const V hz = k.half * z;
  const V w = k.one - hz;
  const V cp = w + (((k.one - w) - hz) + z * cr);  // fdlibm: 1 - z/2 without losing its low bits
  const U bs = laneCast<U>(sp);
  const U bc = laneCast<U>(cp);
  const U odd = U{} - (q & k.bit0);                                    // quadrants 1, 3 swap sin and cos
  const U bs_out = ((bs & ~odd) | (bc & odd)) ^ ((q & k.bit1) << 62);  // sign: quadrants 2, 3
  const U bc_out = ((bc & ~odd) | (bs & odd)) ^ (((q + k.bit0) & k.bit1) << 62);  // sign: quadrants 1, 2
  s = laneCast<V>(bs_out);
  c = laneCast<V>(bc_out);
}

/// The constants of sinCosKernel32(), each in every lane of V.
template <class V, class U>
struct SinCos32Constants {
  V shift, two_over_pi, pio2_1, pio2_2, pio2_3, pio2_4;  // 1.5 * 2^23, 2/pi, pi/2 in four parts
  V s1, s2, s3;                                          // Cephes sinf
  V c1, c2, c3;                                          // Cephes cosf
  V half, one;
  U bit0, bit1;
};
template <class V, class U>
inline constexpr SinCos32Constants<V, U> kSinCos32{splat<V>(12582912.0f),
                                                   splat<V>(0.636619772f),
                                                   splat<V>(1.5703125f),
                                                   splat<V>(4.837512969970703125e-4f),
                                                   splat<V>(7.549533620476722717e-8f),
                                                   splat<V>(2.5633440682570896e-12f),
                                                   splat<V>(-1.6666654611e-1f),
                                                   splat<V>(8.3321608736e-3f),
                                                   splat<V>(-1.9515295891e-4f),
                                                   splat<V>(4.166664568298827e-2f),
                                                   splat<V>(-1.388731625493765e-3f),
                                                   splat<V>(2.443315711809948e-5f),
                                                   splat<V>(0.5f),
                                                   splat<V>(1.0f),
                                                   splat<U>(std::uint32_t(1)),
                                                   splat<U>(std::uint32_t(2))};

/// The float kernel of sinCos(), for V = float (U = std::uint32_t) or a
/// vector of floats, as sinCosKernel64.
template <class V, class U>
inline void sinCosKernel32(V x, V& s, V& c) noexcept {
  const SinCos32Constants<V, U>& k = *laneConstants<V>(&kSinCos32<V, U>);
  const V t = x * k.two_over_pi + k.shift;
  const V n = t - k.shift;
  const U q = laneCast<U>(t);
  const V r = (((x - n * k.pio2_1) - n * k.pio2_2) - n * k.pio2_3) - n * k.pio2_4;
  const V z = r * r;
  const V sp = r + r * z * (k.s1 + z * (k.s2 + z * k.s3));
  const V cp = (k.one - k.half * z) + z * z * (k.c1 + z * (k.c2 + z * k.c3));
  const U bs = laneCast<U>(sp);
  const U bc = laneCast<U>(cp);
  const U odd = U{} - (q & k.bit0);
  const U bs_out = ((bs & ~odd) | (bc & odd)) ^ ((q & k.bit1) << 30);
  const U bc_out = ((bc & ~odd) | (bs & odd)) ^ (((q + k.bit0) & k.bit1) << 30);
  s = laneCast<V>(bs_out);
  c = laneCast<V>(bc_out);
}

/// sin and cos of x at once, inline, branch-free and without errno, for
/// double and float: the three pairs of a configuration are most of the
/// cost of M, C, G and R (docs/performance.md). Cody-Waite reduction by
/// pi/2 (pi/2 split so that k * part is exact for |k| < 2^12), then
/// fdlibm's minimax polynomials (__kernel_sin, __kernel_cos) in double and
/// Cephes' sinf/cosf polynomials in float on [-pi/4, pi/4]; the quadrant
/// comes from the low bits of the rounding shift. Error against glibc
/// for |x| <= kSinCosKernelBound: at most 2 ulp (double and float),
/// checked by tests/test_trig.cpp. Other scalar types and -ffast-math
/// builds (which would fold the rounding shift) use std.
template <class Scalar>
inline void sinCos(Scalar x, Scalar& s, Scalar& c) noexcept {
  using std::abs;
  using std::cos;
  using std::sin;
#if !defined(__FAST_MATH__)
  if constexpr (std::is_same_v<Scalar, double>) {
    if (abs(x) <= kSinCosKernelBound) {  // false for NaN
      sinCosKernel64<double, std::uint64_t>(x, s, c);
      return;
    }
  } else if constexpr (std::is_same_v<Scalar, float>) {
    if (abs(x) <= static_cast<float>(kSinCosKernelBound)) {  // false for NaN
      sinCosKernel32<float, std::uint32_t>(x, s, c);
      return;
    }
  }
#endif
  s = sin(x);
  c = cos(x);
}

// Several sin/cos pairs at once: the same kernel text on SIMD lanes
// (GCC/Clang vector extensions: SSE2 on x86-64, no intrinsics), so each
// lane equals the scalar sinCos() bit for bit (tests/test_trig.cpp); the
// scalar kernel stays the one firmware uses. FINGERSMC_NO_SIMD_TRIG turns
// it off.
#if (defined(__SSE2__) || defined(__ARM_NEON)) && !defined(__FAST_MATH__) && !defined(FINGERSMC_NO_SIMD_TRIG)
#define FINGERSMC_SIMD_TRIG 1
typedef double Double2 __attribute__((vector_size(16)));
typedef std::uint64_t Uint64x2 __attribute__((vector_size(16)));
typedef float Float4 __attribute__((vector_size(16)));
typedef std::uint32_t Uint32x4 __attribute__((vector_size(16)));
#endif

/// Where the build has SIMD lanes (GCC, Clang): FINGERSMC_LANES_FLATTEN
/// inlines every call in a hot function's body, recursively, because a
/// translation unit that calls the sin/cos kernel and the M, C and G
/// helpers from several places gets them out of line and passes their
/// results through memory; FINGERSMC_LANES_COLD keeps a path that runs
/// once (a lazy start) out of such a body. Builds without lanes (the
/// Cortex-M4F) leave the choice to the compiler. Inlining does not change
/// a result where no multiply-add is contracted (x86-64 without FMA, or
/// -ffp-contract=off: FINGERSMC_NO_FP_CONTRACT in CMakeLists.txt).
#if defined(FINGERSMC_SIMD_TRIG)
#define FINGERSMC_LANES_FLATTEN __attribute__((flatten))
#define FINGERSMC_LANES_COLD __attribute__((noinline, cold))
#else
#define FINGERSMC_LANES_FLATTEN
#define FINGERSMC_LANES_COLD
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
        sinCosKernel32<Float4, Uint32x4>(v, vs, vc);
        for (int i = 0; i < N; ++i) {
          s[i] = vs[i];
          c[i] = vc[i];
        }
      } else {
        for (int i = 0; i < N; i += 2) {
          Double2 v = {x[i], i + 1 < N ? x[i + 1] : 0.0}, vs, vc;
          sinCosKernel64<Double2, Uint64x2>(v, vs, vc);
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
    set(s, c);
  }

  /// From the sines and cosines of the three joint angles, computed
  /// elsewhere (trigNear()).
  Trig(const Scalar (&s)[3], const Scalar (&c)[3]) noexcept { set(s, c); }

 private:
  void set(const Scalar (&s)[3], const Scalar (&c)[3]) noexcept {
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

namespace detail {
/// sin(x + d) and cos(x + d) from s0 = sin x, c0 = cos x (trigNear()).
template <class Scalar>
inline void sinCosNear(Scalar s0, Scalar c0, Scalar d, Scalar& s, Scalar& c) noexcept {
  const Scalar d2 = d * d;
  const Scalar sin_d =
      d + d * d2 *
              (Scalar(-1.0 / 6) +
               d2 * (Scalar(1.0 / 120) + d2 * (Scalar(-1.0 / 5040) + d2 * Scalar(1.0 / 362880))));
  const Scalar cos_d_m1 =
      d2 * (Scalar(-0.5) + d2 * (Scalar(1.0 / 24) + d2 * (Scalar(-1.0 / 720) + d2 * Scalar(1.0 / 40320))));
  s = s0 + (s0 * cos_d_m1 + c0 * sin_d);
  c = c0 + (c0 * cos_d_m1 - s0 * sin_d);
}
}  // namespace detail

/// The largest |theta_i - theta_near_i| at which trigNear() takes the
/// addition theorems. There the series of sin d and cos d - 1 below are
/// exact to the last bit: the first terms left out, d^11 / 11! and
/// d^10 / 10!, are below 2e-21 and 3e-19.
inline constexpr double kTrigNearBound = 1.0 / 16.0;

/// Trig(theta), from the Trig `near` of a configuration theta_near close to
/// it: each joint's sine and cosine by the addition theorems,
///   sin(x + d) = sin x + (sin x (cos d - 1) + cos x sin d),
///   cos(x + d) = cos x + (cos x (cos d - 1) - sin x sin d),
/// d = theta_i - theta_near_i, with sin d and cos d - 1 from their Taylor
/// series: within 1.5 eps of the exact values, absolute, where the kernel
/// is within 1 eps (tests/test_trig.cpp), for fewer instructions and a
/// shorter chain of them; for the stages of an integrator step, which stay
/// near the step's start. Where any |d| exceeds kTrigNearBound (or is not
/// finite), Trig(theta) itself.
template <class Scalar>
Trig<Scalar> trigNear(const Trig<Scalar>& near, const JointVector<Scalar>& theta_near,
                      const JointVector<Scalar>& theta) noexcept {
  const JointVector<Scalar> d = theta - theta_near;
  if (!(d.cwiseAbs().maxCoeff() <= static_cast<Scalar>(kTrigNearBound))) return Trig<Scalar>(theta);
  // Scalar code, one independent chain per joint: the out-of-order core
  // interleaves them, and no SIMD vector is assembled through memory.
  Scalar s[3], c[3];
  detail::sinCosNear(near.s1, near.c1, d(0), s[0], c[0]);
  detail::sinCosNear(near.s2, near.c2, d(1), s[1], c[1]);
  detail::sinCosNear(near.s3, near.c3, d(2), s[2], c[2]);
  return Trig<Scalar>(s, c);
}

}  // namespace fingersmc
