// SPDX-License-Identifier: BSD-3-Clause
// The three joints of a JointVector on SIMD lanes, for the per-joint
// arithmetic and checks of the control path (sliding_mode.hpp, safety.hpp).
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "fingersmc/trig.hpp"
#include "fingersmc/types.hpp"

#if defined(FINGERSMC_SIMD_TRIG) && defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fingersmc::detail {

#if defined(FINGERSMC_SIMD_TRIG)
/// notAbove(...).bits() when every joint passes.
inline constexpr unsigned kAllJoints = 7u;

/// Three floats into lanes 0..2, lane 3 zero: on SSE2 an 8-byte and a
/// 4-byte load and one shuffle (a memcpy into a vector goes through the
/// stack, element-wise construction takes two more shuffles).
inline Float4 loadFloat3(const float* p) noexcept {
#if defined(__SSE2__)
  const __m128 lo = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
  return laneCast<Float4>(_mm_movelh_ps(lo, _mm_load_ss(p + 2)));
#else
  return Float4{p[0], p[1], p[2], 0.0f};
#endif
}

/// True where the sliding-mode law runs on JointLanes<S>: float, with
/// packets of four floats (SSE, NEON) or none, where productRowSum() is
/// the order of this build's Eigen. Other packet sizes (AVX) keep the
/// Eigen code, and so does double: with two doubles to a register its lane
/// version, bit-identical too, saved nothing measurable
/// (docs/performance.md).
template <class S>
inline constexpr bool kJointLanes = std::is_same_v<S, float> &&
                                    (Eigen::internal::packet_traits<float>::size == 4 ||
                                     !Eigen::internal::packet_traits<float>::Vectorizable);

/// All bits but the sign (|x| by a bitwise and), from a table
/// (laneConstants(), trig.hpp).
inline constexpr Uint32x4 kAbsMask32 = {0x7fffffffu, 0x7fffffffu, 0x7fffffffu, 0x7fffffffu};
inline constexpr Uint64x2 kAbsMask64 = {0x7fffffffffffffffu, 0x7fffffffffffffffu};

/// Joints 0..2 of a JointVector, one lane each, where the build has SIMD
/// lanes (FINGERSMC_SIMD_TRIG, trig.hpp). Eigen does not vectorize a
/// 3-vector (3 is no multiple of a packet), so a per-joint operation is
/// three scalar instructions; on lanes it is one (float: four lanes, the
/// fourth zero) or two (double: two pairs, the last lane zero). A lane
/// computes exactly what Eigen's scalar code computes, the same IEEE
/// operations in the same order, so the results do not depend on the
/// lanes (tests/test_sliding_mode_guard.cpp); builds without them (the
/// Cortex-M4F) run the Eigen code. The padding lanes (loaded as zero, constants
/// in every lane) stay finite through the operations used here, and the
/// masks ignore them.
template <class S, class = void>
struct JointLanes;

/// float: one vector of four lanes, the fourth zero.
template <class S>
struct JointLanes<S, std::enable_if_t<std::is_same_v<S, float>>> {
  Float4 v;

  static JointLanes load(const JointVector<float>& x) noexcept { return {loadFloat3(x.data())}; }
  static JointLanes constant(float c) noexcept { return {Float4{c, c, c, c}}; }
  void store(JointVector<float>& x) const noexcept {
    x(0) = v[0];
    x(1) = v[1];
    x(2) = v[2];
  }
  template <int j>
  JointLanes broadcast() const noexcept {
    return {Float4{v[j], v[j], v[j], v[j]}};
  }
  friend JointLanes operator+(JointLanes a, JointLanes b) noexcept { return {a.v + b.v}; }
  friend JointLanes operator-(JointLanes a, JointLanes b) noexcept { return {a.v - b.v}; }
  friend JointLanes operator*(JointLanes a, JointLanes b) noexcept { return {a.v * b.v}; }
  /// a0 + a1 + a2 in the order Eigen sums a row of a 3x3 float
  /// matrix-vector product (its scalar redux: a0 + (a1 + a2)).
  friend JointLanes productRowSum(JointLanes a0, JointLanes a1, JointLanes a2) noexcept {
    return {a0.v + (a1.v + a2.v)};
  }
  /// A comparison's lanes; & combines them on the lanes, bits() gives
  /// bit i for joint i (one movmskps).
  struct Mask {
    Uint32x4 m;
    friend Mask operator&(Mask a, Mask b) noexcept { return {a.m & b.m}; }
    unsigned bits() const noexcept { return mask(m); }
  };
  friend Mask notAbove(JointLanes a, JointLanes b) noexcept { return {laneCast<Uint32x4>(a.v <= b.v)}; }
  friend JointLanes clampLanes(JointLanes a, JointLanes m, unsigned& changed) noexcept {
    const Float4 neg = -m.v;
    const Float4 lo = m.v < a.v ? m.v : a.v;
    const Float4 r = lo < neg ? neg : lo;
    changed = mask(r != a.v);
    return {r};
  }
  friend JointLanes absLanes(JointLanes a) noexcept {
    return {laneCast<Float4>(laneCast<Uint32x4>(a.v) &
                             Uint32x4{0x7fffffffu, 0x7fffffffu, 0x7fffffffu, 0x7fffffffu})};
  }

