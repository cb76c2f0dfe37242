// SPDX-License-Identifier: BSD-3-Clause
// What every controller of the library does with inputs it cannot trust
// and outputs it must not exceed: the shared guard of the control path.
#pragma once

#include <cmath>
#include <limits>

#include "fingersmc/constants.hpp"
#include "fingersmc/joint_lanes.hpp"
#include "fingersmc/status.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc {

/// Bounds that make a measurement "absurd" and limits on the output.
/// A measurement outside them (or NaN/inf) makes step() hold its last
/// output and raise the fault flag instead of computing a torque.
template <class Scalar>
struct SafetyLimits {
  /// |theta_i| above this is no finger posture [rad]. Default 2 pi.
  Scalar max_abs_angle_rad = Constants<Scalar>::two_pi;
  /// |omega_i| above this is a sensor fault [rad/s]. Default 1000 rad/s
  /// (a fast human flexion peaks near 20 rad/s).
  Scalar max_abs_rate_rad_s = Scalar(1000);
  /// |u_i| is clamped to this [N m]; default: no limit.
  JointVector<Scalar> max_abs_torque_Nm =
      JointVector<Scalar>::Constant(std::numeric_limits<Scalar>::infinity());
};

template <class Scalar>
ValidationReport validate(const SafetyLimits<Scalar>& s) noexcept {
  ValidationReport r;
  checkPositive(r, "max_abs_angle_rad", s.max_abs_angle_rad);
  checkPositive(r, "max_abs_rate_rad_s", s.max_abs_rate_rad_s);
  for (int i = 0; i < kJoints; ++i) checkLimit(r, "max_abs_torque_Nm", s.max_abs_torque_Nm(i), i);
  return r;
}

namespace detail {
/// True when the measurement and the reference are finite and within the
/// bounds. Branch-free over the joints, constant time.
template <class Scalar>
inline bool plausible(const SafetyLimits<Scalar>& s, const JointState<Scalar>& x,
                      const ReferenceSample<Scalar>& r) noexcept {
#if defined(FINGERSMC_SIMD_TRIG)
  if constexpr (std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>) {
    // The fifteen comparisons on lanes, one mask (|v| <= the largest finite
    // value: finite). NaN fails every comparison.
    using L = JointLanes<Scalar>;
    const L finite = L::constant(std::numeric_limits<Scalar>::max());
    const auto ok = notAbove(absLanes(L::load(x.theta)), L::constant(s.max_abs_angle_rad)) &
                    notAbove(absLanes(L::load(x.omega)), L::constant(s.max_abs_rate_rad_s)) &
                    notAbove(absLanes(L::load(r.theta)), finite) &
                    notAbove(absLanes(L::load(r.omega)), finite) &
                    notAbove(absLanes(L::load(r.alpha)), finite);
    return ok.bits() == kAllJoints;
  }
#endif
  // The comparisons are false for NaN, so NaN fails every one of them.
  const bool state_ok = (x.theta.cwiseAbs().array() <= s.max_abs_angle_rad).all() &&
                        (x.omega.cwiseAbs().array() <= s.max_abs_rate_rad_s).all();
  const bool ref_ok = r.theta.allFinite() && r.omega.allFinite() && r.alpha.allFinite();
  return state_ok && ref_ok;
}

/// Clamps u to the torque limits; returns clipped when one was active.
template <class Scalar>
inline Status clampTorque(const SafetyLimits<Scalar>& s, JointVector<Scalar>& u) noexcept {
#if defined(FINGERSMC_SIMD_TRIG)
  if constexpr (std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>) {
    unsigned changed = 0;
    clampLanes(JointLanes<Scalar>::load(u), JointLanes<Scalar>::load(s.max_abs_torque_Nm), changed).store(u);
    return changed != 0 ? Status::clipped : Status::ok;
  }
#endif
  const JointVector<Scalar> clamped = u.cwiseMin(s.max_abs_torque_Nm).cwiseMax(-s.max_abs_torque_Nm);
  const bool active = (clamped.array() != u.array()).any();
  u = clamped;
  return active ? Status::clipped : Status::ok;
}

/// True when every joint of u is finite.
template <class Scalar>
inline bool allFinite(const JointVector<Scalar>& u) noexcept {
#if defined(FINGERSMC_SIMD_TRIG)
  if constexpr (std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>) {
    using L = JointLanes<Scalar>;
    return notAbove(absLanes(L::load(u)), L::constant(std::numeric_limits<Scalar>::max())).bits() ==
           kAllJoints;
  }
#endif
  return u.allFinite();
}
}  // namespace detail

}  // namespace fingersmc