 private:
  template <class M>
  static unsigned mask(M m) noexcept {
#if defined(__SSE2__)
    return unsigned(_mm_movemask_ps(laneCast<__m128>(m))) & kAllJoints;
#else
    return unsigned(m[0] & 1) | unsigned(m[1] & 1) << 1 | unsigned(m[2] & 1) << 2;
#endif
  }
};

/// double: two vectors of two lanes, the fourth lane zero.
template <class S>
struct JointLanes<S, std::enable_if_t<std::is_same_v<S, double>>> {
  Double2 lo, hi;

  static JointLanes load(const JointVector<double>& x) noexcept {
    return {loadLanes2(x.data()), Double2{x(2), 0.0}};
  }
  static JointLanes constant(double c) noexcept { return {Double2{c, c}, Double2{c, c}}; }
  void store(JointVector<double>& x) const noexcept {
    x(0) = lo[0];
    x(1) = lo[1];
    x(2) = hi[0];
  }
  template <int j>
  JointLanes broadcast() const noexcept {
    const double c = j == 0 ? lo[0] : j == 1 ? lo[1] : hi[0];
    return {Double2{c, c}, Double2{c, c}};
  }
  friend JointLanes operator+(JointLanes a, JointLanes b) noexcept { return {a.lo + b.lo, a.hi + b.hi}; }
  friend JointLanes operator-(JointLanes a, JointLanes b) noexcept { return {a.lo - b.lo, a.hi - b.hi}; }
  friend JointLanes operator*(JointLanes a, JointLanes b) noexcept { return {a.lo * b.lo, a.hi * b.hi}; }
  /// A comparison's lanes; & combines them on the lanes, bits() gives
  /// bit i for joint i (two movmskpd).
  struct Mask {
    Uint64x2 lo, hi;
    friend Mask operator&(Mask a, Mask b) noexcept { return {a.lo & b.lo, a.hi & b.hi}; }
    unsigned bits() const noexcept { return mask(lo, hi); }
  };
  friend Mask notAbove(JointLanes a, JointLanes b) noexcept {
    return {laneCast<Uint64x2>(a.lo <= b.lo), laneCast<Uint64x2>(a.hi <= b.hi)};
  }
  friend JointLanes clampLanes(JointLanes a, JointLanes m, unsigned& changed) noexcept {
    const Double2 neg_lo = -m.lo, neg_hi = -m.hi;
    const Double2 lo_lo = m.lo < a.lo ? m.lo : a.lo, lo_hi = m.hi < a.hi ? m.hi : a.hi;
    const Double2 r_lo = lo_lo < neg_lo ? neg_lo : lo_lo, r_hi = lo_hi < neg_hi ? neg_hi : lo_hi;
    changed = mask(r_lo != a.lo, r_hi != a.hi);
    return {r_lo, r_hi};
  }
  friend JointLanes absLanes(JointLanes a) noexcept {
    const Uint64x2 m = *laneConstants<Uint64x2>(&kAbsMask64);
    return {laneCast<Double2>(laneCast<Uint64x2>(a.lo) & m), laneCast<Double2>(laneCast<Uint64x2>(a.hi) & m)};
  }

 private:
  // Element by element. (A memcpy here was once blamed for a moved result
  // of the replay tool's host double run; the cause was GCC 12 dropping
  // that tool's rounding of the inputs to float, tests/embedded/replay_tool.cpp.)
  static Double2 loadLanes2(const double* p) noexcept { return Double2{p[0], p[1]}; }
  template <class M>
  static unsigned mask(M a, M b) noexcept {
#if defined(__SSE2__)
    return (unsigned(_mm_movemask_pd(laneCast<__m128d>(a))) | unsigned(_mm_movemask_pd(laneCast<__m128d>(b)))
                                                                  << 2) &
           kAllJoints;
#else
    return unsigned(a[0] & 1) | unsigned(a[1] & 1) << 1 | unsigned(b[0] & 1) << 2;
#endif
  }
};
#endif

}  // namespace fingersmc::detail
